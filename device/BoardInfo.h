#pragma once

// What the station makes of a board's board_info: its firmware as text, the
// array it reports on its channel's carrier, and the JSON recordings and
// MCAP exports keep of it. Qt-free, like the messages.

#include "ArrayGeometry.h"
#include "Messages.h"
#include "Result.h"

#include <cstdint>
#include <string>

namespace reloki {

/// "major.minor.patch".
std::string firmwareText(const proto::BoardInfo &info);

ArrayKind arrayKindOf(proto::ArrayKindCode code);
proto::ArrayKindCode arrayKindCodeOf(ArrayKind kind);

/// The carrier of the board's channel; an error for a channel the station
/// does not know (it cannot place a phase on an unknown wavelength).
Result<Carrier> boardCarrier(const proto::BoardInfo &info);
/// The value of the radio.channel parameter (an index into its names "5",
/// "9") that the board's channel means.
Result<std::int32_t> radioChannelIndex(const proto::BoardInfo &info);

/// The antenna positions the board reports, in metres.
ArrayGeometry::Positions boardPositions(const proto::BoardInfo &info);
/// The array the board reports, on its channel's carrier: an error for an
/// unknown channel or positions that make no usable array.
Result<ArrayGeometry> boardArray(const proto::BoardInfo &info);

/// A recording's board_info row (docs/file-formats.md): compact JSON, keys
/// in order, the positions as the exact values of the board's floats.
std::string boardInfoRecordingJson(const proto::BoardInfo &info);
/// The board_info a recording's row holds (the JSON above read back; a
/// null position is NaN): an error naming the first key missing or wrong.
Result<proto::BoardInfo> boardInfoFromRecordingJson(const std::string &json);
/// An MCAP export's reloki.BoardInfo message: the times, then the fields in
/// the schema's order, the positions as the shortest decimals that read
/// back as the board's floats.
std::string boardInfoMessageJson(const proto::BoardInfo &info, std::int64_t hostUs, std::int64_t deviceUs);

} // namespace reloki
