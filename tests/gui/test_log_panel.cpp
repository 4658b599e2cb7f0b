// LogPanel (severity filter, search, following the tail) and
// MessageInspector (counts, rates, last value, hex).

#include "LogPanel.h"
#include "MessageInspector.h"
#include "StationSamples.h"

#include <QComboBox>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QScrollBar>
#include <QTableWidget>
#include <QTest>

using namespace reloki;
using namespace reloki::test;

namespace {

constexpr qint64 kStartUs = 1'700'000'000'000'000;

StationLogEntry entry(qint64 t, proto::Severity severity, const QString &text, int slot = 0)
{
    return StationLogEntry{t, slot, severity, text};
}

proto::DecodedFrame rppFrame(std::uint16_t seq)
{
    proto::DecodedFrame frame;
    frame.type = static_cast<std::uint8_t>(proto::MessageType::RppReport);
    frame.seq = seq;
    frame.deviceTimeUs = 1000u * seq;
    proto::RppReport report;
    report.sourceId = 1;
    report.rppSeq = seq;
    report.twrOk = true;
    report.rangeM = 2.5f;
    frame.message = report;
    return frame;
}

} // namespace

class TestLogPanel : public QObject {
    Q_OBJECT
private slots:
    void showsNewEntriesOnce();
    void filtersBySeverityAndText();
    void followsTheTailUnlessScrolledUp();
    void settingsRoundTrip();
    void inspectorShowsCountsRatesValuesAndHex();
};

void TestLogPanel::showsNewEntriesOnce()
{
    StationState state;
    LogPanel panel;
    // Named by its port until it says its board id, then by the id.
    BoardView board;
    board.link = QStringLiteral("/dev/ttyACM0");
    state.updateBoard(board);
    state.addLog(entry(kStartUs - 1, proto::Severity::Info, QStringLiteral("opened")));
    panel.refresh(state.snapshot(kStartUs, 0));
    board.info = proto::BoardInfo{};
    board.info->boardId = 3;
    state.updateBoard(board);
    state.addLog(entry(kStartUs, proto::Severity::Info, QStringLiteral("connected")));
    panel.refresh(state.snapshot(kStartUs, 0));
    panel.refresh(state.snapshot(kStartUs, 0));
    state.addLog(entry(kStartUs + 1, proto::Severity::Error, QStringLiteral("<crc> & more"), -1));
    panel.refresh(state.snapshot(kStartUs, 0));
    const QStringList lines = panel.shownLines();
    QCOMPARE(lines.size(), 3);
    QVERIFY(lines[0].contains(QStringLiteral("[/dev/ttyACM0] info: opened")));
    QVERIFY(lines[1].contains(QStringLiteral("[board 3] info: connected")));
    QVERIFY(lines[2].contains(QStringLiteral("[station] error: <crc> & more")));
}

void TestLogPanel::filtersBySeverityAndText()
{
    StationState state;
    LogPanel panel;
    state.addLog(entry(kStartUs, proto::Severity::Debug, QStringLiteral("debug detail")));
    state.addLog(entry(kStartUs + 1, proto::Severity::Info, QStringLiteral("board rebooted")));
    state.addLog(entry(kStartUs + 2, proto::Severity::Warning, QStringLiteral("backlog full")));
    state.addLog(entry(kStartUs + 3, proto::Severity::Error, QStringLiteral("port went away")));
    panel.refresh(state.snapshot(kStartUs, 0));
    QCOMPARE(panel.shownLines().size(), 3); // info and up by default
    auto *severity = panel.findChild<QComboBox *>(QStringLiteral("logSeverity"));
    severity->setCurrentIndex(severity->findData(static_cast<int>(proto::Severity::Warning)));
    QCOMPARE(panel.shownLines().size(), 2);
    panel.findChild<QLineEdit *>(QStringLiteral("logSearch"))->setText(QStringLiteral("PORT"));
    QCOMPARE(panel.shownLines().size(), 1);
    QVERIFY(panel.shownLines()[0].contains(QStringLiteral("port went away")));
    // New entries obey the filter too.
    state.addLog(entry(kStartUs + 4, proto::Severity::Warning, QStringLiteral("port is slow")));
    state.addLog(entry(kStartUs + 5, proto::Severity::Info, QStringLiteral("port info")));
    panel.refresh(state.snapshot(kStartUs, 0));
    QCOMPARE(panel.shownLines().size(), 2);
    severity->setCurrentIndex(0);
    panel.setSearchText({});
    QCOMPARE(panel.shownLines().size(), 6);
}

