// The sweep wizard in the station window (label gl, a real X server),
// through the PipelineHost to the in-process simulated boards and a real
// session file: following the simulated rig's cell markers it records a
// whole sweep whose covariance map has every cell; on a manual rig it
// captures cell by cell, redoes a cell, is closed midway and resumed from
// the file, and the file ends with every cell's last visit; a new sweep
// into an existing file is refused with the reason; and the paper's whole
// grid, swept from the wizard on each array (the simulated rig at 100x),
// shows the paper's findings.
//
// RELOKI_SWEEP_SCREENSHOT=FILE.png saves the capture page of the resumed
// manual sweep (docs/images/sweep-wizard.png comes from it);
// RELOKI_SWEEP_SETUP_SCREENSHOT=FILE.png the setup page of a new sweep.

#include "MainWindow.h"
#include "PapersFindings.h"
#include "PipelineHost.h"
#include "SceneView.h"
#include "SessionReader.h"
#include "SessionSchema.h"
#include "SessionSweep.h"
#include "SimLink.h"
#include "StationState.h"
#include "SweepWizard.h"

#include <QAction>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QFile>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QRadioButton>
#include <QSignalSpy>
#include <QStringList>
#include <QTemporaryDir>
#include <QTest>
#include <QWidget>

#include <cmath>
#include <limits>
#include <map>
#include <memory>

using namespace reloki;

namespace {

constexpr int kBoardTimeoutMs = 20000;
constexpr int kSweepTimeoutMs = 120000;
constexpr int kReadings = 5;
/// A manual capture long enough (a few seconds) that the wizard sees it under way.
constexpr int kManualReadings = 60;

/// 3 pans x 3 tilts at 2 m, 5 readings a cell.
SweepGrid smallGrid()
{
    SweepGrid grid;
    grid.panMinDeg = -90.0;
    grid.panMaxDeg = 90.0;
    grid.panStepDeg = 90.0;
    grid.tiltMinDeg = -45.0;
    grid.tiltMaxDeg = 45.0;
    grid.tiltStepDeg = 45.0;
    grid.rangeMinM = 2.0;
    grid.rangeMaxM = 2.0;
    grid.readingsPerCell = kReadings;
    return grid;
}

/// Three cells at 2 m for a manual rig: pan 0, 45, 90 deg.
SweepGrid manualGrid()
{
    SweepGrid grid = smallGrid();
    grid.panMinDeg = 0.0;
    grid.panStepDeg = 45.0;
    grid.tiltMinDeg = 0.0;
    grid.tiltMaxDeg = 0.0;
    grid.readingsPerCell = kManualReadings;
    return grid;
}

/// The window on one simulated board, as station_main composes it.
struct Station {
    StationState state;
    PipelineHost pipeline{state};
    std::unique_ptr<MainWindow> window;
    SweepWizard *wizard = nullptr;

