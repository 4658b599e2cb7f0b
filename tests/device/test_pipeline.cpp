#include "Angles.h"
#include "Direction.h"
#include "FakeLink.h"
#include "HostClock.h"
#include "LiveSwarm.h"
#include "MeasurementModel.h"
#include "Pipeline.h"
#include "StationState.h"

#include <QSignalSpy>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <vector>

using namespace reloki;
using reloki::test::FakeLink;

namespace {

proto::BoardInfo rtaBoard()
{
    proto::BoardInfo info;
    info.boardId = 3;
    info.usbSerial = "RLK-3";
    const auto positions = ArrayGeometry::rtaPositions(0.95 * Carrier::forChannel(5)->wavelength() / 2.0);
    for (std::size_t n = 0; n < 4; ++n)
        for (std::size_t axis = 0; axis < 3; ++axis)
            info.antennaPositionsMm[n][axis] =
                static_cast<float>(positions[n](static_cast<Eigen::Index>(axis)) * 1000.0);
    return info;
}

// An RPP report with I/Q of the ideal phases rotated by an SFD angle.
proto::RppReport rppFrom(const ArrayGeometry &geometry, std::uint16_t source, const Eigen::Vector3d &u, double range)
{
    proto::RppReport report;
    report.sourceId = source;
    report.twrOk = true;
    report.rangeM = static_cast<float>(range);
    const auto phases = idealPhasesOfArrival(geometry, u, 0.4);
    for (std::size_t n = 0; n < 4; ++n) {
        const float sfd = 0.3f * static_cast<float>(n) - 0.5f;
        const double measured = phases[n] + sfd;
        report.antennas[n].i = static_cast<std::int16_t>(std::lround(8000.0 * std::cos(measured)));
        report.antennas[n].q = static_cast<std::int16_t>(std::lround(8000.0 * std::sin(measured)));
        report.antennas[n].sfdAngleRad = sfd;
    }
    report.boardStatus = proto::BoardBearingStatus::Ok;
    report.boardMask = 0x3F;
    return report;
}

struct Fixture {
    Fixture()
    {
        auto owned = std::make_unique<FakeLink>();
        link = owned.get();
        slot = pipeline.addBoard(std::move(owned));
        link->deliver(rtaBoard(), seq++, time += 1000);
    }
    void send(const proto::Message &m) { link->deliver(m, seq++, time += 50000); }
    StationState state;
    Pipeline pipeline{state};
    FakeLink *link = nullptr;
    int slot = -1;
    std::uint16_t seq = 0;
    std::uint64_t time = 0;
};

} // namespace

