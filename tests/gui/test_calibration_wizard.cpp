// The calibration wizard in the station window (label gl, a real X
// server): against the in-process simulated sweep rig through the
// PipelineHost it recovers the simulator's injected per-pair offsets within
// 1 deg, writes them with read-back (the board then holds them) and saves
// to flash, and a second calibration finds nothing left to correct; a
// capture cancelled midway writes nothing; a board that goes away midway
// stops the capture with a clear message.
//
// RELOKI_CALIBRATION_SCREENSHOT=FILE.png saves the results page after the
// write (docs/images/calibration-wizard.png comes from it).

#include "Angles.h"
#include "AntennaPairs.h"
#include "CalibrationWizard.h"
#include "Carrier.h"
#include "ConfigDocument.h"
#include "ConfigEditor.h"
#include "MainWindow.h"
#include "PipelineHost.h"
#include "RadioPhysics.h"
#include "SceneView.h"
#include "SimLink.h"
#include "StationState.h"

#include <QAction>
#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QRadioButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QTest>

#include <array>
#include <cmath>
#include <memory>
#include <optional>

using namespace reloki;

namespace {

constexpr int kBoardTimeoutMs = 20000;
constexpr int kCaptureTimeoutMs = 180000;
constexpr std::uint16_t kRig = 1;
constexpr int kReadings = 300;

/// The sweep of test_calibrate_cli: 1.5 to 3 m, tilt 0..30 deg (above the
/// error regions), a full turn of pan per tilt so the azimuth ripple
/// averages out, 5 readings a cell; at speed 3 it outlasts several
/// calibrations of 200 readings.
sim::SimLinkSettings sweepRig(std::uint64_t seed)
{
    sim::SimLinkSettings settings;
    settings.scenario.kind = sim::ScenarioKind::Sweep;
    settings.scenario.seed = seed;
    sim::SweepGrid &grid = settings.scenario.sweep;
    grid.panMinDeg = -180.0;
    grid.panMaxDeg = 165.0;
    grid.panStepDeg = 15.0;
    grid.tiltMinDeg = 0.0;
    grid.tiltMaxDeg = 30.0;
    grid.tiltStepDeg = 10.0;
    grid.rangeMinM = 1.5;
    grid.rangeMaxM = 3.0;
    grid.rangeStepM = 0.5;
    grid.readingsPerCell = 5;
    settings.boardId = kRig;
    settings.speed = 3.0;
    return settings;
}

/// What calibration must find on the rig of `seed`: minus each pair's cable
/// offset difference, in degrees.
std::array<double, kPairCount> expectedBiasesDeg(std::uint64_t seed)
{
    const sim::RadioPhysics truth(seed, kRig, ArrayKind::Rta);
    const std::array<double, kPairCount> injected = truth.pairOffsetsRad(*Carrier::forChannel(5));
    std::array<double, kPairCount> expected{};
    for (std::size_t pair = 0; pair < kPairCount; ++pair)
        expected[pair] = radToDeg(wrapAngle(-injected[pair]));
    return expected;
}

double angleDifferenceDeg(double aDeg, double bDeg) { return radToDeg(wrapAngle(degToRad(aDeg - bDeg))); }

/// The window on the sweep rig, with its own state and pipeline, as
/// station_main composes them.
struct Station {
    StationState state;
    PipelineHost pipeline{state};
    std::unique_ptr<MainWindow> window;
    CalibrationWizard *wizard = nullptr;

