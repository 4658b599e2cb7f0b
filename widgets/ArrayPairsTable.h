#pragma once

#include <QWidget>

class QLabel;
class QTableView;

namespace reloki {

class ArrayGeometry;
class ArrayPairsModel;

/// Read-only view of the board's array: a one-line summary (kind, channel,
/// lambda/2) above the six pairs of an ArrayPairsModel.
class ArrayPairsTable : public QWidget {
    Q_OBJECT
public:
    explicit ArrayPairsTable(QWidget *parent = nullptr);

    void setArray(const ArrayGeometry &array);
    /// `source` names where the array comes from, e.g. "simulated board".
    void setSource(const QString &source);

    ArrayPairsModel *model() const { return m_model; }
    QTableView *view() const { return m_view; }

private:
    void updateSummary();

    ArrayPairsModel *m_model;
    QLabel *m_summary;
    QTableView *m_view;
    QString m_source;
};

} // namespace reloki
