#include "BoardWire.h"

#include "FirmwareStructs.h"

#include "reloki_encode.h"
#include "reloki_parser.h"

#include <algorithm>
#include <array>
#include <type_traits>

namespace reloki::sim {

namespace {

using namespace proto;

/// Encodes with `encode` into a frame-sized buffer and appends what it wrote.
template <typename C>
bool appendFrame(size_t (*encode)(const reloki_frame_out *, const C *), const C &message, std::uint16_t seq,
                 std::uint64_t deviceTimeUs, std::vector<std::uint8_t> &out)
{
    std::array<std::uint8_t, RELOKI_MAX_FRAME_BYTES> frame{};
    const reloki_frame_out where{frame.data(), frame.size(), seq, deviceTimeUs};
    const std::size_t bytes = encode(&where, &message);
    out.insert(out.end(), frame.begin(), frame.begin() + static_cast<std::ptrdiff_t>(bytes));
    return bytes > 0;
}

bool appendCirReply(const CirReply &m, std::uint16_t seq, std::uint64_t deviceTimeUs, std::vector<std::uint8_t> &out)
{
    const std::size_t count = m.taps[0].size();
    if (count > RELOKI_MAX_CIR_TAPS ||
        std::any_of(m.taps.begin(), m.taps.end(), [&](const auto &taps) { return taps.size() != count; }))
        return false;
    std::array<std::array<reloki_cir_tap, RELOKI_MAX_CIR_TAPS>, 4> taps{};
    reloki_cir_reply c{};
    c.source_id = m.sourceId;
    c.rpp_seq = m.rppSeq;
    c.first_tap = m.firstTapIndex;
    c.count = static_cast<std::uint8_t>(count);
    for (std::size_t n = 0; n < 4; ++n) {
        for (std::size_t t = 0; t < count; ++t)
            taps[n][t] = {m.taps[n][t].i, m.taps[n][t].q};
        c.taps[n] = taps[n].data();
    }
    return appendFrame(reloki_encode_cir_reply, c, seq, deviceTimeUs, out);
}

/// The request a parsed frame holds, with its fields.
std::optional<Message> messageOf(const reloki_request &request)
{
    const std::string name(request.name, request.name_length);
    switch (static_cast<MessageType>(request.type)) {
    case MessageType::BoardInfoRequest:
        return BoardInfoRequest{};
    case MessageType::ParamListRequest:
        return ParamListRequest{};
    case MessageType::ParamGet:
        return ParamGet{name};
    case MessageType::ParamSet:
        return ParamSet{name, stationValue(request.value)};
    case MessageType::ParamSave:
        return ParamSave{};
    case MessageType::ParamReset:
        return ParamReset{};
    case MessageType::Reboot:
        return Reboot{};
    case MessageType::CirRequest:
        return CirRequest{request.taps_before, request.taps_after};
    default:
        return std::nullopt;
    }
}

} // namespace

BoardWire::BoardWire() : m_parser(std::make_unique<reloki_parser>()) { reloki_parser_init(m_parser.get()); }

BoardWire::~BoardWire() = default;

BoardWire::BoardWire(const BoardWire &other) : m_parser(std::make_unique<reloki_parser>(*other.m_parser)) {}

BoardWire &BoardWire::operator=(const BoardWire &other)
{
    *m_parser = *other.m_parser;
    return *this;
}

void BoardWire::reset() { reloki_parser_init(m_parser.get()); }

void BoardWire::receive(std::span<const std::uint8_t> bytes, const std::function<void(const HostRequest &)> &onRequest)
{
    // The poll API rather than the callback one: no C frame between here
    // and a handler that may throw.
    reloki_request request{};
    std::size_t taken = 0;
    while (taken < bytes.size()) {
        taken += reloki_parser_push(m_parser.get(), bytes.data() + taken, bytes.size() - taken);
        while (reloki_parser_poll(m_parser.get(), &request)) {
            HostRequest host;
            host.type = request.type;
            host.seq = request.seq;
            host.problem = request.problem;
            if (request.problem == RELOKI_REQUEST_OK)
                host.message = messageOf(request);
            onRequest(host);
        }
    }
}

bool BoardWire::encode(const Message &message, std::uint16_t seq, std::uint64_t deviceTimeUs,
                       std::vector<std::uint8_t> &out)
{
    return std::visit(
        [&](const auto &m) {
            using T = std::decay_t<decltype(m)>;
            if constexpr (std::is_same_v<T, BoardInfo>) {
                return appendFrame(reloki_encode_board_info, firmwareStruct(m), seq, deviceTimeUs, out);
            } else if constexpr (std::is_same_v<T, Health>) {
                return appendFrame(reloki_encode_health, firmwareStruct(m), seq, deviceTimeUs, out);
            } else if constexpr (std::is_same_v<T, CellMarker>) {
                return appendFrame(reloki_encode_cell_marker, firmwareStruct(m), seq, deviceTimeUs, out);
            } else if constexpr (std::is_same_v<T, RppReport>) {
                return appendFrame(reloki_encode_rpp_report, firmwareStruct(m), seq, deviceTimeUs, out);
            } else if constexpr (std::is_same_v<T, AppMessage>) {
                const reloki_app_message c{m.sourceId, m.messageId, m.packetCount, m.data.data(), m.data.size()};
                return appendFrame(reloki_encode_app_message, c, seq, deviceTimeUs, out);
            } else if constexpr (std::is_same_v<T, LogLine>) {
                const reloki_log_line c{static_cast<std::uint8_t>(m.severity), firmwareText(m.text)};
                return appendFrame(reloki_encode_log_line, c, seq, deviceTimeUs, out);
            } else if constexpr (std::is_same_v<T, ParamValue>) {
                const reloki_param_value c{m.index, m.count, firmwareText(m.name), firmwareValue(m.value)};
                return appendFrame(reloki_encode_param_value, c, seq, deviceTimeUs, out);
            } else if constexpr (std::is_same_v<T, Ack>) {
                const reloki_ack c{m.requestType, m.requestSeq, static_cast<std::uint8_t>(m.code),
                                   firmwareText(m.detail)};
                return appendFrame(reloki_encode_ack, c, seq, deviceTimeUs, out);
            } else if constexpr (std::is_same_v<T, CirReply>) {
                return appendCirReply(m, seq, deviceTimeUs, out);
            } else {
                return false; // a host-to-board message: a board never sends it
            }
        },
        message);
}

bool BoardWire::encodeBadRequest(const HostRequest &request, std::uint16_t seq, std::uint64_t deviceTimeUs,
                                 std::vector<std::uint8_t> &out)
{
    reloki_request parsed{};
    parsed.problem = request.problem;
    parsed.type = request.type;
    parsed.seq = request.seq;
    return appendFrame(reloki_encode_bad_request, parsed, seq, deviceTimeUs, out);
}

void BoardWire::reseal(std::span<std::uint8_t> frame, std::uint32_t crc)
{
    const std::size_t covered = frame.size() - RELOKI_CRC_BYTES - 2;
    const std::uint32_t value = reloki_crc32(frame.data() + 2, covered, crc);
    for (std::size_t n = 0; n < RELOKI_CRC_BYTES; ++n)
        frame[2 + covered + n] = static_cast<std::uint8_t>(value >> (8 * n));
}

} // namespace reloki::sim
