#pragma once

#include "FoxgloveChannels.h"
#include "NeighbourSample.h"

#include <QObject>

#include <map>

namespace reloki {

class FoxgloveServer;
class Pipeline;

/// What a pipeline's boards send, served live: each frame of a watched
/// board (with the station's sample of an RPP report) goes through the
/// channel catalogue (FoxgloveChannels), whose new channels the server
/// advertises and whose messages it publishes; so does each swarm update of
/// the pipeline (Pipeline::setSwarm), on /swarm/transforms and /swarm/poses. Lives in the pipeline's
/// thread, beside the server.
class FoxgloveFeed : public QObject {
    Q_OBJECT
public:
    FoxgloveFeed(Pipeline &pipeline, FoxgloveServer &server, QObject *parent = nullptr);

    /// Serves the board in `slot` from now on (call it after
    /// Pipeline::addBoard, so the pipeline has estimated a frame's RPP
    /// before the feed sees the frame).
    void watchBoard(int slot);

private:
    void onFrame(int slot, const BoardFrame &frame);
    /// A swarm update of the pipeline: one /swarm/transforms message.
    void onSwarm(const std::vector<SwarmPose> &poses);
    void publish(const FoxgloveBatch &batch);

    Pipeline &m_pipeline;
    FoxgloveServer &m_server;
    FoxgloveChannels m_channels;
    /// The pipeline's latest sample per slot, for the frame that made it.
    std::map<int, NeighbourSample> m_sampleBySlot;
};

} // namespace reloki
