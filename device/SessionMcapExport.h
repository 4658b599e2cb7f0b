#pragma once

// A session recording as an MCAP file (docs/file-formats.md, "MCAP
// export"): JSON-encoded channels with JSON schemas, per board
//   /board/<id>/estimates     one message per estimate (source board|station)
//   /board/<id>/measurements  one message per RPP report, per antenna values
//   /board/<id>/health        the board's health frames, decoded
//   /board/<id>/info          the board's board_info frames, decoded
//   /board/<id>/scene         foxglove.SceneUpdate: the neighbours of the station's estimates
// and /transforms (foxglove.FrameTransforms: each board's frame), the
// channels Foxglove's 3D panel draws (FoxgloveChannels.h).
// log_time and publish_time are the host time in nanoseconds; the device
// time is in every payload. `reloki export --mcap` writes it.

#include "OutputFile.h"
#include "Result.h"
#include "SessionReader.h"

#include <cstdint>
#include <map>
#include <string>

namespace reloki {

struct McapExportCounts {
    std::map<std::string, std::uint64_t> messagesByTopic;
    std::uint64_t messages = 0;
    std::uint64_t bytes = 0; ///< the file's size
};

/// Writes the whole recording to `outputPath` as an OutputFile under
/// `rules` (it appears only once complete). The error names the recording
/// or the output and what failed.
Result<McapExportCounts> exportSessionToMcap(SessionReader &reader, const std::string &outputPath,
                                             const OutputRules &rules = {});

} // namespace reloki