    explicit Station(std::uint64_t seed)
    {
        pipeline.addSimulatedBoard(sweepRig(seed));
        window = std::make_unique<MainWindow>(StationOptions{}, state, pipeline, SceneBackend::OpenGl);
        wizard = window->calibrationWizard();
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
            if (board.slot == 0 && board.state == BoardState::Connected)
                return true;
        }
        return false;
    }
    /// Tools > Calibrate…, then the setup page's Next with the sweep as
    /// the known direction.
    void startSweepCalibration()
    {
        window->findChild<QAction *>(QStringLiteral("calibrateAction"))->trigger();
        QVERIFY(wizard->isVisible());
        QCOMPARE(wizard->currentId(), int(CalibrationWizard::SetupPage));
        wizard->selectBoard(0);
        QVERIFY(wizard->findChild<QRadioButton *>(QStringLiteral("calibrationFromSweep"))->isChecked());
        auto *readings = wizard->findChild<QSpinBox *>(QStringLiteral("calibrationReadings"));
        // As many as test_calibrate_cli takes: two calibrations of 300
        // agree to well within 1 deg.
        readings->setValue(kReadings);
        wizard->next();
        QCOMPARE(wizard->currentId(), int(CalibrationWizard::CapturePage));
        QCOMPARE(wizard->captureState(), CalibrationWizard::Capture::Running);
    }
    int progressValue() const
    {
        return wizard->findChild<QProgressBar *>(QStringLiteral("calibrationProgress"))->value();
    }
    /// The board's values as a fresh read all returns them.
    std::optional<ParameterValues> readBoard()
    {
        std::optional<ParameterValues> read;
        const QMetaObject::Connection connection =
            QObject::connect(&pipeline, &PipelineHost::parametersRead, window.get(),
                             [&read](int slot, bool ok, const QString &, const ParameterValues &values) {
                                 if (slot == 0 && ok)
                                     read = values;
                             });
        pipeline.readParameters(0);
        if (!QTest::qWaitFor([&read] { return read.has_value(); }, kBoardTimeoutMs))
            qWarning("the board did not answer a read all");
        QObject::disconnect(connection);
        return read;
    }
};

/// The board connected, a sweep calibration started and `kept` readings
/// in; false (with the test failed) when not.
bool captureUnderway(Station &station, int kept)
{
    if (!QTest::qWaitFor([&station] { return station.boardConnected(); }, kBoardTimeoutMs)) {
        QTest::qFail("the simulated rig did not connect", __FILE__, __LINE__);
        return false;
    }
    station.startSweepCalibration();
    if (QTest::currentTestFailed())
        return false;
    if (!QTest::qWaitFor([&station, kept] { return station.progressValue() >= kept; }, kCaptureTimeoutMs)) {
        QTest::qFail(qPrintable(station.wizard->captureStatusText()), __FILE__, __LINE__);
        return false;
    }
    return true;
}

double realValue(const ParameterValues &values, const std::string &name)
{
    const auto found = values.find(name);
    return found != values.end() && std::holds_alternative<double>(found->second) ? std::get<double>(found->second)
                                                                                  : NAN;
}

} // namespace

class TestCalibrationWizard : public QObject {
    Q_OBJECT
private slots:
    void initTestCase();
    void aSweepRecoversTheInjectedOffsetsWritesThemAndASecondFindsNothingLeft();
    void cancellingMidCaptureWritesNothing();
    void aBoardThatGoesAwayMidCaptureStopsItWithAClearMessage();
    void aFixedPoseMustBeConfirmedAndASweepingBoardRefusesIt();
};

void TestCalibrationWizard::initTestCase()
{
    QString reason;
    QVERIFY2(SceneView::isSupported(&reason), qPrintable(reason));
}

