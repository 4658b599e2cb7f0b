#include "LogPanel.h"

#include "BoardNames.h"

#include <QComboBox>
#include <QDateTime>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QScrollBar>
#include <QTextBlock>
#include <QVBoxLayout>

namespace reloki {

namespace {

QString severityName(proto::Severity severity)
{
    switch (severity) {
    case proto::Severity::Debug:
        return LogPanel::tr("debug");
    case proto::Severity::Info:
        return LogPanel::tr("info");
    case proto::Severity::Warning:
        return LogPanel::tr("warning");
    case proto::Severity::Error:
        break;
    }
    return LogPanel::tr("error");
}

QColor severityColour(proto::Severity severity)
{
    switch (severity) {
    case proto::Severity::Debug:
        return QColor(120, 120, 120);
    case proto::Severity::Info:
        return QColor(30, 30, 30);
    case proto::Severity::Warning:
        return QColor(190, 110, 0);
    case proto::Severity::Error:
        break;
    }
    return QColor(190, 0, 0);
}

bool sameEntry(const StationLogEntry &a, const StationLogEntry &b)
{
    return a.hostTimeUs == b.hostTimeUs && a.slot == b.slot && a.severity == b.severity && a.text == b.text;
}

} // namespace

LogPanel::LogPanel(QWidget *parent)
    : QWidget(parent), m_text(new QPlainTextEdit(this)), m_severity(new QComboBox(this)),
      m_searchEdit(new QLineEdit(this))
{
    setObjectName(QStringLiteral("logPanel"));
    m_text->setObjectName(QStringLiteral("logText"));
    m_severity->setObjectName(QStringLiteral("logSeverity"));
    m_searchEdit->setObjectName(QStringLiteral("logSearch"));
    m_text->setReadOnly(true);
    m_text->setLineWrapMode(QPlainTextEdit::NoWrap);
    m_text->setMaximumBlockCount(int(kMaxEntries));
    QFont mono = m_text->font();
    mono.setFamily(QStringLiteral("monospace"));
    mono.setStyleHint(QFont::TypeWriter);
    m_text->setFont(mono);
    for (const proto::Severity s :
         {proto::Severity::Debug, proto::Severity::Info, proto::Severity::Warning, proto::Severity::Error})
        m_severity->addItem(severityName(s), static_cast<int>(s));
    m_severity->setCurrentIndex(static_cast<int>(m_minimum));
    m_severity->setToolTip(tr("Show this severity and above"));
    m_searchEdit->setPlaceholderText(tr("Search"));
    m_searchEdit->setClearButtonEnabled(true);

    auto *controls = new QHBoxLayout;
    auto *label = new QLabel(tr("Minimum"), this);
    label->setBuddy(m_severity);
    controls->addWidget(label);
    controls->addWidget(m_severity);
    controls->addWidget(m_searchEdit, 1);
    auto *layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    layout->addLayout(controls);
    layout->addWidget(m_text, 1);

    connect(m_severity, &QComboBox::currentIndexChanged, this, [this](int index) {
        setMinimumSeverity(static_cast<proto::Severity>(m_severity->itemData(index).toInt()));
    });
    connect(m_searchEdit, &QLineEdit::textChanged, this, &LogPanel::setSearchText);

    // Following is the user's choice, made by scrolling: kept apart from the
    // scroll bar, whose range a hidden tab does not update until it shows.
    QScrollBar *bar = m_text->verticalScrollBar();
    connect(bar, &QScrollBar::valueChanged, this, [this, bar](int value) {
        if (!m_scrollingToEnd)
            m_following = value >= bar->maximum() - 2;
    });
    connect(bar, &QScrollBar::rangeChanged, this, [this] {
        if (m_following)
            scrollToEnd();
    });
}

void LogPanel::scrollToEnd()
{
    QScrollBar *bar = m_text->verticalScrollBar();
    m_scrollingToEnd = true;
    bar->setValue(bar->maximum());
    m_scrollingToEnd = false;
}

bool LogPanel::passes(const StationLogEntry &entry) const
{
    return entry.severity >= m_minimum && (m_search.isEmpty() || entry.text.contains(m_search, Qt::CaseInsensitive));
}

QString LogPanel::lineHtml(const StationLogEntry &entry) const
{
    const QString time =
        QDateTime::fromMSecsSinceEpoch(entry.hostTimeUs / 1000).toString(QStringLiteral("HH:mm:ss.zzz"));
    const auto named = m_sources.find(entry.slot);
    const QString source = entry.slot < 0             ? tr("station")
                           : named != m_sources.end() ? named->second
                                                      : tr("board not yet identified");
    return QStringLiteral("<span style='color:%1'>%2 [%3] %4: %5</span>")
        .arg(severityColour(entry.severity).name(), time, source.toHtmlEscaped(), severityName(entry.severity),
             entry.text.toHtmlEscaped());
}

void LogPanel::refresh(const StationSnapshot &snapshot)
{
    for (const BoardView &board : snapshot.boards)
        m_sources[board.slot] = boardShortName(board);
    // The snapshot holds the most recent entries; the new ones follow the
    // last one this panel has.
    const auto &logs = snapshot.logs;
    std::size_t first = 0;
    if (!m_entries.empty()) {
        first = logs.size();
        for (std::size_t i = logs.size(); i-- > 0;) {
            if (sameEntry(logs[i], m_entries.back())) {
                first = i + 1;
                break;
            }
        }
        // Not found: everything the panel had rotated out; take them all.
        if (first == logs.size() && !logs.empty() && !sameEntry(logs.back(), m_entries.back()))
            first = 0;
    }
    if (first >= logs.size())
        return;

    QScrollBar *bar = m_text->verticalScrollBar();
    const bool following = m_following;
    const int keep = bar->value();
    for (std::size_t i = first; i < logs.size(); ++i) {
        m_entries.push_back(logs[i]);
        if (passes(logs[i]))
            m_text->appendHtml(lineHtml(logs[i]));
    }
    while (m_entries.size() > kMaxEntries)
        m_entries.pop_front();
    m_following = following;
    if (following)
        scrollToEnd();
    else
        bar->setValue(keep); // the user is reading further up
}

void LogPanel::rebuild()
{
    m_text->clear();
    for (const StationLogEntry &entry : m_entries) {
        if (passes(entry))
            m_text->appendHtml(lineHtml(entry));
    }
    m_following = true;
    scrollToEnd();
}

void LogPanel::setMinimumSeverity(proto::Severity severity)
{
    if (severity == m_minimum)
        return;
    m_minimum = severity;
    const int index = m_severity->findData(static_cast<int>(severity));
    if (index >= 0 && m_severity->currentIndex() != index)
        m_severity->setCurrentIndex(index);
    rebuild();
}

void LogPanel::setSearchText(const QString &text)
{
    if (text == m_search)
        return;
    m_search = text;
    if (m_searchEdit->text() != text)
        m_searchEdit->setText(text);
    rebuild();
}

QVariantMap LogPanel::saveSettings() const
{
    return {{QStringLiteral("minimumSeverity"), static_cast<int>(m_minimum)}, {QStringLiteral("search"), m_search}};
}

void LogPanel::restoreSettings(const QVariantMap &settings)
{
    bool ok = false;
    const int severity = settings.value(QStringLiteral("minimumSeverity")).toInt(&ok);
    if (ok && severity >= 0 && severity <= static_cast<int>(proto::Severity::Error))
        setMinimumSeverity(static_cast<proto::Severity>(severity));
    setSearchText(settings.value(QStringLiteral("search")).toString());
}

QStringList LogPanel::shownLines() const
{
    QStringList lines;
    for (QTextBlock block = m_text->document()->begin(); block.isValid(); block = block.next()) {
        if (!block.text().isEmpty())
            lines << block.text();
    }
    return lines;
}

} // namespace reloki
