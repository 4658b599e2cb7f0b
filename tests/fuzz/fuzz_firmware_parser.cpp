// The board-side request parser (firmware/src/reloki_parser.c): the
// fuzzer's bytes as a host's stream, whole through the callback API and in
// chunks (sizes taken from the data) through the poll API.
//
// Checked beyond "no crash": both ways deliver the same frames and
// counters, less than one frame stays buffered, and the station's own
// FrameDecoder on the same bytes agrees: the same good-CRC frames in the
// same order, the same framing counters, and each request's fields equal
// to what the station decodes. Every frame with a problem gets a bad
// request answer the station decodes. Seeds: the host requests of
// docs/protocol.md's worked examples, with garbage between them.
#include "FrameDecoder.h"
#include "Messages.h"

#include "reloki_parser.h"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace {

using namespace reloki::proto;

void require(bool condition)
{
    if (!condition)
        std::abort();
}

void collect(const reloki_request *request, void *context)
{
    static_cast<std::vector<reloki_request> *>(context)->push_back(*request);
}

// The value by its tag: the union's other bytes are not part of it.
bool sameValue(const reloki_value &a, const reloki_value &b)
{
    if (a.tag != b.tag)
        return false;
    switch (a.tag) {
    case RELOKI_VALUE_I32:
        return a.as.i32 == b.as.i32;
    case RELOKI_VALUE_F64:
        return std::memcmp(&a.as.f64, &b.as.f64, 8) == 0;
    default:
        return a.as.boolean == b.as.boolean;
    }
}

bool sameRequest(const reloki_request &a, const reloki_request &b)
{
    return a.problem == b.problem && a.type == b.type && a.seq == b.seq && a.time_us == b.time_us &&
           a.name_length == b.name_length && std::memcmp(a.name, b.name, a.name_length + 1u) == 0 &&
           sameValue(a.value, b.value) && a.taps_before == b.taps_before && a.taps_after == b.taps_after;
}

bool sameCounters(const reloki_parser_counters &a, const reloki_parser_counters &b)
{
    return std::memcmp(&a, &b, sizeof a) == 0;
}

// A good-CRC frame as the station saw it: a message, or a reject.
struct StationFrame {
    std::uint8_t type = 0;
    std::uint16_t seq = 0;
    bool unknownType = false;
    std::optional<Message> message;
};

bool sameValue(const reloki_value &got, const ParamWireValue &want)
{
    if (got.tag != want.index())
        return false;
    if (const auto *i = std::get_if<std::int32_t>(&want))
        return got.as.i32 == *i;
    if (const auto *d = std::get_if<double>(&want))
        return std::memcmp(&got.as.f64, d, 8) == 0;
    return got.as.boolean == (std::get<bool>(want) ? 1 : 0);
}

// What the board parsed against what the station decoded of one frame.
void checkAgainstStation(const reloki_request &got, const StationFrame &want)
{
    require(got.type == want.type && got.seq == want.seq);
    require(got.name[got.name_length] == '\0');
    const bool boardType = isKnownMessageType(want.type) && got.problem == RELOKI_REQUEST_BOARD_TYPE;
    if (want.unknownType) {
        require(got.problem == RELOKI_REQUEST_UNKNOWN_TYPE);
        return;
    }
    if (!want.message) {
        require(got.problem == RELOKI_REQUEST_MALFORMED || boardType);
        return;
    }
    if (boardType)
        return;
    require(got.problem == RELOKI_REQUEST_OK);
    const Message &m = *want.message;
    if (const auto *get = std::get_if<ParamGet>(&m))
        require(std::string(got.name, got.name_length) == get->name);
    if (const auto *set = std::get_if<ParamSet>(&m))
        require(std::string(got.name, got.name_length) == set->name && sameValue(got.value, set->value));
    if (const auto *cir = std::get_if<CirRequest>(&m))
        require(got.taps_before == cir->tapsBefore && got.taps_after == cir->tapsAfter);
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    // Whole, through the callback.
    auto whole = std::make_unique<reloki_parser>();
    reloki_parser_init(whole.get());
    std::vector<reloki_request> wholeRequests;
    reloki_parser_feed(whole.get(), data, size, collect, &wholeRequests);
    require(whole->end - whole->start < RELOKI_MAX_FRAME_BYTES);

    // In chunks of 1..64 bytes, through push and poll.
    auto chunked = std::make_unique<reloki_parser>();
    reloki_parser_init(chunked.get());
    std::vector<reloki_request> chunkedRequests;
    reloki_request request;
    std::size_t pos = 0;
    while (pos < size) {
        const std::size_t chunk = std::min<std::size_t>(size - pos, 1u + data[pos] % 64u);
        std::size_t offered = 0;
        while (offered < chunk) {
            const std::size_t taken = reloki_parser_push(chunked.get(), data + pos + offered, chunk - offered);
            require(taken > 0);
            offered += taken;
            while (reloki_parser_poll(chunked.get(), &request))
                chunkedRequests.push_back(request);
        }
        require(chunked->end - chunked->start < RELOKI_MAX_FRAME_BYTES);
        pos += chunk;
    }
    require(sameCounters(whole->counters, chunked->counters));
    require(wholeRequests.size() == chunkedRequests.size());
    for (std::size_t n = 0; n < wholeRequests.size(); ++n)
        require(sameRequest(wholeRequests[n], chunkedRequests[n]));

    // The station's decoder on the same bytes.
    FrameDecoder station;
    std::vector<StationFrame> stationFrames;
    station.feed(
        std::span(data, size),
        [&](DecodedFrame &&frame) {
            stationFrames.push_back({frame.type, frame.seq, false, std::move(frame.message)});
        },
        [&](const DecodedFrame &frame, bool unknownType) {
            stationFrames.push_back({frame.type, frame.seq, unknownType, std::nullopt});
        });
    const LinkCounters &s = station.counters();
    const reloki_parser_counters &c = whole->counters;
    require(c.bytes == s.bytes && c.crc_errors == s.crcErrors && c.resyncs == s.resyncs &&
            c.dropped_bytes == s.droppedBytes && c.oversize_headers == s.oversizeFrames &&
            c.unknown_types == s.unknownTypes);
    require(c.requests + c.board_types + c.malformed == s.frames + s.malformed);
    require(wholeRequests.size() == stationFrames.size());
    for (std::size_t n = 0; n < wholeRequests.size(); ++n)
        checkAgainstStation(wholeRequests[n], stationFrames[n]);

    // Every problem answered with an ack the station reads back.
    std::uint8_t answer[RELOKI_MAX_FRAME_BYTES];
    const reloki_frame_out out{answer, sizeof answer, 1, 2};
    for (const reloki_request &r : wholeRequests) {
        const std::size_t bytes = reloki_encode_bad_request(&out, &r);
        require((bytes > 0) == (r.problem != RELOKI_REQUEST_OK));
        if (!bytes)
            continue;
        FrameDecoder reader;
        int acks = 0;
        reader.feed(std::span(answer, bytes), [&](DecodedFrame &&frame) {
            const auto *ack = std::get_if<Ack>(&frame.message);
            require(ack && ack->requestType == r.type && ack->requestSeq == r.seq && ack->code == AckCode::BadRequest &&
                    !ack->detail.empty());
            ++acks;
        });
        require(acks == 1);
    }
    return 0;
}
