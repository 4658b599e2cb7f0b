// The bench-load scenario: many agents at a fixed RPP rate each, with no
// channel limit, heard by one or more static listeners.
#include "SimTestSupport.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

using namespace reloki;
using namespace reloki::sim;
using namespace reloki::sim::testing;

namespace {

constexpr std::uint64_t kSecond = 1'000'000;

ScenarioConfig benchLoad(int agents, double rateHz, int listeners)
{
    ScenarioConfig config;
    config.kind = ScenarioKind::BenchLoad;
    config.bench.agents = agents;
    config.bench.rateHz = rateHz;
    config.bench.listeners = listeners;
    return config;
}

/// The ranges each source was reported at, by source id.
std::map<std::uint16_t, std::vector<float>> rangesBySource(const std::vector<proto::DecodedFrame> &frames)
{
    std::map<std::uint16_t, std::vector<float>> ranges;
    for (const proto::RppReport &r : messagesOf<proto::RppReport>(frames))
        ranges[r.sourceId].push_back(r.rangeM);
    return ranges;
}

} // namespace

TEST(BenchLoad, NamesItsBoards)
{
    const ScenarioConfig config = benchLoad(16, 50.0, 3);
    EXPECT_FALSE(config.problem());
    EXPECT_EQ(scenarioName(config.kind), "bench-load");
    EXPECT_EQ(config.boardCount(), 19);
    EXPECT_EQ(config.defaultBoard(), 17);
    EXPECT_EQ(config.listenerBoards(), (std::vector<std::uint16_t>{17, 18, 19}));
    // A station hears the load through the listeners alone.
    EXPECT_EQ(config.stationBoards(), config.listenerBoards());
    EXPECT_TRUE(config.transmits(1));
    EXPECT_TRUE(config.transmits(16));
    EXPECT_FALSE(config.transmits(17));
    EXPECT_FALSE(config.transmits(20));
    // Only the names `reloki sim` serves parse.
    EXPECT_FALSE(scenarioFromName("bench-load"));
}

TEST(ScenarioBoards, AStationRunsEveryBoardOfThePaperScenarioAndTheSweepTheReceiverFirst)
{
    ScenarioConfig paper;
    paper.agents = 4;
    EXPECT_EQ(paper.stationBoards(), (std::vector<std::uint16_t>{4, 1, 2, 3}));
    ScenarioConfig sweep;
    sweep.kind = ScenarioKind::Sweep;
    EXPECT_EQ(sweep.stationBoards(), (std::vector<std::uint16_t>{1, 2}));
}

TEST(BenchLoad, RejectsLoadsOutsideItsLimits)
{
    EXPECT_FALSE(benchLoad(BenchLoad::kMaxAgents, BenchLoad::kMaxRateHz, BenchLoad::kMaxListeners).problem());
    const std::vector<std::pair<ScenarioConfig, std::string>> bad = {
        {benchLoad(0, 50.0, 1), "agents"},
        {benchLoad(BenchLoad::kMaxAgents + 1, 50.0, 1), "agents"},
        {benchLoad(16, 0.0, 1), "rate"},
        {benchLoad(16, BenchLoad::kMaxRateHz * 2, 1), "rate"},
        {benchLoad(16, std::nan(""), 1), "rate"},
        {benchLoad(16, 50.0, 0), "listeners"},
        {benchLoad(16, 50.0, BenchLoad::kMaxListeners + 1), "listeners"},
    };
    for (const auto &[config, word] : bad) {
        const std::optional<std::string> problem = config.problem();
        ASSERT_TRUE(problem) << word;
        EXPECT_NE(problem->find(word), std::string::npos) << *problem;
    }
}

TEST(BenchLoad, EveryAgentIsHeardAtItsRateFarBeyondTheChannel)
{
    const ScenarioConfig config = benchLoad(16, 50.0, 1);
    SimulatedBoard listener(config, config.defaultBoard());
    const auto frames = runBoard(listener, 10 * kSecond);
    const auto ranges = rangesBySource(frames);
    ASSERT_EQ(ranges.size(), 16u);
    std::size_t total = 0;
    for (const auto &[source, list] : ranges) {
        // 9.7 s after the first start, a few lost at the edge of reception.
        EXPECT_GE(list.size(), 440u) << "agent " << source;
        EXPECT_LE(list.size(), 500u) << "agent " << source;
        total += list.size();
    }
    EXPECT_GT(static_cast<double>(total) / 10.0, 20.0 * 30.0); // thirty times what one channel carries
    // No CSMA: nobody backs off.
    const auto health = messagesOf<proto::Health>(frames);
    ASSERT_FALSE(health.empty());
    EXPECT_EQ(health.back().csmaBackoffs, 0u);
}

TEST(BenchLoad, EachListenerHearsEveryAgentFromItsOwnPlace)
{
    const ScenarioConfig config = benchLoad(4, 20.0, 2);
    SimulatedBoard first(config, 5);
    SimulatedBoard second(config, 6);
    const auto heardByFirst = rangesBySource(runBoard(first, 5 * kSecond));
    const auto heardBySecond = rangesBySource(runBoard(second, 5 * kSecond));
    ASSERT_EQ(heardByFirst.size(), 4u);
    ASSERT_EQ(heardBySecond.size(), 4u);
    EXPECT_FALSE(heardByFirst.contains(6));
    for (const auto &[source, list] : heardByFirst) {
        ASSERT_FALSE(list.empty());
        ASSERT_FALSE(heardBySecond.at(source).empty());
        // The second listener sits a metre from the first.
        EXPECT_GT(std::abs(list.front() - heardBySecond.at(source).front()), 0.05) << "agent " << source;
    }
}

TEST(BenchLoad, TheSameSeedGivesTheSameBytes)
{
    const ScenarioConfig config = benchLoad(8, 100.0, 1);
    SimulatedBoard a(config, config.defaultBoard());
    SimulatedBoard b(config, config.defaultBoard());
    std::vector<std::uint8_t> bytesA;
    std::vector<std::uint8_t> bytesB;
    a.advanceTo(3 * kSecond, bytesA);
    for (std::uint64_t t = 7'000; t < 3 * kSecond; t += 7'000)
        b.advanceTo(t, bytesB);
    b.advanceTo(3 * kSecond, bytesB);
    EXPECT_EQ(bytesA, bytesB);
    EXPECT_GT(bytesA.size(), 100'000u);
}
