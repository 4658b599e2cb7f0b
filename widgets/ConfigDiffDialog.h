#pragma once

#include "ConfigFile.h"

#include <QDialog>
#include <QStringList>

class QCheckBox;
class QLabel;
class QPushButton;
class QTableWidget;

namespace reloki {

/// A config file against the board, before anything is written: a row per
/// parameter (the board's value, the file's, the state) with a checkbox on
/// each changed row, the counts of changed, unchanged, unknown and
/// read-only parameters, and the reasons the file may be meant for another
/// board. "Write checked" asks for exactly the checked rows. Shown
/// non-modally; it never writes by itself.
class ConfigDiffDialog : public QDialog {
    Q_OBJECT
public:
    enum Column { NameColumn, BoardColumn, FileColumn, StateColumn, ColumnCount };

    /// objectNames: "configDiffDialog", "diffTable", "diffCounts",
    /// "diffWarnings", "diffShowUnchanged", "diffApplyButton".
    ConfigDiffDialog(ConfigDiff diff, const QStringList &warnings, const QString &path, QWidget *parent = nullptr);

    const ConfigDiff &diff() const { return m_diff; }
    const QString &path() const { return m_path; }
    /// The names of the checked rows, in name order.
    QStringList checkedNames() const;
    /// Checks or unchecks a row; false when it has no checkbox (not changed).
    bool setChecked(const QString &name, bool checked);
    /// The row of `name` in the table, or -1.
    int rowOf(const QString &name) const;
    QTableWidget *table() const { return m_table; }
    QString countsText() const;
    QString warningsText() const;

signals:
    /// "Write checked": the rows to apply (then the dialog closes).
    void applyRequested(const QStringList &names);

private:
    void updateApplyButton();
    void updateHiddenRows();

    ConfigDiff m_diff;
    QString m_path;
    QTableWidget *m_table;
    QLabel *m_counts;
    QLabel *m_warnings;
    QCheckBox *m_showUnchanged;
    QPushButton *m_apply;
};

} // namespace reloki