void TestCalibrationWizard::aSweepRecoversTheInjectedOffsetsWritesThemAndASecondFindsNothingLeft()
{
    constexpr std::uint64_t kSeed = 5;
    Station station(kSeed);
    CalibrationWizard &wizard = *station.wizard;
    QTRY_VERIFY_WITH_TIMEOUT(station.boardConnected(), kBoardTimeoutMs);
    QCOMPARE(wizard.findChild<QSpinBox *>(QStringLiteral("calibrationReadings"))->value(),
             CalibrationWizard::kDefaultReadings);
    QCOMPARE(wizard.findChild<QSpinBox *>(QStringLiteral("calibrationWarmUp"))->value(),
             CalibrationWizard::kDefaultWarmUp);
    station.startSweepCalibration();
    if (QTest::currentTestFailed())
        return;
    QTRY_VERIFY2_WITH_TIMEOUT(wizard.captureState() == CalibrationWizard::Capture::Complete,
                              qPrintable(wizard.captureStatusText()), kCaptureTimeoutMs);
    QCOMPARE(station.progressValue(), kReadings);
    wizard.next();
    QCOMPARE(wizard.currentId(), int(CalibrationWizard::ResultsPage));

    // A copy: the next capture replaces the wizard's result.
    const CalibrationResult result = *wizard.result();
    QVERIFY(result.fromSweep);
    QCOMPARE(result.neighbour, std::uint16_t{2});
    QCOMPARE(result.readings, std::size_t{kReadings});
    QCOMPARE(result.warmUpDiscarded, std::size_t{10});
    QVERIFY(result.biases);
    QVERIFY(result.range); // a sweep gives distances too
    const std::array<double, kPairCount> expected = expectedBiasesDeg(kSeed);
    const auto *table = wizard.findChild<QTableWidget *>(QStringLiteral("calibrationBiasTable"));
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        const double foundDeg = radToDeg(result.biases->calibratedRad[pair]);
        QVERIFY2(std::abs(angleDifferenceDeg(foundDeg, expected[pair])) < 1.0,
                 qPrintable(QStringLiteral("%1: found %2 deg, expected %3 deg")
                                .arg(QString::fromStdString(pairLabel(pair)))
                                .arg(foundDeg)
                                .arg(expected[pair])));
        QCOMPARE(result.biases->nowRad[pair], 0.0);
        QCOMPARE(table->item(int(pair), CalibrationWizard::CalibratedColumn)->text(),
                 QString::number(foundDeg, 'f', 2));
    }
    QVERIFY2(result.biases->after.medianDeg < 0.5 * result.biases->before.medianDeg,
             qPrintable(QStringLiteral("median %1 -> %2 deg")
                            .arg(result.biases->before.medianDeg)
                            .arg(result.biases->after.medianDeg)));
    QVERIFY(wizard.findChild<QLabel *>(QStringLiteral("calibrationErrorBefore"))
                ->text()
                .startsWith(QStringLiteral("median ")));

    // Write: each value verified by read-back, the outcome per parameter.
    auto *write = wizard.findChild<QPushButton *>(QStringLiteral("calibrationWrite"));
    auto *save = wizard.findChild<QPushButton *>(QStringLiteral("calibrationSave"));
    QVERIFY(write->isEnabled());
    QVERIFY(!save->isEnabled());
    QTest::mouseClick(write, Qt::LeftButton);
    QCOMPARE(wizard.writes().size(), kPairCount + 1);
    QTRY_VERIFY2_WITH_TIMEOUT(wizard.writesFinished(), qPrintable(wizard.writeStatusText()), kBoardTimeoutMs);
    QVERIFY2(wizard.allWritesVerified(), qPrintable(wizard.writeStatusText()));
    QCOMPARE(wizard.writeStatusText(), QStringLiteral("verified 7 of 7"));
    QVERIFY(save->isEnabled());
    QTest::mouseClick(save, Qt::LeftButton);
    QTRY_COMPARE_WITH_TIMEOUT(wizard.saveStatusText(), QStringLiteral("saved to flash"), kBoardTimeoutMs);
    if (const QByteArray shot = qgetenv("RELOKI_CALIBRATION_SCREENSHOT"); !shot.isEmpty())
        QVERIFY(wizard.grab().save(QString::fromLocal8Bit(shot)));

    // The board holds what was written, and the editor shows it.
    const std::optional<ParameterValues> board = station.readBoard();
    QVERIFY(board);
    ConfigDocument &document = station.window->configEditor()->document();
    for (const auto &[name, value] : wizard.writes()) {
        QCOMPARE(realValue(*board, name), std::get<double>(value));
        QTRY_VERIFY_WITH_TIMEOUT(document.baselineValue(name) &&
                                     std::get<double>(*document.baselineValue(name)) == std::get<double>(value),
                                 kBoardTimeoutMs);
    }

    // A second calibration on later cells: the biases in force are the
    // written ones and it finds almost nothing to change.
    const std::vector<std::pair<std::string, ParameterValue>> written = wizard.writes();
    wizard.accept();
    station.startSweepCalibration();
    if (QTest::currentTestFailed())
        return;
    QTRY_VERIFY2_WITH_TIMEOUT(wizard.captureState() == CalibrationWizard::Capture::Complete,
                              qPrintable(wizard.captureStatusText()), kCaptureTimeoutMs);
    wizard.next();
    const CalibrationResult again = *wizard.result();
    QVERIFY(again.biases);
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        QCOMPARE(radToDeg(again.biases->nowRad[pair]), std::get<double>(written[pair].second));
        const double changeDeg = radToDeg(wrapAngle(again.biases->calibratedRad[pair] - again.biases->nowRad[pair]));
        QVERIFY2(std::abs(changeDeg) < 1.0,
                 qPrintable(
                     QStringLiteral("%1: change %2 deg").arg(QString::fromStdString(pairLabel(pair))).arg(changeDeg)));
    }
    QVERIFY(again.biases->before.medianDeg < 0.5 * result.biases->before.medianDeg);
}

