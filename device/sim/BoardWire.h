#pragma once

#include "Messages.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <vector>

struct reloki_parser;

namespace reloki::sim {

/// One frame with a good CRC from the host, as firmware/'s parser read it.
struct HostRequest {
    std::uint8_t type = 0;
    std::uint16_t seq = 0; ///< what an ack's request_seq echoes
    /// The request with its fields; nullopt when the board cannot read it
    /// (a type the protocol does not define, a type only a board sends, a
    /// payload that does not decode): then `problem` says which.
    std::optional<proto::Message> message;
    std::uint8_t problem = 0; ///< firmware/'s reloki_request_problem
};

/// The simulated board's side of the wire, through firmware/'s C library:
/// every frame the board sends is made by the library's encoders and every
/// request it reads comes out of the library's incremental parser, so the
/// simulator speaks exactly what a board built on the library speaks.
class BoardWire {
public:
    BoardWire();
    ~BoardWire();
    /// A copy parses on from where `other` is (a board copied mid-frame).
    BoardWire(const BoardWire &other);
    BoardWire &operator=(const BoardWire &other);

    /// Forgets a partial frame and the parser's counters (a reset).
    void reset();
    /// Host bytes in any chunking; `onRequest` for each frame with a good
    /// CRC, in order. A frame with a bad CRC is no request.
    void receive(std::span<const std::uint8_t> bytes, const std::function<void(const HostRequest &)> &onRequest);

    /// Appends board-to-host `message` as the frame `seq` at `deviceTimeUs`;
    /// false, with nothing appended, when the library's encoder refuses it
    /// (a count over its bound, an enumeration the page does not define).
    static bool encode(const proto::Message &message, std::uint16_t seq, std::uint64_t deviceTimeUs,
                       std::vector<std::uint8_t> &out);
    /// Appends the library's answer to a request it could not read: ack
    /// code 7 (bad request) naming what it could not read.
    static bool encodeBadRequest(const HostRequest &request, std::uint16_t seq, std::uint64_t deviceTimeUs,
                                 std::vector<std::uint8_t> &out);
    /// Rewrites the CRC of the whole frame `frame` (after its bytes were
    /// changed): the library's CRC-32 continuing `crc`, where 0 is the
    /// page's and 0xFFFFFFFF gives the initial value 0.
    static void reseal(std::span<std::uint8_t> frame, std::uint32_t crc = 0);

private:
    std::unique_ptr<reloki_parser> m_parser;
};

} // namespace reloki::sim
