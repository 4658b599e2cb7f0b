// CalibrationRun on a pipeline board behind a FakeLink: sweep cell markers
// and RPPs with known per-antenna offsets in, the circular-mean biases and
// progress out; a fixed pose contradicted by a sweeping board, a second
// neighbour and a lost port each end the run with one failure.
#include "Angles.h"
#include "CalibrationRun.h"
#include "Direction.h"
#include "FakeLink.h"
#include "MeasurementModel.h"
#include "ParameterSchema.h"
#include "Pipeline.h"
#include "StationSamples.h"
#include "StationState.h"

#include <QSignalSpy>

#include <gtest/gtest.h>

#include <array>
#include <cmath>

using namespace reloki;
using reloki::test::FakeLink;

namespace {

// Cable offsets per antenna (rad): what calibration must undo.
constexpr std::array<double, kAntennaCount> kOffsetsRad{0.20, -0.15, 0.05, -0.30};

proto::RppReport rppFrom(const ArrayGeometry &geometry, std::uint16_t source, const Eigen::Vector3d &u, double range)
{
    proto::RppReport report;
    report.sourceId = source;
    report.twrOk = true;
    report.rangeM = static_cast<float>(range);
    const auto phases = idealPhasesOfArrival(geometry, u, 0.4);
    for (std::size_t n = 0; n < 4; ++n) {
        const double measured = phases[n] + kOffsetsRad[n];
        report.antennas[n].i = static_cast<std::int16_t>(std::lround(8000.0 * std::cos(measured)));
        report.antennas[n].q = static_cast<std::int16_t>(std::lround(8000.0 * std::sin(measured)));
    }
    report.boardStatus = proto::BoardBearingStatus::Ok;
    return report;
}

struct Fixture {
    explicit Fixture(CalibrationCollectorOptions options)
    {
        auto owned = std::make_unique<FakeLink>();
        link = owned.get();
        slot = pipeline.addBoard(std::move(owned));
        link->deliver(test::rtaBoardInfo(1), seq++, time += 1000);
        run = std::make_unique<CalibrationRun>(slot, pipeline.session(slot), pipeline.estimator(slot), options);
        QObject::connect(&pipeline, &Pipeline::sampleAdded, run.get(), &CalibrationRun::addSample);
    }
    void send(const proto::Message &m) { link->deliver(m, seq++, time += 50000); }
    const ArrayGeometry &geometry() const { return pipeline.estimator(slot).settings().geometry; }
    /// A sweep cell at (pan, tilt) and `readings` RPPs from `source` there.
    void cell(double panDeg, double tiltDeg, int readings, std::uint16_t source = 2)
    {
        send(proto::CellMarker{cellIndex++, 2.0f, float(degToRad(panDeg)), float(degToRad(tiltDeg)),
                               std::uint16_t(readings)});
        for (int n = 0; n < readings; ++n)
            send(rppFrom(geometry(), source, directionFromAzEl(degToRad(panDeg), degToRad(tiltDeg)), 2.1));
    }
    StationState state;
    Pipeline pipeline{state};
    FakeLink *link = nullptr;
    int slot = -1;
    std::uint16_t seq = 0;
    std::uint64_t time = 0;
    std::uint32_t cellIndex = 0;
    std::unique_ptr<CalibrationRun> run;
};

CalibrationCollectorOptions sweepOptions(std::size_t readings, std::size_t warmUp)
{
    CalibrationCollectorOptions options;
    options.readings = readings;
    options.warmUp = warmUp;
    return options;
}

/// Ten readings of a neighbour straight ahead.
CalibrationCollectorOptions fixedPoseOptions()
{
    CalibrationCollectorOptions options = sweepOptions(10, 0);
    options.fixedPose = CalibrationPose{directionFromAzEl(0.0, 0.0), std::nullopt};
    return options;
}

} // namespace