void TestCalibrationWizard::cancellingMidCaptureWritesNothing()
{
    Station station(6);
    CalibrationWizard &wizard = *station.wizard;
    if (!captureUnderway(station, 20))
        return;
    QTest::mouseClick(wizard.findChild<QPushButton *>(QStringLiteral("calibrationCancelCapture")), Qt::LeftButton);
    QCOMPARE(wizard.captureState(), CalibrationWizard::Capture::Cancelled);
    QVERIFY(wizard.captureStatusText().contains(QStringLiteral("nothing was written")));
    QVERIFY(!wizard.button(QWizard::NextButton)->isEnabled());

    // Long enough for most of the readings to have come in: no result arrives
    // and nothing reaches the board.
    QTest::qWait(8000);
    QCOMPARE(wizard.captureState(), CalibrationWizard::Capture::Cancelled);
    QVERIFY(!wizard.result());
    QVERIFY(wizard.writes().empty());
    const std::optional<ParameterValues> board = station.readBoard();
    QVERIFY(board);
    for (std::size_t pair = 0; pair < kPairCount; ++pair)
        QCOMPARE(realValue(*board, biasParameterName(pair)), 0.0);
    QCOMPARE(realValue(*board, "twr.range_offset_m"), 0.0);

    // Back starts over; the wizard captures again from scratch.
    wizard.back();
    QCOMPARE(wizard.currentId(), int(CalibrationWizard::SetupPage));
}

void TestCalibrationWizard::aBoardThatGoesAwayMidCaptureStopsItWithAClearMessage()
{
    Station station(7);
    CalibrationWizard &wizard = *station.wizard;
    if (!captureUnderway(station, 10))
        return;
    station.pipeline.closeBoard(0);
    QTRY_COMPARE_WITH_TIMEOUT(wizard.captureState(), CalibrationWizard::Capture::Failed, kBoardTimeoutMs);
    QVERIFY2(wizard.captureStatusText().contains(QStringLiteral("the board went away mid-capture")),
             qPrintable(wizard.captureStatusText()));
    QVERIFY(wizard.captureStatusText().contains(QStringLiteral("nothing was written")));
    QVERIFY(!wizard.result());
    QVERIFY(!wizard.button(QWizard::NextButton)->isEnabled());
    // The window goes on.
    station.window->refreshViews();
    QVERIFY(station.window->isVisible());
}

void TestCalibrationWizard::aFixedPoseMustBeConfirmedAndASweepingBoardRefusesIt()
{
    Station station(8);
    CalibrationWizard &wizard = *station.wizard;
    QTRY_VERIFY_WITH_TIMEOUT(station.boardConnected(), kBoardTimeoutMs);
    station.window->findChild<QAction *>(QStringLiteral("calibrateAction"))->trigger();
    wizard.selectBoard(0);
    wizard.findChild<QRadioButton *>(QStringLiteral("calibrationFixedPose"))->setChecked(true);
    QVERIFY(!wizard.button(QWizard::NextButton)->isEnabled());
    auto *confirmed = wizard.findChild<QCheckBox *>(QStringLiteral("calibrationPoseConfirmed"));
    confirmed->setChecked(true);
    QVERIFY(wizard.button(QWizard::NextButton)->isEnabled());
    // Changing the pose takes the confirmation back.
    wizard.findChild<QDoubleSpinBox *>(QStringLiteral("calibrationAzimuth"))->setValue(30.0);
    QVERIFY(!confirmed->isChecked());
    QVERIFY(!wizard.button(QWizard::NextButton)->isEnabled());
    confirmed->setChecked(true);
    wizard.next();
    QCOMPARE(wizard.currentId(), int(CalibrationWizard::CapturePage));
    QTRY_COMPARE_WITH_TIMEOUT(wizard.captureState(), CalibrationWizard::Capture::Failed, kCaptureTimeoutMs);
    QVERIFY2(wizard.captureStatusText().contains(QStringLiteral("contradicts the fixed pose")),
             qPrintable(wizard.captureStatusText()));
}

QTEST_MAIN(TestCalibrationWizard)
#include "test_calibration_wizard.moc"
