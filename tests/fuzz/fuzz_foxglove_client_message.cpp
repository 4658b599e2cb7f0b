// The Foxglove WebSocket server's client-message parser
// (model/FoxgloveClientMessage): the fuzzer's bytes as a client's text
// message. Whatever they are, one answer and no exception; a malformed one
// says why, and a subscribe or unsubscribe never names more than a client
// may hold.
#include "FoxgloveClientMessage.h"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    using Kind = reloki::FoxgloveClientMessage::Kind;
    const std::string_view text(reinterpret_cast<const char *>(data), size);
    const reloki::FoxgloveClientMessage message = reloki::parseFoxgloveClientMessage(text);
    const std::size_t limit = reloki::kMaxFoxgloveSubscriptionsPerClient;
    bool sound = false;
    switch (message.kind) {
    case Kind::Malformed:
        sound = !message.problem.empty();
        break;
    case Kind::Subscribe:
        sound = message.subscriptions.size() <= limit;
        break;
    case Kind::Unsubscribe:
        sound = message.subscriptionIds.size() <= limit;
        break;
    case Kind::Unsupported:
        sound = !reloki::foxgloveCapabilityOf(message.op).empty();
        break;
    case Kind::Unknown:
        sound = reloki::foxgloveCapabilityOf(message.op).empty();
        break;
    }
    if (!sound)
        std::abort();
    return 0;
}