TEST(CalibrationRun, ASweepGivesTheBiasesThatUndoTheOffsetsAndReportsProgress)
{
    Fixture f(sweepOptions(40, 4));
    QSignalSpy progressed(f.run.get(), &CalibrationRun::progressed);
    QSignalSpy finished(f.run.get(), &CalibrationRun::finished);
    QSignalSpy failed(f.run.get(), &CalibrationRun::failed);
    // Readings before start() are not the calibration's.
    f.cell(0.0, 0.0, 5);
    f.run->start({});
    EXPECT_EQ(progressed.count(), 1);
    EXPECT_EQ(f.run->progress().kept, 0u);
    for (double pan = -180.0; pan < 180.0 && finished.isEmpty(); pan += 30.0)
        f.cell(pan, 20.0, 5);
    ASSERT_EQ(finished.count(), 1);
    EXPECT_TRUE(failed.isEmpty());
    EXPECT_FALSE(f.run->isRunning());

    const CalibrationProgress last = f.run->progress();
    EXPECT_EQ(last.kept, 40u);
    EXPECT_EQ(last.count(CalibrationCollector::Outcome::WarmUp), 4u);
    EXPECT_EQ(last.neighbour, std::optional<std::uint16_t>(2));

    const auto result = finished.at(0).at(0).value<CalibrationResult>();
    EXPECT_TRUE(result.fromSweep);
    EXPECT_EQ(result.readings, 40u);
    EXPECT_EQ(result.warmUpDiscarded, 4u);
    ASSERT_TRUE(result.biases);
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        const AntennaPair p = kAntennaPairs[pair];
        const double expected = wrapAngle(-(kOffsetsRad[p.n] - kOffsetsRad[p.o]));
        // int16 I/Q lose a few hundredths of a degree.
        EXPECT_NEAR(radToDeg(wrapAngle(result.biases->calibratedRad[pair] - expected)), 0.0, 0.05) << pairLabel(pair);
        EXPECT_EQ(result.biases->nowRad[pair], 0.0);
    }
    EXPECT_LT(result.biases->after.medianDeg, 0.1);
    EXPECT_GT(result.biases->before.medianDeg, 1.0);
    ASSERT_TRUE(result.range);
    EXPECT_NEAR(result.range->offsetM, -0.1, 1e-4);

    // Done is done: later readings change nothing.
    f.cell(0.0, 0.0, 5);
    EXPECT_EQ(finished.count(), 1);
}

TEST(CalibrationRun, ASweepingBoardContradictsAFixedPose)
{
    Fixture f(fixedPoseOptions());
    QSignalSpy failed(f.run.get(), &CalibrationRun::failed);
    f.run->start({});
    f.cell(0.0, 0.0, 3);
    ASSERT_EQ(failed.count(), 1);
    EXPECT_TRUE(failed.at(0).at(0).toString().contains(QStringLiteral("contradicts the fixed pose")));
}

TEST(CalibrationRun, ASecondNeighbourNobodyChoseFailsIt)
{
    Fixture f(sweepOptions(20, 0));
    QSignalSpy failed(f.run.get(), &CalibrationRun::failed);
    f.run->start({});
    f.cell(0.0, 10.0, 3, 2);
    f.cell(30.0, 10.0, 3, 5);
    ASSERT_EQ(failed.count(), 1);
    EXPECT_EQ(failed.at(0).at(0).toString(),
              QStringLiteral("RPPs come from neighbours 2 and 5: choose the one at the known pose"));
}

