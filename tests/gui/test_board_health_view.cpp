// BoardHealthView: per-board state, identity, health and link counters,
// rates from successive snapshots.

#include "BoardHealthView.h"
#include "StationSamples.h"

#include <QTableWidget>
#include <QTest>

using namespace reloki;
using namespace reloki::test;

namespace {
constexpr qint64 kStartUs = 1'700'000'000'000'000;
}

class TestBoardHealthView : public QObject {
    Q_OBJECT
private slots:
    void showsStateIdentityAndHealth();
    void computesRatesFromSuccessiveSnapshots();
    void showsSeveralBoardsInSlotOrder();
    void showsReconnectingAndIncompatibleBoards();
};

void TestBoardHealthView::showsStateIdentityAndHealth()
{
    StationState state;
    BoardView board = connectedBoard(0, 3);
    board.health = proto::Health{120, 5000, 1, 2, 3, 4, 17, 2};
    board.counters.crcErrors = 5;
    board.counters.seqGaps = 7;
    board.counters.reboots = 1;
    board.reconnects = 2;
    state.updateBoard(board);
    BoardHealthView view;
    view.refresh(state.snapshot(kStartUs, 0));
    QVERIFY(view.findChild<QTableWidget *>(QStringLiteral("boardHealthTable")));
    QCOMPARE(view.value(0, BoardHealthView::StateMetric), QStringLiteral("connected"));
    QCOMPARE(view.value(0, BoardHealthView::BoardIdMetric), QStringLiteral("3"));
    QCOMPARE(view.value(0, BoardHealthView::SerialMetric), QStringLiteral("RLK-3"));
    QCOMPARE(view.value(0, BoardHealthView::FirmwareMetric), QStringLiteral("1.2.3"));
    QCOMPARE(view.value(0, BoardHealthView::RppAttemptsMetric), QStringLiteral("5000"));
    QCOMPARE(view.value(0, BoardHealthView::FailuresInitMetric), QStringLiteral("1"));
    QCOMPARE(view.value(0, BoardHealthView::FailuresDataMetric), QStringLiteral("2"));
    QCOMPARE(view.value(0, BoardHealthView::FailuresRangingMetric), QStringLiteral("3"));
    QCOMPARE(view.value(0, BoardHealthView::FailuresBearingMetric), QStringLiteral("4"));
    QCOMPARE(view.value(0, BoardHealthView::CsmaBackoffsMetric), QStringLiteral("17"));
    QCOMPARE(view.value(0, BoardHealthView::QueueDepthMetric), QStringLiteral("2"));
    QCOMPARE(view.value(0, BoardHealthView::CrcErrorsMetric), QStringLiteral("5"));
    QCOMPARE(view.value(0, BoardHealthView::SeqGapsMetric), QStringLiteral("7"));
    QCOMPARE(view.value(0, BoardHealthView::RebootsMetric), QStringLiteral("1"));
    QCOMPARE(view.value(0, BoardHealthView::ReconnectsMetric), QStringLiteral("2"));
    // Rates need two snapshots.
    QCOMPARE(view.value(0, BoardHealthView::BytesPerSecondMetric), QStringLiteral("\u2014"));
    QCOMPARE(view.value(5, BoardHealthView::StateMetric), QString());
}

void TestBoardHealthView::computesRatesFromSuccessiveSnapshots()
{
    StationState state;
    BoardView board = connectedBoard(0);
    BoardHealthView view;
    qint64 now = kStartUs;
    for (int tick = 0; tick <= 60; ++tick) { // 2 s at 30 Hz: 4000 B/s, 50 frames/s
        board.counters.bytes = static_cast<std::uint64_t>(tick) * 4000 / 30;
        board.counters.frames = static_cast<std::uint64_t>(tick) * 50 / 30;
        state.updateBoard(board);
        view.refresh(state.snapshot(now, 0));
        now += 1'000'000 / 30;
    }
    const double bytes = view.value(0, BoardHealthView::BytesPerSecondMetric).toDouble();
    const double frames = view.value(0, BoardHealthView::FramesPerSecondMetric).toDouble();
    QVERIFY2(std::abs(bytes - 4000.0) < 150.0, qPrintable(QString::number(bytes)));
    QVERIFY2(std::abs(frames - 50.0) < 3.0, qPrintable(QString::number(frames)));
    // Counters going back (a new session) restart the rate, never negative.
    board.counters.bytes = 10;
    state.updateBoard(board);
    view.refresh(state.snapshot(now, 0));
    QCOMPARE(view.value(0, BoardHealthView::BytesPerSecondMetric), QStringLiteral("\u2014"));
}

void TestBoardHealthView::showsSeveralBoardsInSlotOrder()
{
    StationState state;
    state.updateBoard(connectedBoard(2, 9));
    BoardHealthView view;
    view.refresh(state.snapshot(kStartUs, 0));
    state.updateBoard(connectedBoard(0, 3));
    view.refresh(state.snapshot(kStartUs, 0));
    auto *table = view.findChild<QTableWidget *>(QStringLiteral("boardHealthTable"));
    QCOMPARE(table->columnCount(), 2);
    QVERIFY(table->horizontalHeaderItem(0)->text().contains(QStringLiteral("Board 3")));
    QVERIFY(table->horizontalHeaderItem(1)->text().contains(QStringLiteral("Board 9")));
    QCOMPARE(view.value(2, BoardHealthView::BoardIdMetric), QStringLiteral("9"));
}

void TestBoardHealthView::showsReconnectingAndIncompatibleBoards()
{
    StationState state;
    BoardView board;
    board.slot = 0;
    board.link = QStringLiteral("/dev/ttyACM0");
    board.state = BoardState::Reconnecting;
    board.lastError = QStringLiteral("port went away");
    state.updateBoard(board);
    BoardHealthView view;
    view.refresh(state.snapshot(kStartUs, 0));
    QCOMPARE(view.value(0, BoardHealthView::StateMetric), QStringLiteral("reconnecting"));
    QCOMPARE(view.value(0, BoardHealthView::BoardIdMetric), QStringLiteral("\u2014"));
    QCOMPARE(view.value(0, BoardHealthView::UptimeMetric), QStringLiteral("\u2014"));
    QCOMPARE(view.value(0, BoardHealthView::LastErrorMetric), QStringLiteral("port went away"));
    board.state = BoardState::Incompatible;
    state.updateBoard(board);
    view.refresh(state.snapshot(kStartUs, 0));
    QCOMPARE(view.value(0, BoardHealthView::StateMetric), QStringLiteral("incompatible"));
}

QTEST_MAIN(TestBoardHealthView)
#include "test_board_health_view.moc"