    explicit Station(const sim::SimLinkSettings &settings)
    {
        pipeline.addSimulatedBoard(settings);
        window = std::make_unique<MainWindow>(StationOptions{}, state, pipeline, SceneBackend::OpenGl);
        wizard = window->sweepWizard();
        window->show();
    }
    ~Station()
    {
        window.reset();
        pipeline.shutdown();
    }
    bool boardConnected() const
    {
        for (const BoardView &board : window->lastSnapshot().boards) {
            if (board.slot == 0 && board.state == BoardState::Connected && board.info)
                return true;
        }
        return false;
    }
    /// The board logged "sweep finished" after booting on the host's request.
    bool rigFinishedSinceReboot() const
    {
        bool rebooted = false;
        for (const StationLogEntry &entry : window->lastSnapshot().logs) {
            if (entry.slot != 0)
                continue;
            if (entry.text.contains(QLatin1String("booted (reset cause: host request)")))
                rebooted = true;
            else if (rebooted && entry.text.startsWith(QLatin1String("sweep finished")))
                return true;
        }
        return false;
    }
    /// Tools > Sweep…, the setup page filled in, then Next.
    void start(const QString &path, bool followBoard, bool resume, const SweepGrid &grid)
    {
        window->findChild<QAction *>(QStringLiteral("sweepAction"))->trigger();
        QVERIFY(wizard->isVisible());
        QCOMPARE(wizard->currentId(), int(SweepWizard::SetupPage));
        wizard->selectBoard(0);
        wizard
            ->findChild<QRadioButton *>(followBoard ? QStringLiteral("sweepBoardMarkers")
                                                    : QStringLiteral("sweepManualRig"))
            ->setChecked(true);
        wizard->findChild<QRadioButton *>(resume ? QStringLiteral("sweepResume") : QStringLiteral("sweepNewFile"))
            ->setChecked(true);
        if (!resume)
            wizard->setGrid(grid);
        wizard->setFilePath(path);
        // Next once the board hears the source.
        QTRY_VERIFY2_WITH_TIMEOUT(wizard->button(QWizard::NextButton)->isEnabled(),
                                  qPrintable(wizard->findChild<QLabel *>(QStringLiteral("sweepSetupProblem"))->text()),
                                  kBoardTimeoutMs);
        if (const QByteArray shot = qgetenv("RELOKI_SWEEP_SETUP_SCREENSHOT"); !shot.isEmpty() && !resume)
            QVERIFY(wizard->grab().save(QString::fromLocal8Bit(shot)));
        wizard->next();
        QCOMPARE(wizard->currentId(), int(SweepWizard::CapturePage));
    }
    QPushButton *button(const char *name) const { return wizard->findChild<QPushButton *>(QString::fromLatin1(name)); }
};

sim::SimLinkSettings sweepRig()
{
    sim::SimLinkSettings settings;
    settings.scenario.kind = sim::ScenarioKind::Sweep;
    settings.scenario.seed = 3;
    static_cast<SweepGrid &>(settings.scenario.sweep) = smallGrid();
    settings.boardId = settings.scenario.defaultBoard();
    settings.speed = 3.0;
    return settings;
}

sim::SimLinkSettings staticReceiver()
{
    sim::SimLinkSettings settings;
    settings.boardId = settings.scenario.defaultBoard();
    return settings;
}

bool complete(const SweepWizard &wizard, std::uint32_t cell)
{
    return wizard.progress() && wizard.progress()->isComplete(cell) && !wizard.progress()->capturing;
}

/// One cell at 2 m for a manual rig, its readings a few seconds of one
/// neighbour's RPPs.
SweepGrid oneCell()
{
    SweepGrid grid = manualGrid();
    grid.panMaxDeg = 0.0;
    grid.readingsPerCell = 20;
    return grid;
}

/// What a manual sweep's one visit holds in the file, by neighbour: the
/// board's RPP reports after its rig_cell marker and before its
/// sweep_cell_end, and the rate of each neighbour's over the visit.
struct VisitReadings {
    std::map<int, int> count;
    std::map<int, std::pair<qint64, qint64>> firstAndLastUs;

    double readingsPerSecond(int neighbour) const
    {
        const auto [first, last] = firstAndLastUs.at(neighbour);
        return last > first ? (count.at(neighbour) - 1) * 1e6 / double(last - first) : 0.0;
    }
    QString text() const
    {
        QStringList parts;
        for (const auto &[neighbour, readings] : count)
            parts.append(QStringLiteral("%1 of neighbour %2").arg(readings).arg(neighbour));
        return parts.join(QStringLiteral(", "));
    }
};

VisitReadings readingsOfTheVisit(SessionReader &reader)
{
    qint64 afterUs = 0;
    qint64 beforeUs = std::numeric_limits<qint64>::max();
    reader.forEachMarker([&](const SessionMarker &marker) {
        if (marker.kind == session::kMarkerRigCell)
            afterUs = marker.hostUs;
        else if (marker.kind == session::kMarkerSweepCellEnd)
            beforeUs = marker.hostUs;
        return true;
    });
    VisitReadings visit;
    reader.forEachEstimate(
        [&](const SessionEstimate &row) {
            if (row.hostUs <= afterUs || row.hostUs >= beforeUs)
                return true;
            ++visit.count[row.neighbourId];
            auto [span, first] = visit.firstAndLastUs.try_emplace(row.neighbourId, row.hostUs, row.hostUs);
            span->second.second = row.hostUs;
            return true;
        },
        std::string("board"));
    return visit;
}

std::unique_ptr<SessionReader> openReader(const QString &path)
{
    Result<std::unique_ptr<SessionReader>> reader = SessionReader::open(path);
    if (!reader) {
        qWarning("%s", reader.error().c_str());
        return nullptr;
    }
    return std::move(reader).value();
}

} // namespace