TEST(CalibrationRun, RawIqOffOrALostPortEndIt)
{
    {
        Fixture f(sweepOptions(20, 0));
        QSignalSpy failed(f.run.get(), &CalibrationRun::failed);
        f.run->start({{"report.raw_iq", false}});
        ASSERT_EQ(failed.count(), 1);
        EXPECT_TRUE(failed.at(0).at(0).toString().startsWith(QStringLiteral("report.raw_iq is off")));
    }
    Fixture f(sweepOptions(20, 0));
    QSignalSpy failed(f.run.get(), &CalibrationRun::failed);
    f.run->start({});
    f.cell(0.0, 10.0, 3);
    f.link->unplug();
    ASSERT_EQ(failed.count(), 1);
    const QString reason = failed.at(0).at(0).toString();
    EXPECT_TRUE(reason.startsWith(QStringLiteral("the board went away mid-capture"))) << reason.toStdString();
    EXPECT_TRUE(reason.contains(QStringLiteral("fake: port went away"))) << reason.toStdString();
    EXPECT_TRUE(reason.endsWith(QStringLiteral("nothing was written"))) << reason.toStdString();
    f.link->unplug();
    EXPECT_EQ(failed.count(), 1);
}

namespace {

CalibrationRemedies commandLineRemedies()
{
    return CalibrationRemedies{QStringLiteral("give --raw-iq"), QStringLiteral(" of --direction: leave it out"),
                               QStringLiteral("give --neighbour"), QStringLiteral("give --direction")};
}

std::unique_ptr<FakeLink> heldLink(FakeLink *&link)
{
    auto owned = std::make_unique<FakeLink>();
    link = owned.get();
    return owned;
}

/// A run on a board session of its own, as `reloki calibrate` has it: no
/// pipeline; the run estimates the board's RPPs itself.
struct OwnSession {
    explicit OwnSession(CalibrationCollectorOptions options, const proto::BoardInfo &info = test::rtaBoardInfo(1))
        : session(heldLink(link))
    {
        session.start();
        link->deliver(info, seq++, time += 1000);
        run = std::make_unique<CalibrationRun>(session, options, commandLineRemedies());
    }
    void send(const proto::Message &m) { link->deliver(m, seq++, time += 50000); }
    void cell(double panDeg, double tiltDeg, int readings, std::uint16_t source = 2)
    {
        send(proto::CellMarker{cellIndex++, 2.0f, float(degToRad(panDeg)), float(degToRad(tiltDeg)),
                               std::uint16_t(readings)});
        for (int n = 0; n < readings; ++n)
            send(rppFrom(run->estimator().settings().geometry, source,
                         directionFromAzEl(degToRad(panDeg), degToRad(tiltDeg)), 2.1));
    }
    FakeLink *link = nullptr;
    BoardSession session;
    std::uint16_t seq = 0;
    std::uint64_t time = 0;
    std::uint32_t cellIndex = 0;
    std::unique_ptr<CalibrationRun> run;
};

} // namespace

TEST(CalibrationRunOnItsOwnSession, EstimatesTheBoardsRppsWithTheParametersAsRead)
{
    OwnSession s(sweepOptions(40, 4));
    QSignalSpy finished(s.run.get(), &CalibrationRun::finished);
    QSignalSpy failed(s.run.get(), &CalibrationRun::failed);
    // The biases as read are the "now" of the result and the estimator's.
    s.run->start({{biasParameterName(0), 1.5}});
    ASSERT_TRUE(s.run->isRunning()) << failed.value(0).value(0).toString().toStdString();
    EXPECT_EQ(s.run->estimator().settings().geometry.kind(), ArrayKind::Rta);
    for (double pan = -180.0; pan < 180.0 && finished.isEmpty(); pan += 30.0)
        s.cell(pan, 20.0, 5);
    ASSERT_EQ(finished.count(), 1);
    EXPECT_TRUE(failed.isEmpty());
    const auto result = finished.at(0).at(0).value<CalibrationResult>();
    EXPECT_TRUE(result.fromSweep);
    EXPECT_EQ(result.readings, 40u);
    ASSERT_TRUE(result.biases);
    EXPECT_NEAR(radToDeg(result.biases->nowRad[0]), 1.5, 1e-9);
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        const AntennaPair p = kAntennaPairs[pair];
        const double expected = wrapAngle(-(kOffsetsRad[p.n] - kOffsetsRad[p.o]));
        EXPECT_NEAR(radToDeg(wrapAngle(result.biases->calibratedRad[pair] - expected)), 0.0, 0.05) << pairLabel(pair);
    }
}

