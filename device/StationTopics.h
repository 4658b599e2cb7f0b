#pragma once

// The station's own topics (docs/file-formats.md, "MCAP export"): their
// JSON schemas and the one builder of each message, which the MCAP export
// and the Foxglove channels share, so a message reads the same in a file
// and live.

#include "BoardSession.h"
#include "NeighbourSample.h"
#include "SessionReader.h"
#include "SwarmPose.h"

#include <cstdint>
#include <optional>
#include <string>

namespace reloki {

/// SwarmPoses is the swarm's, not a board's: its topic is "/swarm/poses".
enum class StationTopic { Estimates, Measurements, Health, Info, PairPhases, SwarmPoses };

struct StationTopicInfo {
    const char *topicSuffix; ///< "estimates": the topic is "/board/<id>/estimates"
    const char *schemaName;  ///< "reloki.Estimate"
    const char *schema;      ///< the JSON schema's text (draft 2020-12)
};

const StationTopicInfo &stationTopicInfo(StationTopic topic);

/// "/board/3"; a board whose id never came is "/slot/1".
std::string boardTopicPrefix(std::optional<int> boardId, int slot);

/// A reloki.Estimate message: an estimates row.
std::string estimateMessageJson(const SessionEstimate &row);
/// A reloki.Measurement message: the measurements of one RPP report.
std::string measurementMessageJson(const SessionMeasurement &row);
/// A reloki.Health message: a health frame of the board `boardId`.
std::string healthMessageJson(qint64 hostUs, qint64 deviceUs, std::optional<int> boardId, const proto::Health &health);
/// A reloki.PairPhases message: the station's per-pair phase differences
/// and mask of one sample.
std::string pairPhasesMessageJson(const NeighbourSample &sample);

/// A reloki.SwarmPose message: one board's pose of a swarm update (an
/// unplaced board's pose fields null).
std::string swarmPoseMessageJson(const SwarmPose &pose);

/// The measurements row of an RPP report as the recorder writes it: the
/// station's phases when it has a sample of it, else atan2(Q, I) - SFD.
SessionMeasurement measurementOf(int slot, const BoardFrame &frame, const proto::RppReport &rpp,
                                 const NeighbourSample *sample);

} // namespace reloki