class TestSweepWizard : public QObject {
    Q_OBJECT
private slots:
    void initTestCase();
    void followingTheSimulatedRigRecordsEveryCellOfTheSweep();
    void aManualRigSweepIsRedoneClosedAndResumedFromItsFile();
    void aNewSweepIntoAnExistingFileIsRefused();
    void aSweepCountsAndTimesOnlyTheReadingsOfTheSourceChosen();
    void theGridPresetsFillTheGridAndAnEditedOneIsCustom();
    void thePapersGridFromTheWizardShowsThePapersFindingsOnBothArrays();
};

void TestSweepWizard::initTestCase()
{
    QString reason;
    QVERIFY2(SceneView::isSupported(&reason), qPrintable(reason));
}

void TestSweepWizard::followingTheSimulatedRigRecordsEveryCellOfTheSweep()
{
    QTemporaryDir folder;
    const QString path = folder.filePath(QStringLiteral("rig.db"));
    Station station(sweepRig());
    SweepWizard &wizard = *station.wizard;
    QTRY_VERIFY_WITH_TIMEOUT(station.boardConnected(), kBoardTimeoutMs);
    station.start(path, true, false, smallGrid());
    if (QTest::currentTestFailed())
        return;
    QTRY_COMPARE_WITH_TIMEOUT(wizard.run(), SweepWizard::Run::Running, kBoardTimeoutMs);
    QVERIFY(!station.button("sweepCapture")->isEnabled());
    QVERIFY(!station.button("sweepPause")->isEnabled());
    // The rig swept from power-on: its reboot starts it again from cell 1.
    QPushButton *reboot = station.button("sweepRebootBoard");
    QVERIFY(reboot->isEnabled());
    reboot->click();
    // Cells the rig finished before the reboot still count until it visits
    // them again, so the wizard may show every cell complete while the
    // rebooted rig is still on its way (and a visit it starts then replaces
    // a complete one in the file). The rig's own "sweep finished" after its
    // reboot says it visited every cell again.
    QTRY_VERIFY2_WITH_TIMEOUT(station.rigFinishedSinceReboot(), "the rebooted rig did not finish its sweep",
                              kSweepTimeoutMs);
    QTRY_VERIFY2_WITH_TIMEOUT(wizard.button(QWizard::NextButton)->isEnabled(), qPrintable(wizard.statusText()),
                              kSweepTimeoutMs);
    QCOMPARE(wizard.progress()->completeCells(), smallGrid().cellCount());
    QSignalSpy stopped(&station.pipeline, &PipelineHost::sweepStopped);
    wizard.next();
    QCOMPARE(wizard.currentId(), int(SweepWizard::DonePage));
    QTRY_COMPARE_WITH_TIMEOUT(stopped.count(), 1, kBoardTimeoutMs);
    QCOMPARE(stopped.at(0).at(0).toString(), path);

    const std::unique_ptr<SessionReader> reader = openReader(path);
    QVERIFY(reader);
    Result<CovarianceMap> map = readCovarianceMap(*reader, SweepEstimateSource::Exact);
    QVERIFY2(map, map ? "" : map.error().c_str());
    QCOMPARE(map->cellCount(), smallGrid().cellCount());
    for (const CellFigures &cell : map->figures())
        QVERIFY2(cell.readings >= kReadings, qPrintable(QStringLiteral("a cell has %1 readings").arg(cell.readings)));
    Result<RecordedSweepProgress> recorded = readSweepProgress(*reader);
    QVERIFY(recorded);
    QCOMPARE(recorded->completeCells(), smallGrid().cellCount());

    // The done page opens the map of the file.
    station.button("sweepOpenMap")->click();
    QWidget *maps = station.window->findChild<QWidget *>(QStringLiteral("covarianceMapView"));
    QVERIFY(maps);
    QTRY_VERIFY_WITH_TIMEOUT(maps->isVisible(), kBoardTimeoutMs);
}

