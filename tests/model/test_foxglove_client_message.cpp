// FoxgloveClientMessage: what a Foxglove WebSocket client asks, read from
// its text message; whatever the bytes, an answer and no exception.
#include "FoxgloveClientMessage.h"

#include <gtest/gtest.h>

#include <string>

using namespace reloki;
using Kind = FoxgloveClientMessage::Kind;

TEST(FoxgloveClientMessage, SubscribeListsEachSubscriptionWithItsChannel)
{
    const FoxgloveClientMessage message = parseFoxgloveClientMessage(
        R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":3},{"id":4294967295,"channelId":5}]})");
    ASSERT_EQ(message.kind, Kind::Subscribe) << message.problem;
    ASSERT_EQ(message.subscriptions.size(), 2u);
    EXPECT_EQ(message.subscriptions[0].id, 0u);
    EXPECT_EQ(message.subscriptions[0].channelId, 3u);
    EXPECT_EQ(message.subscriptions[1].id, 4294967295u);
    EXPECT_EQ(message.subscriptions[1].channelId, 5u);
}

TEST(FoxgloveClientMessage, UnsubscribeListsTheSubscriptionIds)
{
    const FoxgloveClientMessage message = parseFoxgloveClientMessage(R"({"op":"unsubscribe","subscriptionIds":[0,7]})");
    ASSERT_EQ(message.kind, Kind::Unsubscribe) << message.problem;
    EXPECT_EQ(message.subscriptionIds, (std::vector<std::uint32_t>{0, 7}));
}

TEST(FoxgloveClientMessage, AnOperationNeedingACapabilityIsUnsupportedAndNamesIt)
{
    const FoxgloveClientMessage message =
        parseFoxgloveClientMessage(R"({"op":"getParameters","parameterNames":[],"id":"a"})");
    EXPECT_EQ(message.kind, Kind::Unsupported);
    EXPECT_EQ(message.op, "getParameters");
    EXPECT_EQ(foxgloveCapabilityOf("getParameters"), "parameters");
    EXPECT_EQ(foxgloveCapabilityOf("advertise"), "clientPublish");
    EXPECT_EQ(foxgloveCapabilityOf("fetchAsset"), "assets");
    EXPECT_TRUE(foxgloveCapabilityOf("subscribe").empty());
}

TEST(FoxgloveClientMessage, AnOpTheProtocolDoesNotHaveIsUnknown)
{
    const FoxgloveClientMessage message = parseFoxgloveClientMessage(R"({"op":"launchRocket"})");
    EXPECT_EQ(message.kind, Kind::Unknown);
    EXPECT_EQ(message.op, "launchRocket");
}

TEST(FoxgloveClientMessage, MalformedMessagesSayWhatIsWrong)
{
    const struct {
        const char *text;
        const char *problemHas;
    } cases[] = {
        {"", "not JSON"},
        {"{\"op\":", "not JSON"},
        {"[1,2]", "JSON object"},
        {"{\"op\":3}", "string \"op\""},
        {"{\"subscriptions\":[]}", "string \"op\""},
        {"{\"op\":\"subscribe\",\"op\":\"unsubscribe\"}", "twice"},
        {"{\"op\":\"subscribe\"}", "\"subscriptions\" must be an array"},
        {"{\"op\":\"subscribe\",\"subscriptions\":{}}", "must be an array"},
        {"{\"op\":\"subscribe\",\"subscriptions\":[3]}", "must be an object"},
        {"{\"op\":\"subscribe\",\"subscriptions\":[{\"id\":-1,\"channelId\":1}]}", "whole numbers"},
        {"{\"op\":\"subscribe\",\"subscriptions\":[{\"id\":1.5,\"channelId\":1}]}", "whole numbers"},
        {"{\"op\":\"subscribe\",\"subscriptions\":[{\"id\":4294967296,\"channelId\":1}]}", "whole numbers"},
        {"{\"op\":\"subscribe\",\"subscriptions\":[{\"id\":1}]}", "whole numbers"},
        {"{\"op\":\"unsubscribe\",\"subscriptionIds\":[\"1\"]}", "whole numbers"},
        {"{\"op\":\"unsubscribe\"}", "must be an array"},
    };
    for (const auto &c : cases) {
        const FoxgloveClientMessage message = parseFoxgloveClientMessage(c.text);
        EXPECT_EQ(message.kind, Kind::Malformed) << c.text;
        EXPECT_NE(message.problem.find(c.problemHas), std::string::npos) << c.text << ": " << message.problem;
    }
}

TEST(FoxgloveClientMessage, TooManySubscriptionsOrTooLongAMessageIsRefused)
{
    std::string many = R"({"op":"unsubscribe","subscriptionIds":[)";
    for (std::size_t n = 0; n <= kMaxFoxgloveSubscriptionsPerClient; ++n)
        many += (n ? ",1" : "1");
    many += "]}";
    EXPECT_EQ(parseFoxgloveClientMessage(many).kind, Kind::Malformed);

    const std::string huge = R"({"op":"x","pad":")" + std::string(kMaxFoxgloveClientMessageBytes, 'a') + "\"}";
    const FoxgloveClientMessage message = parseFoxgloveClientMessage(huge);
    EXPECT_EQ(message.kind, Kind::Malformed);
    EXPECT_NE(message.problem.find("at most"), std::string::npos);
}

TEST(FoxgloveClientMessage, DeepNestingIsRefusedNotRecursed)
{
    const std::string deep = "{\"op\":\"subscribe\",\"x\":" + std::string(1000, '[') + std::string(1000, ']') + "}";
    const FoxgloveClientMessage message = parseFoxgloveClientMessage(deep);
    EXPECT_EQ(message.kind, Kind::Malformed);
    EXPECT_NE(message.problem.find("nested deeper"), std::string::npos) << message.problem;
}
