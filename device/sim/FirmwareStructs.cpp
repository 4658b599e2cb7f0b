#include "FirmwareStructs.h"

#include <algorithm>

namespace reloki::sim {

using namespace proto;

reloki_text firmwareText(const std::string &text) { return reloki_text{text.data(), text.size()}; }

reloki_value firmwareValue(const ParamWireValue &value)
{
    reloki_value v{};
    if (const auto *i = std::get_if<std::int32_t>(&value)) {
        v.tag = RELOKI_VALUE_I32;
        v.as.i32 = *i;
    } else if (const auto *d = std::get_if<double>(&value)) {
        v.tag = RELOKI_VALUE_F64;
        v.as.f64 = *d;
    } else {
        v.tag = RELOKI_VALUE_BOOL;
        v.as.boolean = std::get<bool>(value) ? 1 : 0;
    }
    return v;
}

ParamWireValue stationValue(const reloki_value &value)
{
    switch (value.tag) {
    case RELOKI_VALUE_F64:
        return value.as.f64;
    case RELOKI_VALUE_BOOL:
        return value.as.boolean != 0;
    default:
        return value.as.i32;
    }
}

reloki_board_info firmwareStruct(const BoardInfo &m)
{
    reloki_board_info c{};
    c.board_id = m.boardId;
    c.usb_serial = firmwareText(m.usbSerial);
    std::copy(m.firmwareVersion.begin(), m.firmwareVersion.end(), c.firmware);
    c.protocol_version = m.protocolVersion;
    c.array_kind = static_cast<std::uint8_t>(m.arrayKind);
    for (std::size_t n = 0; n < 4; ++n)
        std::copy(m.antennaPositionsMm[n].begin(), m.antennaPositionsMm[n].end(), c.antenna_mm[n]);
    c.channel = m.channel;
    return c;
}

reloki_rpp_report firmwareStruct(const RppReport &m)
{
    reloki_rpp_report c{};
    c.source_id = m.sourceId;
    c.rpp_seq = m.rppSeq;
    c.twr_ok = m.twrOk ? 1 : 0;
    c.range_m = m.rangeM;
    for (std::size_t n = 0; n < 4; ++n) {
        const AntennaSample &a = m.antennas[n];
        c.antennas[n] = {a.i, a.q, a.sfdAngleRad, a.firstPathIndex, a.firstPathPowerDbm, a.rxPowerDbm};
    }
    c.board_status = static_cast<std::uint8_t>(m.boardStatus);
    c.board_mask = m.boardMask;
    c.board_az_rad = m.boardAzimuthRad;
    c.board_el_rad = m.boardElevationRad;
    return c;
}

reloki_health firmwareStruct(const Health &m)
{
    return reloki_health{m.uptimeS,         m.rppAttempts,     m.failuresInit, m.failuresData,
                         m.failuresRanging, m.failuresBearing, m.csmaBackoffs, m.queueDepth};
}

reloki_cell_marker firmwareStruct(const CellMarker &m)
{
    return reloki_cell_marker{m.cellIndex, m.trueRangeM, m.panRad, m.tiltRad, m.readings};
}

} // namespace reloki::sim