TEST(CalibrationRunOnItsOwnSession, ItsFailuresEndWithTheRemediesItWasGiven)
{
    {
        OwnSession s(sweepOptions(20, 0));
        QSignalSpy failed(s.run.get(), &CalibrationRun::failed);
        s.run->start({{"report.raw_iq", false}});
        ASSERT_EQ(failed.count(), 1);
        EXPECT_EQ(
            failed.at(0).at(0).toString(),
            QStringLiteral("report.raw_iq is off, so the board sends no phases to calibrate from; give --raw-iq"));
    }
    {
        OwnSession s(fixedPoseOptions());
        QSignalSpy failed(s.run.get(), &CalibrationRun::failed);
        s.run->start({});
        s.cell(0.0, 0.0, 1);
        ASSERT_EQ(failed.count(), 1);
        EXPECT_EQ(failed.at(0).at(0).toString(),
                  QStringLiteral("the board is sweeping (it sends cell markers), which contradicts the fixed pose of "
                                 "--direction: leave it out"));
    }
    OwnSession s(sweepOptions(20, 0));
    QSignalSpy failed(s.run.get(), &CalibrationRun::failed);
    s.run->start({});
    s.cell(0.0, 10.0, 2, 2);
    s.cell(30.0, 10.0, 2, 5);
    ASSERT_EQ(failed.count(), 1);
    EXPECT_EQ(failed.at(0).at(0).toString(), QStringLiteral("RPPs come from neighbours 2 and 5: give --neighbour"));
}

TEST(CalibrationRunOnItsOwnSession, AnArrayWithoutBearingsIsSaidBeforeTheMissingPhases)
{
    proto::BoardInfo info = test::rtaBoardInfo(1);
    info.channel = 3;
    OwnSession s(sweepOptions(20, 0), info);
    QSignalSpy failed(s.run.get(), &CalibrationRun::failed);
    s.run->start({{"report.raw_iq", false}});
    ASSERT_EQ(failed.count(), 1);
    EXPECT_TRUE(failed.at(0).at(0).toString().startsWith(QStringLiteral("the board's array cannot give bearings: ")))
        << failed.at(0).at(0).toString().toStdString();
    EXPECT_FALSE(s.run->isRunning());
}

TEST(CalibrationRunOnItsOwnSession, TheTimeoutCountsWhatCameAndNamesTheMissingCellMarkers)
{
    OwnSession s(sweepOptions(200, 2));
    QSignalSpy failed(s.run.get(), &CalibrationRun::failed);
    s.run->setTimeout(0.05);
    s.run->start({});
    // RPPs, but never a cell marker: nothing has a pose.
    for (int n = 0; n < 3; ++n)
        s.send(rppFrom(s.run->estimator().settings().geometry, 2, directionFromAzEl(0.0, 0.0), 2.0));
    ASSERT_TRUE(failed.wait(2000));
    ASSERT_EQ(failed.count(), 1);
    EXPECT_EQ(failed.at(0).at(0).toString(),
              QStringLiteral("only 0 of 200 readings after 0.05 s (0 warm-up, 0 without a measurement, 0 from other "
                             "neighbours, 3 before the first cell marker); the board sent no sweep cell markers: give "
                             "--direction"));
}

TEST(CalibrationRunOnItsOwnSession, ALostPortIsTheSessionsToReconnect)
{
    OwnSession s(sweepOptions(20, 0));
    QSignalSpy failed(s.run.get(), &CalibrationRun::failed);
    QSignalSpy finished(s.run.get(), &CalibrationRun::finished);
    s.run->start({});
    s.cell(0.0, 10.0, 5);
    s.link->unplug();
    EXPECT_TRUE(failed.isEmpty());
    EXPECT_TRUE(s.run->isRunning());
    EXPECT_EQ(s.run->progress().kept, 5u);
}
