// NeighbourTableModel and NeighbourTable: rows per neighbour from live
// station snapshots, statuses, and the shared selection both ways.

#include "ColourChipDelegate.h"
#include "NeighbourTable.h"
#include "NeighbourTableModel.h"
#include "StationSamples.h"
#include "SwarmPlacement.h"

#include <QAbstractItemModelTester>
#include <QHeaderView>
#include <QImage>
#include <QItemSelectionModel>
#include <QSignalSpy>
#include <QTableView>
#include <QTest>

using namespace reloki;
using namespace reloki::test;

namespace {

constexpr qint64 kStartUs = 1'700'000'000'000'000;

QString display(const NeighbourTableModel &model, int row, int column)
{
    return model.data(model.index(row, column)).toString();
}

} // namespace

class TestNeighbourTable : public QObject {
    Q_OBJECT
private slots:
    void passesModelTesterWithLiveState();
    void insertsNewRowsAndUpdatesOthersWithoutReset();
    void showsRangeBearingPositionAndRate();
    void explainsMissingBearings();
    void marksSilentNeighboursStale();
    void greysEveryRowOfABoardAwayAndSaysSinceWhen();
    void keepsRowsOrderedBySlotAndId();
    void selectingARowSelectsTheNeighbour();
    void selectionFromElsewhereSelectsTheRow();
    void restoresHeaderSettings();
    void drawsEachColourChipFromOneIconPaintAfterPaint();
    void swarmColumnsPlaceNeighboursInTheReferenceFrame();
    void aFreeRotationSaysWhatWouldFixIt();
};

void TestNeighbourTable::swarmColumnsPlaceNeighboursInTheReferenceFrame()
{
    StationState state;
    NeighbourSelection selection;
    NeighbourTable table(selection);
    NeighbourTableModel &model = *table.model();
    state.addSample(sampleAt(0, 7, kStartUs, 0.0, 0.0, 2.0));
    NeighbourSample unplaced = sampleAt(1, 8, kStartUs, 0.0, 0.0, 2.0);
    unplaced.boardId = 5;
    state.addSample(unplaced);
    StationSnapshot snapshot = state.snapshot(kStartUs, 0);
    for (const auto &[slot, id] : {std::pair{0, 3}, std::pair{1, 5}}) {
        BoardView board;
        board.slot = slot;
        board.state = BoardState::Connected;
        board.info = proto::BoardInfo{};
        board.info->boardId = static_cast<std::uint16_t>(id);
        snapshot.boards.push_back(board);
    }
    table.refresh(snapshot);
    // Off: the columns are hidden, their values missing (a dash, as every missing value).
    QVERIFY(table.view()->isColumnHidden(NeighbourTableModel::SwarmXColumn));
    QCOMPARE(display(model, 0, NeighbourTableModel::SwarmXColumn), QStringLiteral("\u2014"));

    // Board 3 at (1, 2, 0) turned 90 deg left: #7, 2 m ahead of it, is at (1, 4, 0).
    SwarmView swarm;
    swarm.referenceBoardId = 9;
    SwarmPose placed;
    placed.boardId = 3;
    placed.status = SwarmStatus::Ok;
    placed.positionM = {1.0, 2.0, 0.0};
    placed.orientation = quaternionFromYawPitchRoll({90.0, 0.0, 0.0});
    SwarmPose notPlaced;
    notPlaced.boardId = 5;
    notPlaced.status = SwarmStatus::Unplaced;
    swarm.poses = {placed, notPlaced};
    snapshot.swarm = swarm;
    table.refresh(snapshot);
    QVERIFY(!table.view()->isColumnHidden(NeighbourTableModel::SwarmXColumn));
    QCOMPARE(display(model, 0, NeighbourTableModel::SwarmXColumn), QStringLiteral("1.00"));
    QCOMPARE(display(model, 0, NeighbourTableModel::SwarmYColumn), QStringLiteral("4.00"));
    QCOMPARE(display(model, 0, NeighbourTableModel::SwarmZColumn), QStringLiteral("0.00"));
    QVERIFY(model.headerData(NeighbourTableModel::SwarmXColumn, Qt::Horizontal, Qt::ToolTipRole)
                .toString()
                .contains(QStringLiteral("board 9's frame")));
    // Board 5 is not placed: its neighbour's cells are missing and say why.
    QCOMPARE(display(model, 1, NeighbourTableModel::SwarmXColumn), QStringLiteral("\u2014"));
    QCOMPARE(model.data(model.index(1, NeighbourTableModel::SwarmXColumn), Qt::ToolTipRole).toString(),
             QStringLiteral("board 5 not placed: not seen by enough boards"));
}

