#pragma once

// What a Foxglove WebSocket client (subprotocol foxglove.websocket.v1)
// asks of the station's server, read from the text message it sent. The
// server declares no optional capability, so of the client's operations
// only subscribe and unsubscribe are served; the others are recognised and
// answered with an error status naming the capability they need.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace reloki {

/// Largest text message a client may send (a subscribe to every channel of
/// many boards is a few kilobytes); a longer one is refused unread.
inline constexpr std::size_t kMaxFoxgloveClientMessageBytes = 64 * 1024;
/// Most subscriptions one client may hold at once, and so name in one
/// subscribe or unsubscribe.
inline constexpr std::size_t kMaxFoxgloveSubscriptionsPerClient = 1024;

/// One entry of a subscribe: the client's own id for the subscription and
/// the advertised channel it wants.
struct FoxgloveSubscription {
    std::uint32_t id = 0;
    std::uint32_t channelId = 0;
};

/// A client's text message, read.
struct FoxgloveClientMessage {
    enum class Kind {
        Subscribe,
        Unsubscribe,
        /// An operation of the protocol that needs a capability the server
        /// does not declare (client publishing, parameters, services,
        /// connection graph, assets): `op` names it.
        Unsupported,
        /// An `op` the protocol does not have.
        Unknown,
        /// Not JSON, not an object, no string `op`, a field missing or of
        /// the wrong type, too long: `problem` says what.
        Malformed,
    };
    Kind kind = Kind::Malformed;
    std::string op;
    std::vector<FoxgloveSubscription> subscriptions; ///< Subscribe
    std::vector<std::uint32_t> subscriptionIds;      ///< Unsubscribe
    std::string problem;                             ///< Malformed
};

/// Reads one text message of a client; never throws, whatever the bytes.
FoxgloveClientMessage parseFoxgloveClientMessage(std::string_view text);

/// The capability the protocol's operation `op` needs ("clientPublish",
/// "parameters", ...), empty for subscribe, unsubscribe and unknown ops.
std::string_view foxgloveCapabilityOf(std::string_view op);

} // namespace reloki
