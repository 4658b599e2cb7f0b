#include "FoxgloveFeed.h"

#include "FoxgloveServer.h"
#include "Pipeline.h"

#include <cmath>

namespace reloki {

FoxgloveFeed::FoxgloveFeed(Pipeline &pipeline, FoxgloveServer &server, QObject *parent)
    : QObject(parent), m_pipeline(pipeline), m_server(server)
{
    connect(&m_pipeline, &Pipeline::sampleAdded, this,
            [this](const NeighbourSample &sample) { m_sampleBySlot[sample.slot] = sample; });
    connect(&m_pipeline, &Pipeline::swarmUpdated, this, &FoxgloveFeed::onSwarm);
}

void FoxgloveFeed::onSwarm(const std::vector<SwarmPose> &poses)
{
    if (poses.empty())
        return;
    const auto hostUs = static_cast<qint64>(std::llround(poses.front().hostTimeS * 1e6));
    publish(m_channels.addSwarmPoses(hostUs, poses));
}

void FoxgloveFeed::watchBoard(int slot)
{
    connect(&m_pipeline.session(slot), &BoardSession::frameReceived, this,
            [this, slot](const BoardFrame &frame) { onFrame(slot, frame); });
}

void FoxgloveFeed::onFrame(int slot, const BoardFrame &frame)
{
    const NeighbourSample *sample = nullptr;
    if (std::holds_alternative<proto::RppReport>(frame.frame.message)) {
        const auto found = m_sampleBySlot.find(slot);
        if (found != m_sampleBySlot.end() && found->second.hostTimeUs == frame.hostTimeUs)
            sample = &found->second;
    }
    publish(m_channels.addFrame(slot, frame, sample));
}

void FoxgloveFeed::publish(const FoxgloveBatch &batch)
{
    for (const FoxgloveChannel &channel : batch.newChannels)
        m_server.addChannel(channel);
    for (const FoxgloveMessage &message : batch.messages)
        m_server.publish(message);
}

} // namespace reloki