void TestNeighbourTable::aFreeRotationSaysWhatWouldFixIt()
{
    SwarmView swarm;
    swarm.referenceBoardId = 1;
    SwarmPose reference;
    reference.boardId = 1;
    reference.status = SwarmStatus::Ok;
    SwarmPose free;
    free.boardId = 2;
    free.status = SwarmStatus::Underdetermined;
    free.positionM = {2.0, 0.0, 0.0};
    swarm.poses = {reference, free};
    // Two boards: the free rotation is about the line between them, and upright would fix it.
    QCOMPARE(swarmBoardLabel(free, swarm), QStringLiteral("board 2: rotation about its line to board 1 free"));
    QVERIFY(swarmPlacementReason(free, swarm).contains(QStringLiteral("Boards are upright")));
    QVERIFY(swarmPlacementReason(reference, swarm).isEmpty());
    // Upright already: only the board's yaw can be free, and ticking upright is no advice.
    swarm.upright = true;
    QCOMPARE(swarmBoardLabel(free, swarm), QStringLiteral("board 2: yaw free"));
    QVERIFY(!swarmPlacementReason(free, swarm).contains(QStringLiteral("upright")));
    QVERIFY(swarmPlacementReason(free, swarm).contains(QStringLiteral("heard no placed board")));
}

void TestNeighbourTable::passesModelTesterWithLiveState()
{
    StationState state;
    NeighbourTableModel model;
    QAbstractItemModelTester tester(&model, QAbstractItemModelTester::FailureReportingMode::Fatal);
    qint64 now = kStartUs;
    for (int step = 0; step < 200; ++step) {
        now += 20'000;
        // Neighbours appear one after another, in no particular id order,
        // one of them without I/Q and one that goes silent.
        const std::uint16_t id = static_cast<std::uint16_t>(1 + (step * 7) % std::min(step / 20 + 1, 6));
        if (id == 4)
            state.addSample(sampleWithoutIq(0, id, now, 2.0));
        else if (id != 5 || step < 120)
            state.addSample(sampleAt(step % 2, id, now, 10.0 * id, 5.0, 1.0 + id));
        if (step == 150)
            state.startNewSegment(1);
        model.refresh(state.snapshot(now, 5'000'000));
        for (int row = 0; row < model.rowCount(); ++row)
            for (int column = 0; column < model.columnCount(); ++column)
                QVERIFY(model.data(model.index(row, column)).isValid());
    }
    QVERIFY(model.rowCount() >= 6);
}

