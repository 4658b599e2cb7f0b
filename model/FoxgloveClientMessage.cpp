#include "FoxgloveClientMessage.h"

#include "JsonDepth.h"

#include <nlohmann/json.hpp>

#include <array>
#include <limits>
#include <optional>
#include <utility>

namespace reloki {

namespace {

using Json = nlohmann::json;
using Kind = FoxgloveClientMessage::Kind;

/// The client operations of foxglove.websocket.v1 beyond subscribe and
/// unsubscribe, with the server capability each needs.
constexpr std::array<std::pair<std::string_view, std::string_view>, 9> kCapabilityOps = {{
    {"advertise", "clientPublish"},
    {"unadvertise", "clientPublish"},
    {"getParameters", "parameters"},
    {"setParameters", "parameters"},
    {"subscribeParameterUpdates", "parametersSubscribe"},
    {"unsubscribeParameterUpdates", "parametersSubscribe"},
    {"subscribeConnectionGraph", "connectionGraph"},
    {"unsubscribeConnectionGraph", "connectionGraph"},
    {"fetchAsset", "assets"},
}};

FoxgloveClientMessage malformed(std::string op, std::string problem)
{
    FoxgloveClientMessage message;
    message.kind = Kind::Malformed;
    message.op = std::move(op);
    message.problem = std::move(problem);
    return message;
}

/// A JSON number that is a whole number from 0 to 2^32-1 (the protocol's ids).
std::optional<std::uint32_t> readId(const Json &value)
{
    if (!value.is_number_unsigned())
        return std::nullopt;
    const auto id = value.get<std::uint64_t>();
    if (id > std::numeric_limits<std::uint32_t>::max())
        return std::nullopt;
    return static_cast<std::uint32_t>(id);
}

/// A message of `kind` whose array `field` (at most
/// kMaxFoxgloveSubscriptionsPerClient entries) `readEntry(entry, message)`
/// reads entry by entry, returning what is wrong with one, empty if nothing.
template <class ReadEntry>
FoxgloveClientMessage readEach(const Json &object, Kind kind, const char *op, const char *field, ReadEntry readEntry)
{
    const auto found = object.find(field);
    if (found == object.end() || !found->is_array())
        return malformed(op, std::string("\"") + field + "\" must be an array");
    if (found->size() > kMaxFoxgloveSubscriptionsPerClient)
        return malformed(op, std::string("\"") + field + "\" names more than " +
                                 std::to_string(kMaxFoxgloveSubscriptionsPerClient) + " subscriptions");
    FoxgloveClientMessage message;
    message.kind = kind;
    message.op = op;
    for (const Json &entry : *found) {
        if (std::string problem = readEntry(entry, message); !problem.empty())
            return malformed(op, std::move(problem));
    }
    return message;
}

FoxgloveClientMessage readSubscribe(const Json &object)
{
    return readEach(object, Kind::Subscribe, "subscribe", "subscriptions",
                    [](const Json &entry, FoxgloveClientMessage &message) -> std::string {
                        if (!entry.is_object())
                            return "each subscription must be an object {\"id\", \"channelId\"}";
                        const auto id = entry.find("id");
                        const auto channel = entry.find("channelId");
                        const auto subscriptionId = id == entry.end() ? std::nullopt : readId(*id);
                        const auto channelId = channel == entry.end() ? std::nullopt : readId(*channel);
                        if (!subscriptionId || !channelId)
                            return "a subscription's \"id\" and \"channelId\" must be whole numbers from 0 to "
                                   "4294967295";
                        message.subscriptions.push_back({*subscriptionId, *channelId});
                        return {};
                    });
}

FoxgloveClientMessage readUnsubscribe(const Json &object)
{
    return readEach(object, Kind::Unsubscribe, "unsubscribe", "subscriptionIds",
                    [](const Json &entry, FoxgloveClientMessage &message) -> std::string {
                        const std::optional<std::uint32_t> id = readId(entry);
                        if (!id)
                            return "\"subscriptionIds\" must hold whole numbers from 0 to 4294967295";
                        message.subscriptionIds.push_back(*id);
                        return {};
                    });
}

} // namespace

std::string_view foxgloveCapabilityOf(std::string_view op)
{
    for (const auto &[name, capability] : kCapabilityOps) {
        if (name == op)
            return capability;
    }
    return {};
}

FoxgloveClientMessage parseFoxgloveClientMessage(std::string_view text)
{
    if (text.size() > kMaxFoxgloveClientMessageBytes)
        return malformed({}, "a message may hold at most " + std::to_string(kMaxFoxgloveClientMessageBytes) + " bytes");
    Json object;
    try {
        object = parseJsonBounded(text);
    } catch (const Json::exception &error) {
        return malformed({}, "not JSON: " + jsonLibraryMessage(error));
    } catch (const JsonRefused &refused) {
        return malformed({}, "not accepted as JSON: " + refused.reason);
    }
    if (!object.is_object())
        return malformed({}, "a message must be a JSON object");
    const auto op = object.find("op");
    if (op == object.end() || !op->is_string())
        return malformed({}, "a message must have a string \"op\"");
    const std::string name = op->get<std::string>();
    if (name == "subscribe")
        return readSubscribe(object);
    if (name == "unsubscribe")
        return readUnsubscribe(object);
    FoxgloveClientMessage message;
    message.op = name;
    message.kind = foxgloveCapabilityOf(name).empty() ? Kind::Unknown : Kind::Unsupported;
    return message;
}

} // namespace reloki
