#pragma once

#include "StationState.h"

#include <QVariantMap>
#include <QWidget>

#include <deque>
#include <map>

class QComboBox;
class QLineEdit;
class QPlainTextEdit;

namespace reloki {

/// The station's log (StationSnapshot::logs): a line per entry coloured by
/// severity, a minimum-severity filter and a text search; it follows the
/// tail unless the user has scrolled up.
class LogPanel : public QWidget {
    Q_OBJECT
public:
    static constexpr std::size_t kMaxEntries = 2000;

    /// objectNames: "logPanel"; "logText", "logSeverity" (combo box,
    /// item data = proto::Severity), "logSearch".
    explicit LogPanel(QWidget *parent = nullptr);

    void refresh(const StationSnapshot &snapshot);

    void setMinimumSeverity(proto::Severity severity);
    proto::Severity minimumSeverity() const { return m_minimum; }
    void setSearchText(const QString &text);

    QVariantMap saveSettings() const;
    void restoreSettings(const QVariantMap &settings);

    /// The lines shown, as plain text.
    QStringList shownLines() const;

private:
    bool passes(const StationLogEntry &entry) const;
    QString lineHtml(const StationLogEntry &entry) const;
    void rebuild();
    void scrollToEnd();

    std::deque<StationLogEntry> m_entries;
    /// Each board as the log names it now (boardShortName()), by slot.
    std::map<int, QString> m_sources;
    proto::Severity m_minimum = proto::Severity::Info;
    QString m_search;
    /// The newest line stays in view: true until the user scrolls up, and
    /// again once they scroll back to the end.
    bool m_following = true;
    bool m_scrollingToEnd = false;
    QPlainTextEdit *m_text;
    QComboBox *m_severity;
    QLineEdit *m_searchEdit;
};

} // namespace reloki