void TestLogPanel::followsTheTailUnlessScrolledUp()
{
    StationState state;
    LogPanel panel;
    panel.resize(500, 200);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    for (int i = 0; i < 200; ++i)
        state.addLog(entry(kStartUs + i, proto::Severity::Info, QStringLiteral("line %1").arg(i)));
    panel.refresh(state.snapshot(kStartUs, 0));
    QScrollBar *bar = panel.findChild<QPlainTextEdit *>(QStringLiteral("logText"))->verticalScrollBar();
    QVERIFY(bar->maximum() > 0);
    QCOMPARE(bar->value(), bar->maximum());
    bar->setValue(10); // the user scrolls up to read
    for (int i = 200; i < 220; ++i)
        state.addLog(entry(kStartUs + i, proto::Severity::Info, QStringLiteral("line %1").arg(i)));
    panel.refresh(state.snapshot(kStartUs, 0));
    QCOMPARE(bar->value(), 10);
    bar->setValue(bar->maximum()); // back at the tail: follows again
    state.addLog(entry(kStartUs + 300, proto::Severity::Info, QStringLiteral("newest")));
    panel.refresh(state.snapshot(kStartUs, 0));
    QCOMPARE(bar->value(), bar->maximum());
    QVERIFY(panel.shownLines().last().contains(QStringLiteral("newest")));
}

void TestLogPanel::settingsRoundTrip()
{
    LogPanel panel;
    panel.setMinimumSeverity(proto::Severity::Error);
    panel.setSearchText(QStringLiteral("crc"));
    LogPanel other;
    other.restoreSettings(panel.saveSettings());
    QCOMPARE(other.minimumSeverity(), proto::Severity::Error);
    QCOMPARE(other.findChild<QLineEdit *>(QStringLiteral("logSearch"))->text(), QStringLiteral("crc"));
    other.restoreSettings({{QStringLiteral("minimumSeverity"), 99}});
    QCOMPARE(other.minimumSeverity(), proto::Severity::Error);
}

void TestLogPanel::inspectorShowsCountsRatesValuesAndHex()
{
    StationState state;
    MessageInspector inspector;
    const auto rpp = static_cast<std::uint8_t>(proto::MessageType::RppReport);
    qint64 now = kStartUs;
    std::uint16_t seq = 0;
    for (int tick = 0; tick <= 45; ++tick) { // 1.5 s at 30 Hz, 20 RPP/s
        for (; seq < tick * 20 / 30; ++seq)
            state.countMessage(0, now, rppFrame(seq));
        inspector.refresh(state.snapshot(now, 0));
        now += 1'000'000 / 30;
    }
    QVERIFY(inspector.findChild<QTableWidget *>(QStringLiteral("messageInspectorTable")));
    QCOMPARE(inspector.value(0, rpp, MessageInspector::CountColumn), QString::number(seq));
    QVERIFY(inspector.value(0, rpp, MessageInspector::TypeColumn).startsWith(QStringLiteral("rpp_report (0x02)")));
    const double hz = inspector.value(0, rpp, MessageInspector::RateColumn).toDouble();
    QVERIFY2(std::abs(hz - 20.0) < 1.5, qPrintable(QString::number(hz)));
    QVERIFY(inspector.value(0, rpp, MessageInspector::ValueColumn).startsWith(QStringLiteral("rpp_report source=1")));
    QVERIFY(inspector.value(0, rpp, MessageInspector::HexColumn).startsWith(QStringLiteral("a5 5a")));
    QCOMPARE(inspector.value(1, rpp, MessageInspector::CountColumn), QString());
}

QTEST_MAIN(TestLogPanel)
#include "test_log_panel.moc"
