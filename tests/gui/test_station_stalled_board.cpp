// The station window on a board behind a real pseudo-terminal (`reloki sim
// --pty --stall-after S`) that stops reading what the host writes: the
// writes back up to the link's bound and are refused with one warning in
// the log, the event loop keeps turning and the window keeps repainting,
// the write is reported failed, and closing the window and the pipeline
// returns (label gl, on a real X server).

#include "ConfigDocument.h"
#include "ConfigEditor.h"
#include "MainWindow.h"
#include "PaintCounter.h"
#include "PipelineHost.h"
#include "SimProcess.h"
#include "StationState.h"

#include <QAction>
#include <QElapsedTimer>
#include <QTest>
#include <QTimer>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <memory>

using namespace reloki;
using reloki::test::PaintCounter;

namespace {

// Late enough for the window to start and read the board on a loaded machine.
constexpr double kStallAfterS = 15.0;
/// The link's write bound, small so that a few requests reach it.
constexpr qint64 kWriteBacklogBytes = 256;
constexpr int kBoardTimeoutMs = 20000;

/// Ticks of a 20 ms timer: how often the event loop comes round.
class LoopWatch {
public:
    explicit LoopWatch(QObject *context)
    {
        m_timer.setInterval(20);
        QObject::connect(&m_timer, &QTimer::timeout, context, [this] {
            const qint64 now = m_clock.elapsed();
            longestGapMs = std::max(longestGapMs, now - m_lastMs);
            m_lastMs = now;
            ++ticks;
        });
        m_clock.start();
        m_timer.start();
    }
    void stop()
    {
        m_timer.stop();
        elapsedMs = m_clock.elapsed();
    }
    QString text() const
    {
        return QStringLiteral("%1 ticks of a 20 ms timer in %2 ms, longest gap %3 ms")
            .arg(ticks)
            .arg(elapsedMs)
            .arg(longestGapMs);
    }
    int ticks = 0;
    qint64 longestGapMs = 0;
    qint64 elapsedMs = 0;

private:
    QTimer m_timer;
    QElapsedTimer m_clock;
    qint64 m_lastMs = 0;
};

/// Fills the terminal's queue toward the board: the board has not read
/// for a long time. The kernel moves bytes between its buffers after a
/// write, so it fills again until a pause frees no room. Returns the bytes
/// it took.
qint64 fillQueueTowardTheBoard(const QString &tty)
{
    const int fd = ::open(tty.toLocal8Bit().constData(), O_WRONLY | O_NONBLOCK | O_NOCTTY);
    if (fd < 0)
        return -1;
    const QByteArray chunk(256, '\0');
    qint64 total = 0;
    for (int pass = 0; pass < 50; ++pass) {
        qint64 thisPass = 0;
        for (;;) {
            const ssize_t n = ::write(fd, chunk.constData(), static_cast<std::size_t>(chunk.size()));
            if (n <= 0)
                break; // EAGAIN: full for now
            thisPass += n;
        }
        total += thisPass;
        if (thisPass == 0 && pass > 0)
            break;
        QTest::qWait(100);
    }
    ::close(fd);
    return total;
}

int countLogLines(const StationSnapshot &snapshot, const QString &text)
{
    return static_cast<int>(std::count_if(snapshot.logs.begin(), snapshot.logs.end(),
                                          [&text](const StationLogEntry &entry) { return entry.text.contains(text); }));
}

} // namespace

class TestStationStalledBoard : public QObject {
    Q_OBJECT
private slots:
    void aStalledBoardLeavesTheWindowResponsiveReportsOnceAndShutsDown();
};