TEST(Pipeline, RecomputesEachRppFromItsRawPhases)
{
    Fixture f;
    QSignalSpy samples(&f.pipeline, &Pipeline::sampleAdded);
    const ArrayGeometry &geometry = f.pipeline.estimator(f.slot).settings().geometry;
    const Eigen::Vector3d u = directionFromAzEl(degToRad(40.0), degToRad(15.0));
    f.send(rppFrom(geometry, 1, u, 2.5));
    ASSERT_EQ(samples.count(), 1);
    const auto snapshot = f.state.snapshot(1'000'000'000'000'000, 60'000'000);
    ASSERT_EQ(snapshot.neighbours.size(), 1u);
    const NeighbourSample &latest = snapshot.neighbours[0].latest;
    EXPECT_EQ(latest.boardId, 3);
    EXPECT_EQ(latest.neighbourId, 1);
    ASSERT_TRUE(latest.hasBearing());
    // I/Q are 16-bit integers: a fraction of a degree is all they lose.
    EXPECT_LT(radToDeg(greatCircleAngle(latest.station.direction, u)), 0.1);
    EXPECT_NEAR((latest.position - 2.5 * u).norm(), 0.0, 0.01);
    EXPECT_FALSE(latest.boardDisagrees());
    ASSERT_EQ(snapshot.boards.size(), 1u);
    EXPECT_EQ(snapshot.boards[0].state, BoardState::Connected);
    EXPECT_EQ(snapshot.boards[0].info->boardId, 3);

    // The message inspector's view: counts, the decoded text and the bytes.
    ASSERT_EQ(snapshot.messages.size(), 2u); // board_info and rpp_report
    const MessageTypeStats &rppStats = snapshot.messages[1];
    EXPECT_EQ(rppStats.type, static_cast<std::uint8_t>(proto::MessageType::RppReport));
    EXPECT_EQ(rppStats.count, 1u);
    EXPECT_TRUE(rppStats.lastValue.startsWith(QStringLiteral("rpp_report source=1")))
        << rppStats.lastValue.toStdString();
    EXPECT_TRUE(rppStats.lastHex.startsWith(QStringLiteral("a5 5a"))) << rppStats.lastHex.toStdString();
}

TEST(Pipeline, FollowsTheBoardsThresholdAndFlagsDisagreement)
{
    Fixture f;
    const ArrayGeometry &geometry = f.pipeline.estimator(f.slot).settings().geometry;
    // 25 deg off the axis of pair (1,3) its |dPhi| is about 155 deg.
    const Eigen::Vector3d u = directionFromAzEl(degToRad(30.0), degToRad(25.0));
    f.send(rppFrom(geometry, 2, u, 3.0));
    auto latest = f.state.snapshot(0, 0).neighbours.at(0).latest;
    EXPECT_EQ(latest.station.maskString(), "111111");
    f.send(proto::ParamValue{0, 1, "pdoa.threshold_deg", 120.0});
    f.send(rppFrom(geometry, 2, u, 3.0));
    latest = f.state.snapshot(0, 0).neighbours.at(0).latest;
    EXPECT_EQ(latest.station.maskString()[2], '0');
    EXPECT_NEAR(f.state.snapshot(0, 0).boards.at(0).thresholdDeg, 120.0, 1e-9); // what the phase chart draws
    EXPECT_TRUE(latest.boardDisagrees());                                       // the fake board still says 0x3F
}

TEST(Pipeline, NoRawIqMeansNoStationBearing)
{
    Fixture f;
    proto::RppReport report =
        rppFrom(f.pipeline.estimator(f.slot).settings().geometry, 1, Eigen::Vector3d::UnitX(), 1.0);
    for (auto &a : report.antennas)
        a.i = a.q = 0;
    f.send(report);
    const auto latest = f.state.snapshot(0, 0).neighbours.at(0).latest;
    EXPECT_EQ(latest.station.status, BearingStatus::BadInput);
    EXPECT_FALSE(latest.hasBearing());
    EXPECT_TRUE(latest.station.direction.allFinite());
}

TEST(Pipeline, ARebootEndsTheNeighboursHistory)
{
    Fixture f;
    const ArrayGeometry &geometry = f.pipeline.estimator(f.slot).settings().geometry;
    for (int i = 0; i < 5; ++i)
        f.send(rppFrom(geometry, 1, Eigen::Vector3d::UnitX(), 1.0));
    EXPECT_EQ(f.state.samples(f.slot, 1, 0).size(), 5u);
    f.link->deliver(rtaBoard(), 0, 10); // sequence and time back
    EXPECT_EQ(f.state.samples(f.slot, 1, 0).size(), 0u);
    const auto logs = f.state.snapshot(0, 0).logs;
    ASSERT_FALSE(logs.empty());
    EXPECT_TRUE(logs.back().text.contains(QStringLiteral("rebooted")));
}

TEST(StationState, BuffersAreBoundedByAgeAndCount)
{
    StationState::Limits limits;
    limits.retentionUs = 1'000'000;
    limits.maxSamplesPerNeighbour = 50;
    limits.maxLogs = 3;
    StationState state(limits);
    for (int i = 0; i < 200; ++i) {
        NeighbourSample s;
        s.neighbourId = 1;
        s.hostTimeUs = i * 10'000; // 100 Hz
        state.addSample(s);
        state.addLog({s.hostTimeUs, 0, proto::Severity::Info, QStringLiteral("x")});
    }
    EXPECT_EQ(state.samples(0, 1, -1).size(), 50u);
    EXPECT_EQ(state.snapshot(0, 0).logs.size(), 3u);
    const auto view = state.snapshot(1'990'000, 100'000).neighbours.at(0);
    EXPECT_NEAR(view.rateHz, 100.0, 2.0);
    EXPECT_EQ(view.totalSamples, 200u);
    EXPECT_EQ(state.samples(0, 1, 1'950'000).size(), 4u);
}

TEST(StationState, ATrailKeepsTheNewestSampleOfEachSpanAndEverySampleOfARealBoard)
{
    StationState::Limits limits;
    limits.trailSpacingUs = 50'000;
    StationState state(limits);
    auto add = [&](std::uint16_t neighbour, qint64 hostTimeUs) {
        NeighbourSample s;
        s.neighbourId = neighbour;
        s.hostTimeUs = hostTimeUs;
        s.twrOk = true;
        s.station.status = BearingStatus::Ok;
        s.position = Eigen::Vector3d(double(hostTimeUs) / 1e6, 1.0, 0.0);
        state.addSample(s);
    };
    // Neighbour 1 at 200 Hz (a stress load), neighbour 2 at 20 Hz (the
    // most one channel carries), over 2 s.
    for (qint64 t = 0; t < 2'000'000; t += 5'000)
        add(1, t);
    for (qint64 t = 1'000; t < 2'000'000; t += 50'000)
        add(2, t);
    const StationSnapshot snapshot = state.snapshot(2'000'000, 1'000'000);
    ASSERT_EQ(snapshot.neighbours.size(), 2u);
    const NeighbourView &fast = snapshot.neighbours[0];
    const NeighbourView &real = snapshot.neighbours[1];
    ASSERT_EQ(fast.neighbourId, 1);
    // One point per 50 ms span of the last second: the newest of each, the
    // latest sample included.
    ASSERT_EQ(fast.trail.size(), 20u);
    EXPECT_EQ(fast.trail.back().hostTimeUs, 1'995'000);
    for (std::size_t i = 0; i < fast.trail.size(); ++i)
        EXPECT_EQ(fast.trail[i].hostTimeUs, 1'000'000 + qint64(i) * 50'000 + 45'000);
    EXPECT_NEAR(fast.rateHz, 200.0, 1.0); // thinning is for the trail only
    // Every sample of the 20 Hz stream stays.
    EXPECT_EQ(real.trail.size(), 20u);
    // The kept samples do not change as newer ones arrive.
    add(1, 2'001'000);
    const StationSnapshot later = state.snapshot(2'001'000, 1'001'000);
    ASSERT_EQ(later.neighbours[0].trail.size(), 21u);
    for (std::size_t i = 0; i < fast.trail.size(); ++i)
        EXPECT_EQ(later.neighbours[0].trail[i].hostTimeUs, fast.trail[i].hostTimeUs);
}

TEST(StationState, ATrailFollowsItsSamplesThroughTrimmingARewindAndAReboot)
{
    StationState::Limits limits;
    limits.trailSpacingUs = 50'000;
    limits.maxSamplesPerNeighbour = 100;
    StationState state(limits);
    auto add = [&](qint64 hostTimeUs, bool bearing) {
        NeighbourSample s;
        s.neighbourId = 1;
        s.hostTimeUs = hostTimeUs;
        s.twrOk = true;
        s.station.status = bearing ? BearingStatus::Ok : BearingStatus::BadInput;
        state.addSample(s);
    };
    auto trailTimes = [&](qint64 nowUs, qint64 trailUs) {
        std::vector<qint64> times;
        const StationSnapshot snapshot = state.snapshot(nowUs, trailUs);
        for (const auto &point : snapshot.neighbours.at(0).trail)
            times.push_back(point.hostTimeUs);
        return times;
    };
    // 20 ms apart, every third without a bearing: 300 samples, of which
    // the count bound keeps the last 100 (4.0 to 5.98 s).
    for (int i = 0; i < 300; ++i)
        add(i * 20'000, i % 3 != 2);
    std::vector<qint64> expected;
    for (int i = 200; i < 300; ++i) {
        const qint64 t = i * 20'000;
        if (i % 3 == 2)
            continue;
        if (!expected.empty() && expected.back() / 50'000 == t / 50'000)
            expected.back() = t; // the newest with a bearing of its span
        else
            expected.push_back(t);
    }
    EXPECT_EQ(trailTimes(6'000'000, 60'000'000), expected);
    // Only the trail's span is copied: the last second.
    std::vector<qint64> lastSecond;
    std::copy_if(expected.begin(), expected.end(), std::back_inserter(lastSecond),
                 [](qint64 t) { return t >= 5'000'000; });
    EXPECT_EQ(trailTimes(6'000'000, 1'000'000), lastSecond);
    // A rewind cuts the trail where it cuts the samples, within a span
    // too: 5.00 s is again the newest of its span (5.04 s is gone).
    state.rewind(5'010'000);
    std::vector<qint64> rewound;
    std::copy_if(expected.begin(), expected.end(), std::back_inserter(rewound), [](qint64 t) { return t < 5'000'000; });
    rewound.push_back(5'000'000);
    EXPECT_EQ(trailTimes(5'010'000, 60'000'000), rewound);
    // A reboot ends it; the next sample starts a new one.
    state.startNewSegment(0);
    add(7'000'000, true);
    EXPECT_EQ(trailTimes(7'000'000, 60'000'000), std::vector<qint64>{7'000'000});
}

TEST(StationState, TheInspectorsLastMessageFollowsAFrequentStreamAtMostFiveTimesASecond)
{
    StationState state;
    const auto health = [](std::uint32_t uptime) {
        proto::DecodedFrame frame;
        frame.type = static_cast<std::uint8_t>(proto::MessageType::Health);
        frame.message = proto::Health{uptime, 1000, 1, 2, 3, 4, 50, 0};
        return frame;
    };
    const auto lastValue = [&state] { return state.snapshot(0, 0).messages.at(0).lastValue; };
    // 50 Hz: far more often than the description is refreshed.
    state.countMessage(0, 0, health(1));
    const QString first = lastValue();
    EXPECT_TRUE(first.contains(QStringLiteral("uptime=1 "))) << first.toStdString();
    state.countMessage(0, 20'000, health(2));
    EXPECT_EQ(lastValue(), first); // within the interval: counted, not described
    for (std::uint32_t i = 3; i <= 20; ++i)
        state.countMessage(0, static_cast<qint64>(i) * 20'000, health(i * 1000));
    // 400 ms later the text is a recent message's, not the first one's.
    EXPECT_NE(lastValue(), first);
    EXPECT_TRUE(lastValue().contains(QStringLiteral("uptime=20000 "))) << lastValue().toStdString();
    EXPECT_EQ(state.snapshot(0, 0).messages.at(0).count, 20u);
}

TEST(Pipeline, TheEstimatorSelectorDecidesHowEveryBoardEstimates)
{
    Fixture f;
    QSignalSpy samples(&f.pipeline, &Pipeline::sampleAdded);
    const Eigen::Vector3d u = directionFromAzEl(degToRad(40.0), degToRad(20.0));
    const auto sendRpp = [&](float boardAzimuthDeg) {
        proto::RppReport report = rppFrom(f.pipeline.estimator(f.slot).settings().geometry, 1, u, 2.0);
        report.boardAzimuthRad = static_cast<float>(degToRad(boardAzimuthDeg));
        report.boardElevationRad = static_cast<float>(degToRad(10.0));
        report.boardMask = 0x1F;
        f.send(report);
        return samples.last().at(0).value<NeighbourSample>();
    };

    // The default: the linear solve, no bearing covariance.
    NeighbourSample sample = sendRpp(30.0);
    EXPECT_EQ(f.pipeline.estimator(f.slot).method(), StationMethod::BoardSetting);
    ASSERT_TRUE(sample.station.hasBearing());
    EXPECT_LT(radToDeg(greatCircleAngle(sample.station.direction, u)), 0.5);
    EXPECT_TRUE(sample.station.covariance.isZero());

    // Maximum likelihood: all six pairs, a bearing covariance the tracker uses.
    f.pipeline.setStationMethod(StationMethod::Ml);
    sample = sendRpp(30.0);
    ASSERT_TRUE(sample.station.hasBearing());
    EXPECT_LT(radToDeg(greatCircleAngle(sample.station.direction, u)), 0.5);
    EXPECT_EQ(sample.station.maskString(), "111111");
    EXPECT_GT(sample.station.covariance.trace(), 0.0);
    ASSERT_TRUE(sample.track.has_value());

    // The paper's incidence, whatever the board is set to.
    f.pipeline.setStationMethod(StationMethod::Paper);
    EXPECT_EQ(f.pipeline.estimator(f.slot).settings().estimator.incidence, IncidenceModel::Paper);
    f.pipeline.setStationMethod(StationMethod::Exact);
    EXPECT_EQ(f.pipeline.estimator(f.slot).settings().estimator.incidence, IncidenceModel::Exact);

    // The board's own: its bearing and its mask.
    f.pipeline.setStationMethod(StationMethod::Board);
    sample = sendRpp(30.0);
    ASSERT_TRUE(sample.station.hasBearing());
    EXPECT_NEAR(radToDeg(sample.station.azEl.azimuth), 30.0, 1e-3);
    EXPECT_NEAR(radToDeg(sample.station.azEl.elevation), 10.0, 1e-3);
    EXPECT_EQ(sample.station.mask, 0x1F);
    EXPECT_NEAR((sample.position - 2.0 * directionFromAzEl(degToRad(30.0), degToRad(10.0))).norm(), 0.0, 1e-4);

    // A board added later takes the method in force.
    auto second = std::make_unique<FakeLink>();
    const int slot = f.pipeline.addBoard(std::move(second));
    EXPECT_EQ(f.pipeline.estimator(slot).method(), StationMethod::Board);
    EXPECT_EQ(stationMethodFromName("ml"), StationMethod::Ml);
    EXPECT_FALSE(stationMethodFromName("best").has_value());
}

TEST(Pipeline, EverySampleCarriesItsNeighboursFilteredTrack)
{
    Fixture f;
    QSignalSpy samples(&f.pipeline, &Pipeline::sampleAdded);
    const Eigen::Vector3d u = directionFromAzEl(degToRad(-60.0), degToRad(5.0));
    for (int n = 0; n < 10; ++n)
        f.send(rppFrom(f.pipeline.estimator(f.slot).settings().geometry, 4, u, 3.0));
    ASSERT_EQ(samples.count(), 10);
    const NeighbourSample last = samples.last().at(0).value<NeighbourSample>();
    ASSERT_TRUE(last.track.has_value());
    EXPECT_EQ(last.trackOutcome, TrackOutcome::Updated);
    EXPECT_LT((last.track->position - 3.0 * u).norm(), 0.05);
    // The snapshot's trail holds the track beside the raw positions.
    const StationSnapshot snapshot = f.state.snapshot(last.hostTimeUs + 1, 60'000'000);
    ASSERT_EQ(snapshot.neighbours.size(), 1u);
    ASSERT_FALSE(snapshot.neighbours[0].trail.empty());
    EXPECT_TRUE(snapshot.neighbours[0].trail.back().filtered.allFinite());
}

TEST(Pipeline, ACorrectionTableOfAnotherBoardIsNotAppliedAndItsOwnBoardsIs)
{
    Fixture f; // board 3, USB serial RLK-3
    const ArrayGeometry &geometry = f.pipeline.estimator(f.slot).settings().geometry;
    Result<CorrectionTable> learned = CorrectionTable::empty(CorrectionTarget::of(geometry));
    ASSERT_TRUE(learned) << learned.error();
    CorrectionTable other = *learned;
    other.setBoard(CorrectionBoard{7, "RLK-7"});
    f.pipeline.addCorrection(std::make_shared<const CorrectionTable>(other));
    const std::optional<std::string> problem = f.pipeline.estimator(f.slot).correctionProblem();
    ASSERT_TRUE(problem);
    EXPECT_EQ(*problem, "the table was learned on board 7 (USB serial RLK-7), this is board 3 (USB serial RLK-3)");
    const StationSnapshot snapshot = f.state.snapshot(hostTimeUs(), 1'000'000);
    ASSERT_FALSE(snapshot.logs.empty());
    EXPECT_EQ(snapshot.logs.back().severity, proto::Severity::Warning);
    EXPECT_TRUE(snapshot.logs.back().text.endsWith(QString::fromStdString(*problem)))
        << snapshot.logs.back().text.toStdString();

    // Its own table opened beside the other: each board takes its own.
    CorrectionTable own = *learned;
    own.setBoard(CorrectionBoard{3, "RLK-3"});
    const auto ownTable = std::make_shared<const CorrectionTable>(own);
    f.pipeline.addCorrection(ownTable);
    EXPECT_EQ(f.pipeline.estimator(f.slot).correction(), ownTable);
    EXPECT_FALSE(f.pipeline.estimator(f.slot).correctionProblem());
    // A table naming no board opened later does not displace it...
    f.pipeline.addCorrection(std::make_shared<const CorrectionTable>(*learned));
    EXPECT_EQ(f.pipeline.estimator(f.slot).correction(), ownTable);

    // ... and a board added later takes its own from the tables as soon as
    // it says its serial; before, only the table naming no board.
    auto owned = std::make_unique<FakeLink>();
    FakeLink *link = owned.get();
    const int slot = f.pipeline.addBoard(std::move(owned));
    ASSERT_TRUE(f.pipeline.estimator(slot).correction());
    EXPECT_FALSE(f.pipeline.estimator(slot).correction()->board());
    proto::BoardInfo seven = rtaBoard();
    seven.boardId = 7;
    seven.usbSerial = "RLK-7";
    link->deliver(seven, 0, 1000);
    ASSERT_TRUE(f.pipeline.estimator(slot).correction());
    ASSERT_TRUE(f.pipeline.estimator(slot).correction()->board());
    EXPECT_EQ(f.pipeline.estimator(slot).correction()->board()->usbSerial, "RLK-7");
    EXPECT_FALSE(f.pipeline.estimator(slot).correctionProblem());

    f.pipeline.clearCorrections();
    EXPECT_FALSE(f.pipeline.estimator(f.slot).correction());
    EXPECT_FALSE(f.pipeline.estimator(slot).correction());
}

TEST(Pipeline, ACorrectionTableForAnotherArrayIsNotAppliedAndTheLogSaysWhy)
{
    Fixture f; // an RTA board
    const Result<ArrayGeometry> orthogonal = ArrayGeometry::orthogonal(*Carrier::forChannel(5));
    ASSERT_TRUE(orthogonal);
    std::vector<CalibrationReading> readings;
    for (double az = -180.0; az < 180.0; az += 15.0)
        for (double el = -90.0; el <= 90.0; el += 15.0) {
            CalibrationReading reading;
            reading.trueDirection = directionFromAzEl(degToRad(az), degToRad(el));
            reading.phaseOfArrivalRad = idealPhasesOfArrival(*orthogonal, reading.trueDirection, 0.2);
            readings.push_back(reading);
        }
    const Result<CorrectionTable> table = CorrectionTable::learn(*orthogonal, readings, 15.0, 1);
    ASSERT_TRUE(table) << table.error();
    f.pipeline.addCorrection(std::make_shared<const CorrectionTable>(*table));
    EXPECT_TRUE(f.pipeline.estimator(f.slot).correctionProblem().has_value());
    const StationSnapshot snapshot = f.state.snapshot(hostTimeUs(), 1'000'000);
    ASSERT_FALSE(snapshot.logs.empty());
    const StationLogEntry &entry = snapshot.logs.back();
    EXPECT_EQ(entry.slot, f.slot);
    EXPECT_EQ(entry.severity, proto::Severity::Warning);
    EXPECT_TRUE(entry.text.startsWith(QStringLiteral("the correction table is not applied to this board: ")))
        << entry.text.toStdString();

    // Estimates go on uncorrected.
    QSignalSpy samples(&f.pipeline, &Pipeline::sampleAdded);
    const Eigen::Vector3d u = directionFromAzEl(degToRad(10.0), degToRad(10.0));
    f.send(rppFrom(f.pipeline.estimator(f.slot).settings().geometry, 1, u, 2.0));
    ASSERT_EQ(samples.count(), 1);
    EXPECT_LT(radToDeg(greatCircleAngle(samples.last().at(0).value<NeighbourSample>().station.direction, u)), 0.5);
}

TEST(StationState, ARewindDropsTheHistoryFromThenOnAndIsCounted)
{
    StationState state;
    for (qint64 t = 1; t <= 10; ++t) {
        NeighbourSample s;
        s.neighbourId = 1;
        s.hostTimeUs = t * 1'000'000;
        state.addSample(s);
    }
    EXPECT_EQ(state.snapshot(10'000'000, 0).rewinds, 0U);
    state.rewind(4'000'000);
    const StationSnapshot snapshot = state.snapshot(4'000'000, 0);
    EXPECT_EQ(snapshot.rewinds, 1U);
    EXPECT_EQ(snapshot.rewoundToUs, 4'000'000);
    ASSERT_EQ(snapshot.neighbours.size(), 1U);
    EXPECT_EQ(snapshot.neighbours[0].latest.hostTimeUs, 3'000'000);
    EXPECT_EQ(state.samples(0, 1, 0).size(), 3U);
    // What the replay plays from there follows in order.
    NeighbourSample next;
    next.neighbourId = 1;
    next.hostTimeUs = 4'500'000;
    state.addSample(next);
    EXPECT_EQ(state.samples(0, 1, 3'000'000).size(), 1U);
}

TEST(StationState, WhatIsRetainedStopsGrowingOnceTheWindowIsFullAndAReplayedPassHoldsNoMore)
{
    // Three neighbours at 20 RPP/s (what one radio channel carries) for six
    // minutes, twice over as a looped replay plays it: the history holds the
    // retention window's samples, no more, however long the station runs.
    StationState state;
    const qint64 retentionUs = state.limits().retentionUs;
    constexpr qint64 kPeriodUs = 50'000;
    constexpr qint64 kSessionUs = 360'000'000;
    constexpr std::uint16_t kNeighbours = 3;
    auto retained = [&] {
        std::size_t count = 0;
        for (std::uint16_t id = 1; id <= kNeighbours; ++id)
            count += state.samples(0, id, std::numeric_limits<qint64>::min()).size();
        return count;
    };
    const std::size_t window = static_cast<std::size_t>(retentionUs / kPeriodUs) + 1; // both ends kept
    std::vector<std::size_t> passEnds;
    for (int pass = 0; pass < 2; ++pass) {
        if (pass > 0)
            state.rewind(0); // the replay plays from the start again
        std::size_t largest = 0;
        for (qint64 t = 0; t < kSessionUs; t += kPeriodUs) {
            for (std::uint16_t id = 1; id <= kNeighbours; ++id) {
                NeighbourSample s;
                s.neighbourId = id;
                s.hostTimeUs = t;
                s.twrOk = true;
                s.station.status = BearingStatus::Ok;
                state.addSample(s);
            }
            if (t % 30'000'000 == 0) {
                largest = std::max(largest, retained());
                if (t >= retentionUs) {
                    EXPECT_EQ(retained(), kNeighbours * window) << "at " << t / 1'000'000 << " s of pass " << pass;
                }
            }
        }
        EXPECT_EQ(largest, kNeighbours * window);
        passEnds.push_back(retained());
        // A 60 s trail holds one point per 50 ms span of it, no more.
        const StationSnapshot snapshot = state.snapshot(kSessionUs, 60'000'000);
        ASSERT_EQ(snapshot.neighbours.size(), std::size_t{kNeighbours});
        for (const NeighbourView &view : snapshot.neighbours)
            EXPECT_LE(view.trail.size(), std::size_t{60'000'000 / kPeriodUs + 1});
    }
    EXPECT_EQ(passEnds[1], passEnds[0]);
}

namespace {

SwarmPose swarmPose(std::uint16_t boardId, double hostTimeS, SwarmStatus status, const Eigen::Vector3d &positionM)
{
    SwarmPose pose;
    pose.hostTimeS = hostTimeS;
    pose.boardId = boardId;
    pose.referenceBoardId = 1;
    pose.positionM = positionM;
    pose.status = status;
    return pose;
}

/// Updates every 0.2 s from `fromS` to `toS`: board 1 (the reference) at
/// the origin, board 2 moving along x at 1 m/s, board 5 never placed.
void addSwarmUpdates(StationState &state, double fromS, double toS)
{
    for (double t = fromS; t <= toS + 1e-9; t += 0.2)
        state.addSwarmUpdate({swarmPose(1, t, SwarmStatus::Ok, Eigen::Vector3d::Zero()),
                              swarmPose(2, t, SwarmStatus::Ok, Eigen::Vector3d(t, 1.0, 0.0)),
                              swarmPose(5, t, SwarmStatus::Unplaced, Eigen::Vector3d::Constant(std::nan("")))});
}

} // namespace

TEST(StationState, TheSwarmFrameHoldsTheNewestUpdateAndEachPlacedBoardsTrail)
{
    StationState::Limits limits;
    limits.trailSpacingUs = 500'000;
    StationState state(limits);
    EXPECT_FALSE(state.snapshot(0, 0).swarm.has_value()); // off by default
    state.addSwarmUpdate({swarmPose(1, 0.1, SwarmStatus::Ok, Eigen::Vector3d::Zero())});
    EXPECT_FALSE(state.snapshot(0, 0).swarm.has_value()); // an update while off is ignored

    state.setSwarm(std::uint16_t{1}, true);
    const std::optional<SwarmView> empty = state.snapshot(0, 0).swarm;
    ASSERT_TRUE(empty.has_value());
    EXPECT_EQ(empty->referenceBoardId, 1);
    EXPECT_TRUE(empty->upright);
    EXPECT_EQ(empty->updatedHostS, 0.0);
    EXPECT_TRUE(empty->poses.empty());
    EXPECT_TRUE(empty->trails.empty());

    const std::uint64_t before = state.snapshot(0, 0).version;
    addSwarmUpdates(state, 0.2, 4.0);
    const StationSnapshot snapshot = state.snapshot(4'000'000, 2'000'000);
    EXPECT_GT(snapshot.version, before);
    ASSERT_TRUE(snapshot.swarm.has_value());
    const SwarmView &swarm = *snapshot.swarm;
    EXPECT_NEAR(swarm.updatedHostS, 4.0, 1e-9);
    ASSERT_EQ(swarm.poses.size(), 3u); // the newest update, the unplaced board included
    EXPECT_EQ(swarm.poses[2].status, SwarmStatus::Unplaced);
    // A trail per placed board, oldest first, over the last 2 s, one point
    // per 0.5 s span (the newest of each).
    ASSERT_EQ(swarm.trails.size(), 2u);
    EXPECT_EQ(swarm.trails[0].boardId, 1);
    const SwarmTrail &moving = swarm.trails[1];
    EXPECT_EQ(moving.boardId, 2);
    ASSERT_EQ(moving.positionsM.size(), 5u); // spans from 2.0 to 4.0 s
    EXPECT_NEAR(moving.positionsM.front().x(), 2.4, 1e-9);
    EXPECT_NEAR(moving.positionsM.back().x(), 4.0, 1e-9);
    for (std::size_t i = 1; i < moving.positionsM.size(); ++i)
        EXPECT_LT(moving.positionsM[i - 1].x(), moving.positionsM[i].x());

    // Another frame drops what the last one showed; off drops it all.
    state.setSwarm(std::uint16_t{2}, false);
    EXPECT_TRUE(state.snapshot(4'000'000, 2'000'000).swarm->trails.empty());
    EXPECT_EQ(state.snapshot(4'000'000, 2'000'000).swarm->referenceBoardId, 2);
    state.setSwarm(std::nullopt);
    EXPECT_FALSE(state.snapshot(4'000'000, 2'000'000).swarm.has_value());
}

TEST(StationState, SwarmTrailsAreBoundedByAgeAndARewindCutsThemBack)
{
    StationState::Limits limits;
    limits.retentionUs = 1'000'000;
    limits.trailSpacingUs = 1;
    StationState state(limits);
    state.setSwarm(std::uint16_t{1});
    addSwarmUpdates(state, 0.2, 10.0);
    // Kept for the retention alone, however long the trail asked for.
    const SwarmView swarm = *state.snapshot(10'000'000, 60'000'000).swarm;
    ASSERT_EQ(swarm.trails.size(), 2u);
    EXPECT_EQ(swarm.trails[1].positionsM.size(), 6u); // 9.0 to 10.0 s
    EXPECT_NEAR(swarm.trails[1].positionsM.front().x(), 9.0, 1e-9);

    state.rewind(9'500'000);
    const SwarmView rewound = *state.snapshot(9'500'000, 60'000'000).swarm;
    EXPECT_TRUE(rewound.poses.empty()); // the newest update was after it
    EXPECT_EQ(rewound.updatedHostS, 0.0);
    ASSERT_EQ(rewound.trails.size(), 2u);
    EXPECT_EQ(rewound.trails[1].positionsM.size(), 3u); // 9.0, 9.2, 9.4 s
    addSwarmUpdates(state, 9.6, 9.6);
    EXPECT_EQ(state.snapshot(9'600'000, 60'000'000).swarm->trails[1].positionsM.size(), 4u);
}

namespace {

const SwarmPose *poseOf(const std::vector<SwarmPose> &poses, std::uint16_t boardId)
{
    const auto found =
        std::find_if(poses.begin(), poses.end(), [boardId](const SwarmPose &pose) { return pose.boardId == boardId; });
    return found == poses.end() ? nullptr : &*found;
}

} // namespace

TEST(Pipeline, TheSwarmFrameIsOffUntilAskedAndAnotherFrameStartsAnew)
{
    StationState state;
    Pipeline pipeline{state};
    EXPECT_EQ(pipeline.swarm(), nullptr);
    reloki::test::LiveBoards boards(pipeline, sim::ScenarioConfig{});
    boards.runFor(1.0);
    EXPECT_FALSE(state.snapshot(0, 0).swarm.has_value());

    const SwarmFeedSettings upright{.estimator = {.referenceBoardId = 1, .upright = true}};
    pipeline.setSwarm(upright);
    boards.runFor(2.0);
    ASSERT_NE(pipeline.swarm(), nullptr);
    const std::size_t taken = pipeline.swarm()->observations();
    EXPECT_GT(taken, 0u);
    // The same frame keeps its feed; another starts a new one.
    pipeline.setSwarm(upright);
    EXPECT_EQ(pipeline.swarm()->observations(), taken);
    pipeline.setSwarm(SwarmFeedSettings{.estimator = {.referenceBoardId = 1, .upright = false}});
    EXPECT_EQ(pipeline.swarm()->observations(), 0u);
    EXPECT_FALSE(state.snapshot(0, 0).swarm->upright);
    pipeline.setSwarm(std::nullopt);
    EXPECT_EQ(pipeline.swarm(), nullptr);
    EXPECT_FALSE(state.snapshot(0, 0).swarm.has_value());
}

TEST(Pipeline, TheSwarmFramePlacesABoardThatJoinsAndForgetsOneThatLeaves)
{
    StationState state;
    Pipeline pipeline{state};
    pipeline.setSwarm(SwarmFeedSettings{.estimator = {.referenceBoardId = 1, .upright = true}});
    reloki::test::LiveSwarm live(pipeline);
    reloki::test::LiveBoards boards(pipeline, sim::ScenarioConfig{}); // boards 3 (the receiver), 1, 2
    ASSERT_EQ(boards.size(), 3u);
    // The receiver only listens: the swarm knows it by its own estimates
    // alone, so while the station does not hear it, it is not there.
    const std::vector<bool> withoutReceiver{false, true, true};

    boards.runFor(4.0, withoutReceiver);
    ASSERT_GT(live.updates, 0u);
    const std::optional<SwarmView> before = state.snapshot(0, 0).swarm;
    ASSERT_TRUE(before.has_value());
    EXPECT_EQ(poseOf(before->poses, 3), nullptr);
    ASSERT_NE(poseOf(before->poses, 2), nullptr);

    boards.runFor(6.0); // the receiver joins
    const SwarmView joined = *state.snapshot(0, 0).swarm;
    const SwarmPose *receiver = poseOf(joined.poses, 3);
    ASSERT_NE(receiver, nullptr);
    EXPECT_EQ(receiver->status, SwarmStatus::Ok); // it sees boards 1 and 2, upright
    EXPECT_NE(std::find_if(joined.trails.begin(), joined.trails.end(),
                           [](const SwarmTrail &trail) { return trail.boardId == 3; }),
              joined.trails.end());

    // It leaves: after forgetAfterS of host time without it, it is gone.
    boards.runFor(SwarmEstimatorConfig{}.forgetAfterS + 2.0, withoutReceiver);
    const SwarmView left = *state.snapshot(0, 0).swarm;
    EXPECT_EQ(poseOf(left.poses, 3), nullptr);
    EXPECT_NE(poseOf(left.poses, 2), nullptr);
    EXPECT_GT(left.updatedHostS, joined.updatedHostS);
}