void TestSweepWizard::aManualRigSweepIsRedoneClosedAndResumedFromItsFile()
{
    QTemporaryDir folder;
    const QString path = folder.filePath(QStringLiteral("manual.db"));
    Station station(staticReceiver());
    SweepWizard &wizard = *station.wizard;
    QTRY_VERIFY_WITH_TIMEOUT(station.boardConnected(), kBoardTimeoutMs);
    station.start(path, false, false, manualGrid());
    if (QTest::currentTestFailed())
        return;
    QTRY_COMPARE_WITH_TIMEOUT(wizard.run(), SweepWizard::Run::Running, kBoardTimeoutMs);
    QPushButton *capture = station.button("sweepCapture");
    QCOMPARE(wizard.cellToCapture(), std::optional<std::uint32_t>(0));
    QVERIFY(capture->isEnabled());
    QVERIFY(!station.button("sweepRedoPrevious")->isEnabled());
    QVERIFY(!station.button("sweepRebootBoard")->isVisible());
    capture->click();
    QTRY_VERIFY2_WITH_TIMEOUT(complete(wizard, 0), qPrintable(wizard.statusText()), kSweepTimeoutMs);
    QTRY_COMPARE_WITH_TIMEOUT(wizard.cellToCapture(), std::optional<std::uint32_t>(1), kBoardTimeoutMs);
    capture->click();
    QTRY_VERIFY_WITH_TIMEOUT(complete(wizard, 1), kSweepTimeoutMs);
    // Redo the cell just done, and pause it midway: it is no longer done.
    QTRY_VERIFY_WITH_TIMEOUT(station.button("sweepRedoPrevious")->isEnabled(), kBoardTimeoutMs);
    station.button("sweepRedoPrevious")->click();
    QTRY_VERIFY_WITH_TIMEOUT(wizard.progress()->capturing == std::optional<std::uint32_t>(1), kBoardTimeoutMs);
    QTRY_VERIFY_WITH_TIMEOUT(station.button("sweepPause")->isEnabled(), kBoardTimeoutMs);
    station.button("sweepPause")->click();
    QTRY_VERIFY_WITH_TIMEOUT(wizard.progress()->paused, kBoardTimeoutMs);
    QVERIFY(!wizard.progress()->isComplete(1));
    QCOMPARE(station.button("sweepPause")->text(), QStringLiteral("Resume"));
    // Resume captures it again; then the wizard is closed midway.
    station.button("sweepPause")->click();
    QTRY_VERIFY_WITH_TIMEOUT(complete(wizard, 1), kSweepTimeoutMs);
    QSignalSpy stopped(&station.pipeline, &PipelineHost::sweepStopped);
    wizard.reject();
    QTRY_COMPARE_WITH_TIMEOUT(stopped.count(), 1, kBoardTimeoutMs);
    QTRY_VERIFY_WITH_TIMEOUT(wizard.statusText().contains(QStringLiteral("resume it")), kBoardTimeoutMs);

    // Resumed from the file: its grid, its two cells done, cell 3 next.
    station.start(path, false, true, SweepGrid{});
    if (QTest::currentTestFailed())
        return;
    QTRY_COMPARE_WITH_TIMEOUT(wizard.run(), SweepWizard::Run::Running, kBoardTimeoutMs);
    QCOMPARE(wizard.progress()->grid, manualGrid());
    QCOMPARE(wizard.progress()->completeCells(), std::size_t{2});
    QCOMPARE(wizard.cellToCapture(), std::optional<std::uint32_t>(2));
    if (const QByteArray shot = qgetenv("RELOKI_SWEEP_SCREENSHOT"); !shot.isEmpty())
        QVERIFY(wizard.grab().save(QString::fromLocal8Bit(shot)));
    capture->click();
    QTRY_VERIFY2_WITH_TIMEOUT(wizard.button(QWizard::NextButton)->isEnabled(), qPrintable(wizard.statusText()),
                              kSweepTimeoutMs);
    wizard.next();
    QTRY_COMPARE_WITH_TIMEOUT(stopped.count(), 2, kBoardTimeoutMs);

    const std::unique_ptr<SessionReader> reader = openReader(path);
    QVERIFY(reader);
    Result<RecordedSweepProgress> recorded = readSweepProgress(*reader);
    QVERIFY2(recorded, recorded ? "" : recorded.error().c_str());
    QCOMPARE(recorded->completeCells(), manualGrid().cellCount());
    QCOMPARE(recorded->readingsByCell, wizard.progress()->readingsByCell);
    Result<SweepCellIndex> index = SweepCellIndex::read(*reader);
    QVERIFY(index);
    // Cells 0 and 1, cell 1 twice more (the redo paused, then resumed), then 2.
    QCOMPARE(index->cells().size(), std::size_t{5});
    int superseded = 0;
    for (const RecordedSweepCell &cell : index->cells())
        superseded += cell.superseded ? 1 : 0;
    QCOMPARE(superseded, 2);
    QVERIFY(index->cells()[4].slot != index->cells()[0].slot); // the resumed run's slot
}

