#include "SimulatedSession.h"

#include "Frame.h"
#include "Messages.h"
#include "SimulatedBoard.h"

#include <algorithm>
#include <memory>
#include <numeric>

namespace reloki::sim {

SimulatedSession simulateSession(const ScenarioConfig &scenario, double durationS, qint64 startHostUs,
                                 std::uint64_t readIntervalUs)
{
    SimulatedSession session;
    readIntervalUs = std::max<std::uint64_t>(1, readIntervalUs);
    std::vector<std::unique_ptr<SimulatedBoard>> boards;
    std::vector<qint64> readOffsetsUs;
    // Every board in id order, but in bench-load only its listeners: its
    // agents transmit and report nothing a station reads.
    std::vector<std::uint16_t> ids;
    if (scenario.kind == ScenarioKind::BenchLoad) {
        ids = scenario.listenerBoards();
    } else {
        for (int id = 1; id <= scenario.boardCount(); ++id)
            ids.push_back(static_cast<std::uint16_t>(id));
    }
    for (const std::uint16_t id : ids) {
        boards.push_back(std::make_unique<SimulatedBoard>(scenario, id));
        session.boardNames.push_back(QStringLiteral("simulated board %1").arg(id));
        readOffsetsUs.push_back(static_cast<qint64>((boards.size() * 1777) % readIntervalUs));
    }
    constexpr std::uint64_t kParameterReadUs = 500'000;
    bool parametersAsked = false;
    const auto durationUs = static_cast<std::uint64_t>(std::max(0.0, durationS) * 1e6);
    std::vector<std::uint8_t> bytes;
    for (std::uint64_t t = readIntervalUs; t <= durationUs; t += readIntervalUs) {
        if (!parametersAsked && t >= kParameterReadUs) {
            parametersAsked = true;
            const std::vector<std::uint8_t> request = proto::encodeFrame(proto::ParamListRequest{}, 0, 0);
            for (auto &board : boards)
                board->receiveHostBytes(request);
        }
        for (std::size_t slot = 0; slot < boards.size(); ++slot) {
            bytes.clear();
            boards[slot]->advanceTo(t, bytes);
            if (bytes.empty())
                continue;
            session.bytes += bytes.size();
            session.reads.push_back(
                {static_cast<int>(slot), startHostUs + static_cast<qint64>(t) + readOffsetsUs[slot],
                 QByteArray(reinterpret_cast<const char *>(bytes.data()), static_cast<qsizetype>(bytes.size()))});
        }
    }
    std::stable_sort(session.reads.begin(), session.reads.end(),
                     [](const SimulatedRead &a, const SimulatedRead &b) { return a.hostUs < b.hostUs; });
    const auto rppType = static_cast<std::size_t>(proto::MessageType::RppReport);
    for (const auto &board : boards) {
        const auto &sent = board->framesSent();
        session.frames += std::accumulate(sent.begin(), sent.end(), std::uint64_t{0});
        session.rppReports += sent[rppType];
    }
    session.durationUs = static_cast<qint64>(durationUs);
    return session;
}

SimulatedSessionPipeline::SimulatedSessionPipeline(const SimulatedSession &session)
{
    for (const QString &name : session.boardNames) {
        auto link = std::make_unique<SimulatedSessionLink>(name);
        links.push_back(link.get());
        pipeline.addBoard(std::move(link));
    }
    QObject::connect(&pipeline, &Pipeline::sampleAdded, [this](const NeighbourSample &) { ++samples; });
}

SimulatedSessionPipeline::~SimulatedSessionPipeline() { pipeline.closeAll(); }

void SimulatedSessionPipeline::feed(const SimulatedSession &session) { feed(session, 0, session.reads.size()); }

void SimulatedSessionPipeline::feed(const SimulatedSession &session, std::size_t first, std::size_t last)
{
    for (std::size_t i = first; i < std::min(last, session.reads.size()); ++i) {
        const SimulatedRead &read = session.reads[i];
        links.at(static_cast<std::size_t>(read.slot))->deliver(read);
    }
}

} // namespace reloki::sim