void TestNeighbourTable::insertsNewRowsAndUpdatesOthersWithoutReset()
{
    StationState state;
    NeighbourTableModel model;
    QSignalSpy resets(&model, &QAbstractItemModel::modelReset);
    QSignalSpy inserts(&model, &QAbstractItemModel::rowsInserted);
    QSignalSpy changes(&model, &QAbstractItemModel::dataChanged);

    state.addSample(sampleAt(0, 1, kStartUs, 30.0, 10.0, 2.5));
    model.refresh(state.snapshot(kStartUs, 0));
    QCOMPARE(model.rowCount(), 1);
    QCOMPARE(inserts.count(), 1);

    state.addSample(sampleAt(0, 1, kStartUs + 20'000, 31.0, 10.0, 2.6));
    model.refresh(state.snapshot(kStartUs + 20'000, 0));
    QCOMPARE(model.rowCount(), 1);
    QCOMPARE(inserts.count(), 1);
    QCOMPARE(changes.count(), 1);
    QCOMPARE(display(model, 0, NeighbourTableModel::RangeColumn), QStringLiteral("2.60"));

    state.addSample(sampleAt(0, 2, kStartUs + 40'000, -20.0, 0.0, 4.0));
    model.refresh(state.snapshot(kStartUs + 40'000, 0));
    QCOMPARE(model.rowCount(), 2);
    QCOMPARE(inserts.count(), 2);
    QCOMPARE(resets.count(), 0);
}

void TestNeighbourTable::showsRangeBearingPositionAndRate()
{
    StationState state;
    NeighbourTableModel model;
    for (int i = 0; i <= 50; ++i)
        state.addSample(sampleAt(0, 7, kStartUs + i * 20'000, 40.0, 15.0, 2.5));
    model.refresh(state.snapshot(kStartUs + 1'000'000, 0));
    QCOMPARE(display(model, 0, NeighbourTableModel::IdColumn), QStringLiteral("7"));
    QCOMPARE(display(model, 0, NeighbourTableModel::BoardColumn), QStringLiteral("3"));
    QCOMPARE(display(model, 0, NeighbourTableModel::RangeColumn), QStringLiteral("2.50"));
    QCOMPARE(display(model, 0, NeighbourTableModel::AzimuthColumn), QStringLiteral("40.0"));
    QCOMPARE(display(model, 0, NeighbourTableModel::ElevationColumn), QStringLiteral("15.0"));
    const double x =
        model.data(model.index(0, NeighbourTableModel::XColumn), NeighbourTableModel::RawValueRole).toDouble();
    QVERIFY(std::abs(x - 2.5 * std::cos(degToRad(15.0)) * std::cos(degToRad(40.0))) < 1e-3);
    QCOMPARE(display(model, 0, NeighbourTableModel::RateColumn), QStringLiteral("50.0"));
    QCOMPARE(display(model, 0, NeighbourTableModel::LastSeenColumn), QStringLiteral("0.0"));
    QCOMPARE(display(model, 0, NeighbourTableModel::StatusColumn), QStringLiteral("ok"));
}

void TestNeighbourTable::explainsMissingBearings()
{
    StationState state;
    NeighbourTableModel model;
    state.addSample(sampleWithoutIq(0, 1, kStartUs, 2.0));
    NeighbourSample noTwr = sampleAt(0, 2, kStartUs, 10.0, 0.0, 3.0);
    noTwr.twrOk = false;
    state.addSample(noTwr);
    // A threshold of 20 deg masks most rows of a bearing well off axis.
    state.addSample(sampleAt(0, 3, kStartUs, 60.0, 40.0, 3.0, 20.0));
    NeighbourSample nan = sampleAt(0, 4, kStartUs, 10.0, 0.0, 3.0);
    nan.station.status = BearingStatus::RankDeficient;
    nan.rangeM = std::numeric_limits<double>::quiet_NaN();
    state.addSample(nan);
    model.refresh(state.snapshot(kStartUs, 0));
    QCOMPARE(model.rowCount(), 4);
    QCOMPARE(display(model, 0, NeighbourTableModel::StatusColumn),
             QStringLiteral("no bearing: no raw I/Q (bad_input)"));
    QCOMPARE(display(model, 0, NeighbourTableModel::AzimuthColumn), QStringLiteral("\u2014"));
    QCOMPARE(display(model, 0, NeighbourTableModel::XColumn), QStringLiteral("\u2014"));
    QCOMPARE(display(model, 0, NeighbourTableModel::RangeColumn), QStringLiteral("2.00"));
    QCOMPARE(display(model, 1, NeighbourTableModel::StatusColumn), QStringLiteral("no bearing: TWR failed"));
    QCOMPARE(display(model, 1, NeighbourTableModel::RangeColumn), QStringLiteral("\u2014"));
    QCOMPARE(display(model, 2, NeighbourTableModel::StatusColumn), QStringLiteral("no bearing: too few rows"));
    QCOMPARE(display(model, 3, NeighbourTableModel::StatusColumn), QStringLiteral("no bearing: rank deficient"));
    QCOMPARE(display(model, 3, NeighbourTableModel::RangeColumn), QStringLiteral("\u2014"));
}

void TestNeighbourTable::marksSilentNeighboursStale()
{
    StationState state;
    NeighbourTableModel model;
    state.addSample(sampleAt(0, 1, kStartUs, 30.0, 10.0, 2.5));
    model.refresh(state.snapshot(kStartUs + 1'900'000, 0));
    QCOMPARE(display(model, 0, NeighbourTableModel::StatusColumn), QStringLiteral("ok"));
    model.refresh(state.snapshot(kStartUs + 2'100'000, 0));
    QCOMPARE(display(model, 0, NeighbourTableModel::StatusColumn), QStringLiteral("stale"));
    QCOMPARE(display(model, 0, NeighbourTableModel::LastSeenColumn), QStringLiteral("2.1"));
    // The board rebooted: the neighbour leaves the snapshot but keeps its row.
    state.startNewSegment(0);
    model.refresh(state.snapshot(kStartUs + 3'000'000, 0));
    QCOMPARE(model.rowCount(), 1);
    QCOMPARE(display(model, 0, NeighbourTableModel::StatusColumn), QStringLiteral("stale"));
}

void TestNeighbourTable::greysEveryRowOfABoardAwayAndSaysSinceWhen()
{
    StationState state;
    NeighbourTableModel model;
    BoardView board;
    board.slot = 0;
    board.state = BoardState::Connected;
    board.info = proto::BoardInfo{};
    board.info->boardId = 3;
    state.updateBoard(board);
    state.addSample(sampleAt(0, 1, kStartUs, 30.0, 10.0, 2.5));
    model.refresh(state.snapshot(kStartUs + 500'000, 0));
    QCOMPARE(display(model, 0, NeighbourTableModel::StatusColumn), QStringLiteral("ok"));
    QVERIFY(!model.data(model.index(0, NeighbourTableModel::RangeColumn), Qt::ForegroundRole).isValid());

    // Within the neighbour's own 2 s: the board's state alone greys it.
    board.state = BoardState::Reconnecting;
    state.updateBoard(board);
    model.refresh(state.snapshot(kStartUs + 1'000'000, 0));
    QCOMPARE(display(model, 0, NeighbourTableModel::StatusColumn),
             QStringLiteral("board 3 away (reconnecting) \u00b7 last seen 1 s ago"));
    for (int column = 0; column < NeighbourTableModel::ColumnCount; ++column)
        QVERIFY(model.data(model.index(0, column), Qt::ForegroundRole).isValid());

    board.state = BoardState::Connected;
    state.updateBoard(board);
    model.refresh(state.snapshot(kStartUs + 1'000'000, 0));
    QCOMPARE(display(model, 0, NeighbourTableModel::StatusColumn), QStringLiteral("ok"));
}

void TestNeighbourTable::keepsRowsOrderedBySlotAndId()
{
    StationState state;
    NeighbourTableModel model;
    QAbstractItemModelTester tester(&model, QAbstractItemModelTester::FailureReportingMode::Fatal);
    const std::pair<int, std::uint16_t> order[] = {{1, 5}, {0, 9}, {1, 2}, {0, 1}};
    qint64 now = kStartUs;
    for (const auto &[slot, id] : order) {
        state.addSample(sampleAt(slot, id, now += 1000, 0.0, 0.0, 1.0));
        model.refresh(state.snapshot(now, 0));
    }
    QCOMPARE(model.keyAt(0), std::optional(NeighbourKey{0, 1}));
    QCOMPARE(model.keyAt(1), std::optional(NeighbourKey{0, 9}));
    QCOMPARE(model.keyAt(2), std::optional(NeighbourKey{1, 2}));
    QCOMPARE(model.keyAt(3), std::optional(NeighbourKey{1, 5}));
    QCOMPARE(model.rowOf({1, 2}), 2);
    QCOMPARE(model.rowOf({2, 2}), -1);
}

void TestNeighbourTable::selectingARowSelectsTheNeighbour()
{
    StationState state;
    NeighbourSelection selection;
    NeighbourTable table(selection);
    state.addSample(sampleAt(0, 1, kStartUs, 30.0, 10.0, 2.5));
    state.addSample(sampleAt(0, 2, kStartUs, -30.0, 10.0, 3.5));
    table.refresh(state.snapshot(kStartUs, 0));
    auto *view = table.findChild<QTableView *>(QStringLiteral("neighbourTableView"));
    QVERIFY(view);
    QSignalSpy changed(&selection, &NeighbourSelection::selectionChanged);
    view->selectRow(1);
    QCOMPARE(selection.selected(), std::optional(NeighbourKey{0, 2}));
    QCOMPARE(changed.count(), 1);
    // Refreshing keeps the selection where it is.
    state.addSample(sampleAt(0, 1, kStartUs + 20'000, 30.0, 10.0, 2.5));
    table.refresh(state.snapshot(kStartUs + 20'000, 0));
    QCOMPARE(view->selectionModel()->selectedRows().size(), 1);
    QCOMPARE(view->selectionModel()->selectedRows().first().row(), 1);
    QCOMPARE(changed.count(), 1);
}

void TestNeighbourTable::selectionFromElsewhereSelectsTheRow()
{
    StationState state;
    NeighbourSelection selection;
    NeighbourTable table(selection);
    auto *view = table.findChild<QTableView *>(QStringLiteral("neighbourTableView"));
    // Selected (in the 3D view) before the table has heard of it.
    selection.select(NeighbourKey{0, 2});
    QVERIFY(view->selectionModel()->selectedRows().isEmpty());
    state.addSample(sampleAt(0, 1, kStartUs, 30.0, 10.0, 2.5));
    state.addSample(sampleAt(0, 2, kStartUs, -30.0, 10.0, 3.5));
    table.refresh(state.snapshot(kStartUs, 0));
    QCOMPARE(view->selectionModel()->selectedRows().size(), 1);
    QCOMPARE(view->selectionModel()->selectedRows().first().row(), 1);
    selection.select(NeighbourKey{0, 1});
    QCOMPARE(view->selectionModel()->selectedRows().first().row(), 0);
    QCOMPARE(selection.selected(), std::optional(NeighbourKey{0, 1}));
    selection.select(std::nullopt);
    QVERIFY(view->selectionModel()->selectedRows().isEmpty());
}

void TestNeighbourTable::restoresHeaderSettings()
{
    NeighbourSelection selection;
    NeighbourTable table(selection);
    auto *view = table.findChild<QTableView *>(QStringLiteral("neighbourTableView"));
    view->setColumnWidth(NeighbourTableModel::RangeColumn, 137);
    const QVariantMap saved = table.saveSettings();
    NeighbourTable other(selection);
    other.restoreSettings(saved);
    QCOMPARE(other.view()->columnWidth(NeighbourTableModel::RangeColumn), 137);
    other.restoreSettings({}); // nothing saved: nothing changes, no crash
    QCOMPARE(other.view()->columnWidth(NeighbourTableModel::RangeColumn), 137);
}

void TestNeighbourTable::drawsEachColourChipFromOneIconPaintAfterPaint()
{
    // A new pixmap per paint would take a new entry of Qt's pixmap cache at
    // every refresh: the chip is the same icon each time.
    struct ExposedDelegate : ColourChipDelegate {
        using ColourChipDelegate::initStyleOption;
    };
    NeighbourSelection selection;
    NeighbourTable table(selection);
    QVERIFY(qobject_cast<ColourChipDelegate *>(table.view()->itemDelegate()));
    StationState state;
    state.addSample(sampleAt(0, 1, kStartUs, 30.0, 10.0, 2.5));
    table.refresh(state.snapshot(kStartUs, 0));
    const QModelIndex chip = table.view()->model()->index(0, NeighbourTableModel::IdColumn);
    const QColor colour = chip.data(Qt::DecorationRole).value<QColor>();
    QVERIFY(colour.isValid());
    ExposedDelegate delegate;
    qint64 firstKey = 0;
    for (int paint = 0; paint < 3; ++paint) {
        QStyleOptionViewItem option;
        option.decorationSize = QSize(16, 16);
        delegate.initStyleOption(&option, chip);
        QVERIFY(!option.icon.isNull());
        if (paint == 0)
            firstKey = option.icon.cacheKey();
        QCOMPARE(option.icon.cacheKey(), firstKey);
        QCOMPARE(option.icon.pixmap(QSize(16, 16)).toImage().pixelColor(8, 8), colour);
    }
}

QTEST_MAIN(TestNeighbourTable)
#include "test_neighbour_table.moc"