void TestSweepWizard::aNewSweepIntoAnExistingFileIsRefused()
{
    QTemporaryDir folder;
    const QString path = folder.filePath(QStringLiteral("taken.db"));
    {
        QFile taken(path);
        QVERIFY(taken.open(QIODevice::WriteOnly));
        taken.write("mine\n");
    }
    Station station(staticReceiver());
    SweepWizard &wizard = *station.wizard;
    QTRY_VERIFY_WITH_TIMEOUT(station.boardConnected(), kBoardTimeoutMs);
    station.start(path, false, false, manualGrid());
    if (QTest::currentTestFailed())
        return;
    QTRY_COMPARE_WITH_TIMEOUT(wizard.run(), SweepWizard::Run::Failed, kBoardTimeoutMs);
    QVERIFY2(wizard.statusText().contains(QStringLiteral("exists already")), qPrintable(wizard.statusText()));
    QFile taken(path);
    QVERIFY(taken.open(QIODevice::ReadOnly));
    QCOMPARE(taken.readAll(), QByteArray("mine\n"));
}

void TestSweepWizard::aSweepCountsAndTimesOnlyTheReadingsOfTheSourceChosen()
{
    // Board 3 hears neighbours 1 and 2, about 10 RPPs a second each.
    QTemporaryDir folder;
    Station station(staticReceiver());
    SweepWizard &wizard = *station.wizard;
    QTRY_VERIFY_WITH_TIMEOUT(station.boardConnected(), kBoardTimeoutMs);
    const auto heard = [&](std::uint16_t id) {
        for (const NeighbourView &neighbour : station.window->lastSnapshot().neighbours) {
            if (neighbour.slot == 0 && neighbour.neighbourId == id)
                return true;
        }
        return false;
    };
    QTRY_VERIFY_WITH_TIMEOUT(heard(1) && heard(2), kBoardTimeoutMs);

    // The first sweep takes the source the wizard offers; the second the
    // one picked in the wizard's source picker.
    for (const bool picked : {false, true}) {
        const QString path = folder.filePath(picked ? QStringLiteral("picked.db") : QStringLiteral("offered.db"));
        std::optional<int> chosen;
        if (picked) {
            station.window->findChild<QAction *>(QStringLiteral("sweepAction"))->trigger();
            auto *source = wizard.findChild<QComboBox *>(QStringLiteral("sweepSource"));
            QVERIFY2(source, "the sweep wizard has no source picker");
            const int neighbour2 = source->findData(2);
            QVERIFY2(neighbour2 >= 0, "the source picker does not list neighbour 2");
            QVERIFY2(source->itemText(neighbour2).contains(QStringLiteral("neighbour 2"), Qt::CaseInsensitive),
                     qPrintable(source->itemText(neighbour2)));
            QVERIFY(source->findData(1) >= 0);
            source->setFocus();
            QTest::keyClick(source, Qt::Key_Home);
            while (source->currentIndex() != neighbour2 && source->currentIndex() + 1 < source->count())
                QTest::keyClick(source, Qt::Key_Down);
            QCOMPARE(source->currentData().toInt(), 2);
            chosen = 2;
        }
        station.start(path, false, false, oneCell());
        if (QTest::currentTestFailed())
            return;
        QTRY_COMPARE_WITH_TIMEOUT(wizard.run(), SweepWizard::Run::Running, kBoardTimeoutMs);
        station.button("sweepCapture")->click();
        QTRY_VERIFY2_WITH_TIMEOUT(complete(wizard, 0), qPrintable(wizard.statusText()), kSweepTimeoutMs);
        const SweepProgress live = *wizard.progress();
        // The capture page says whose readings it counts.
        if (auto *says = wizard.findChild<QLabel *>(QStringLiteral("sweepSourceText")); says && chosen) {
            QVERIFY2(says->text().contains(QStringLiteral("neighbour 2"), Qt::CaseInsensitive) &&
                         says->text().contains(QStringLiteral("board 3"), Qt::CaseInsensitive),
                     qPrintable(says->text()));
        } else if (chosen) {
            QFAIL("the capture page does not say whose readings it counts");
        }
        QSignalSpy stopped(&station.pipeline, &PipelineHost::sweepStopped);
        wizard.reject();
        QTRY_COMPARE_WITH_TIMEOUT(stopped.count(), 1, kBoardTimeoutMs);

        const std::unique_ptr<SessionReader> reader = openReader(path);
        QVERIFY(reader);
        const VisitReadings visit = readingsOfTheVisit(*reader);
        QVERIFY2(visit.count.size() == 2, qPrintable(QStringLiteral("the visit holds %1").arg(visit.text())));
        // The cell's readings are one neighbour's: the wizard counted
        // exactly those, and timed them.
        const QString counted = QStringLiteral("the wizard counted %1 readings at %2/s; the visit holds %3")
                                    .arg(live.readingsOf(0))
                                    .arg(live.readingsPerSecond)
                                    .arg(visit.text());
        if (!chosen) {
            for (const auto &[neighbour, readings] : visit.count) {
                if (std::size_t(readings) == live.readingsOf(0))
                    chosen = neighbour;
            }
        }
        QVERIFY2(chosen && std::size_t(visit.count.at(*chosen)) == live.readingsOf(0), qPrintable(counted));
        QVERIFY2(std::abs(live.readingsPerSecond - visit.readingsPerSecond(*chosen)) <
                     0.05 * visit.readingsPerSecond(*chosen),
                 qPrintable(counted));
        // The file's readers take the same readings: resuming, and the map.
        Result<RecordedSweepProgress> recorded = readSweepProgress(*reader);
        QVERIFY2(recorded, recorded ? "" : recorded.error().c_str());
        QCOMPARE(recorded->readingsByCell, live.readingsByCell);
        Result<CovarianceMap> map = readCovarianceMap(*reader, SweepEstimateSource::Board);
        QVERIFY2(map, map ? "" : map.error().c_str());
        QCOMPARE(map->figures().size(), std::size_t{1});
        QCOMPARE(std::size_t(map->figures().front().readings), live.readingsOf(0));
    }
}

