#pragma once

// The station's message values as firmware/'s C structs and back: how the
// simulated board (BoardWire) hands its messages to the library's
// encoders and reads its parser's values, and how the library's tests hold
// it against the station.

#include "Messages.h"

#include "reloki_encode.h"

#include <string>

namespace reloki::sim {

/// The bytes of `text` (any bytes; the encoder repairs them), valid while `text` is.
reloki_text firmwareText(const std::string &text);
reloki_value firmwareValue(const proto::ParamWireValue &value);
proto::ParamWireValue stationValue(const reloki_value &value);
/// The struct of each fixed-size message (strings point into `m`).
reloki_board_info firmwareStruct(const proto::BoardInfo &m);
reloki_rpp_report firmwareStruct(const proto::RppReport &m);
reloki_health firmwareStruct(const proto::Health &m);
reloki_cell_marker firmwareStruct(const proto::CellMarker &m);

} // namespace reloki::sim