void TestStationStalledBoard::aStalledBoardLeavesTheWindowResponsiveReportsOnceAndShutsDown()
{
    test::SimProcess sim({QStringLiteral("--seed"), QStringLiteral("31"), QStringLiteral("--duration"),
                          QStringLiteral("300"), QStringLiteral("--stall-after"), QString::number(kStallAfterS)});
    QElapsedTimer sinceSimStart;
    sinceSimStart.start();
    QVERIFY2(!sim.path().isEmpty(), qPrintable(sim.firstLine()));

    auto state = std::make_unique<StationState>();
    auto pipeline = std::make_unique<PipelineHost>(*state);
    SerialLinkSettings settings;
    settings.portName = sim.path();
    settings.maxWriteBacklog = kWriteBacklogBytes;
    pipeline->addSerialBoard(settings);
    auto window = std::make_unique<MainWindow>(StationOptions{}, *state, *pipeline, SceneBackend::OpenGl);
    window->show();
    QVERIFY(QTest::qWaitForWindowExposed(window.get()));
    ConfigEditor *editor = window->configEditor();
    QVERIFY(editor);
    ConfigDocument &document = editor->document();
    // Read before the stall: the editor has the board's values.
    QTRY_VERIFY_WITH_TIMEOUT(document.hasBoardValues(), kBoardTimeoutMs);
    qInfo("the editor read the board %lld ms after the simulator started",
          static_cast<long long>(sinceSimStart.elapsed()));
    QVERIFY2(sinceSimStart.elapsed() < kStallAfterS * 1000, "the board stalled before the editor read it");

    // The loop before the stall, to compare with.
    LoopWatch before(this);
    QTest::qWait(static_cast<int>(kStallAfterS * 1000 - sinceSimStart.elapsed()) - 500);
    before.stop();
    qInfo("before the stall: %s", qPrintable(before.text()));

    // Now the board stops reading for good.
    QTest::qWait(1000);
    const qint64 filled = fillQueueTowardTheBoard(sim.path());
    QVERIFY2(filled > 0, "cannot write to the board's terminal");
    qInfo("the terminal's queue toward the board took %lld bytes", static_cast<long long>(filled));

    // Watch the event loop and the window while the station writes to it.
    PaintCounter paints(*window);
    LoopWatch stalled(this);

    // Writes through the editor, as a user makes them: each request and
    // its retries go to a board that does not read.
    const char *const names[] = {"pdoa.threshold_deg", "twr.range_offset_m", "filter.lowpass_alpha"};
    QVERIFY(document.setValueText(names[0], QStringLiteral("140")));
    QVERIFY(document.setValueText(names[1], QStringLiteral("5")));
    QVERIFY(document.setValueText(names[2], QStringLiteral("0.5")));
    editor->findChild<QAction *>(QStringLiteral("configWriteAction"))->trigger();
    for (const char *name : names) {
        QTRY_COMPARE_WITH_TIMEOUT(document.state(name), ParameterSyncState::Failed, 30000);
        qInfo("%s: %s", name, qPrintable(document.failureReason(name)));
    }
    stalled.stop();
    qInfo("while stalled: %s; %d paint events", qPrintable(stalled.text()), paints.count);
    // The loop turned and the window repainted; how evenly is reported,
    // not asserted (the machine is loaded).
    QVERIFY(stalled.ticks > 2);
    QVERIFY(paints.count > 0);

    // The backlog reached the bound: one warning, however many writes it refused.
    const QString backlogFull = QStringLiteral("write backlog full");
    QTRY_COMPARE_WITH_TIMEOUT(countLogLines(window->lastSnapshot(), backlogFull), 1, 5000);
    QTest::qWait(1500);
    QCOMPARE(countLogLines(window->lastSnapshot(), backlogFull), 1);

    // Closing: the window, then the pipeline with the wedged port.
    QElapsedTimer shutdown;
    shutdown.start();
    window.reset();
    const bool finished = pipeline->shutdown();
    pipeline.reset();
    const qint64 shutdownMs = shutdown.elapsed();
    qInfo("closing the window and the pipeline took %lld ms", static_cast<long long>(shutdownMs));
    QVERIFY(finished);
    QVERIFY(shutdownMs < 10000);
}

QTEST_MAIN(TestStationStalledBoard)
#include "test_station_stalled_board.moc"