void TestSweepWizard::theGridPresetsFillTheGridAndAnEditedOneIsCustom()
{
    Station station(staticReceiver());
    SweepWizard &wizard = *station.wizard;
    station.window->findChild<QAction *>(QStringLiteral("sweepAction"))->trigger();
    QVERIFY(wizard.isVisible());
    auto *preset = wizard.findChild<QComboBox *>(QStringLiteral("sweepGridPreset"));
    QVERIFY(preset);
    auto box = [&](const char *name) { return wizard.findChild<QDoubleSpinBox *>(QString::fromLatin1(name)); };
    for (const char *name : {"coarse", "between", "paper"}) {
        const int index = preset->findData(QString::fromLatin1(name));
        QVERIFY2(index >= 0, name);
        preset->setCurrentIndex(index);
        const SweepGrid grid = *SweepGrid::named(name);
        QCOMPARE(box("sweepPanMin")->value(), grid.panMinDeg);
        QCOMPARE(box("sweepPanMax")->value(), grid.panMaxDeg);
        QCOMPARE(box("sweepPanStep")->value(), grid.panStepDeg);
        QCOMPARE(box("sweepTiltMin")->value(), grid.tiltMinDeg);
        QCOMPARE(box("sweepTiltMax")->value(), grid.tiltMaxDeg);
        QCOMPARE(box("sweepRangeMax")->value(), grid.rangeMaxM);
    }
    // An edit makes it the user's grid; edited back, the preset again.
    box("sweepPanMin")->setValue(-172.5);
    QCOMPARE(preset->currentData().toString(), QStringLiteral("custom"));
    box("sweepPanMax")->setValue(172.5);
    box("sweepTiltMin")->setValue(-82.5);
    box("sweepTiltMax")->setValue(82.5);
    QCOMPARE(preset->currentData().toString(), QStringLiteral("between"));
    if (const QByteArray shot = qgetenv("RELOKI_SWEEP_PRESET_SCREENSHOT"); !shot.isEmpty())
        QVERIFY(wizard.grab().save(QString::fromLocal8Bit(shot)));
    wizard.reject();
}

void TestSweepWizard::thePapersGridFromTheWizardShowsThePapersFindingsOnBothArrays()
{
    QTemporaryDir folder;
    std::map<ArrayKind, std::vector<test::FindingCell>> maps;
    for (const ArrayKind array : {ArrayKind::Rta, ArrayKind::Orthogonal}) {
        // The paper's grid with 4 readings a cell, as test_covmap_cli sweeps
        // it from the command line: 2,275 cells in about 10 simulated minutes.
        SweepGrid paper;
        paper.readingsPerCell = 4;
        sim::SimLinkSettings settings = sweepRig();
        static_cast<SweepGrid &>(settings.scenario.sweep) = paper;
        settings.scenario.array = array;
        settings.speed = 100.0;
        const QString path =
            folder.filePath(array == ArrayKind::Rta ? QStringLiteral("rta.db") : QStringLiteral("orthogonal.db"));
        Station station(settings);
        SweepWizard &wizard = *station.wizard;
        QTRY_VERIFY_WITH_TIMEOUT(station.boardConnected(), kBoardTimeoutMs);
        station.start(path, true, false, paper);
        if (QTest::currentTestFailed())
            return;
        QTRY_COMPARE_WITH_TIMEOUT(wizard.run(), SweepWizard::Run::Running, kBoardTimeoutMs);
        station.button("sweepRebootBoard")->click();
        QElapsedTimer clock;
        clock.start();
        while (!wizard.button(QWizard::NextButton)->isEnabled() && clock.elapsed() < kSweepTimeoutMs) {
            QTest::qWait(5000);
            qInfo("%s: %zu of %zu cells after %lld s", array == ArrayKind::Rta ? "rta" : "orthogonal",
                  wizard.progress() ? wizard.progress()->completeCells() : 0, paper.cellCount(),
                  clock.elapsed() / 1000);
        }
        // -1: no cell is missing (or there is no progress to ask).
        const std::optional<std::uint32_t> missing =
            wizard.progress() ? wizard.progress()->nextIncomplete() : std::nullopt;
        const int missingCell = missing.has_value() ? static_cast<int>(missing.value()) : -1;
        const int missingReadings =
            missingCell >= 0 ? int(wizard.progress()->readingsOf(std::uint32_t(missingCell))) : -1;
        QVERIFY2(wizard.button(QWizard::NextButton)->isEnabled(),
                 qPrintable(wizard.statusText() +
                            QStringLiteral("; cell %1 has %2 readings").arg(missingCell).arg(missingReadings)));
        QSignalSpy stopped(&station.pipeline, &PipelineHost::sweepStopped);
        wizard.next();
        QTRY_COMPARE_WITH_TIMEOUT(stopped.count(), 1, kBoardTimeoutMs);

        const std::unique_ptr<SessionReader> reader = openReader(path);
        QVERIFY(reader);
        Result<CovarianceMap> map = readCovarianceMap(*reader, SweepEstimateSource::Exact);
        QVERIFY2(map, map ? "" : map.error().c_str());
        QCOMPARE(map->cellCount(), paper.cellCount());
        for (const CellFigures &cell : map->figures()) {
            QVERIFY(cell.readings >= paper.readingsPerCell);
            maps[array].push_back(
                {cell.cell.panDeg, cell.cell.tiltDeg, cell.azAbsErrDeg, cell.elAbsErrDeg, cell.gcErrDeg});
        }
    }
    // The RTA ahead of the orthogonal array at high elevations depends on
    // the seed and the moment the rig restarted; the command line's test
    // checks it on a fixed sweep.
    const std::vector<std::string> missed =
        test::papersFindingsMissed(maps[ArrayKind::Rta], maps[ArrayKind::Orthogonal], false);
    std::string all;
    for (const std::string &finding : missed)
        all += finding + "; ";
    QVERIFY2(missed.empty(), all.c_str());
}

QTEST_MAIN(TestSweepWizard)
#include "test_sweep_wizard.moc"
