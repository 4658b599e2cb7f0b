// FoxgloveAddress: `--foxglove [ADDR:]PORT`, loopback unless told, and the
// warning a non-loopback address gets.
#include "FoxgloveAddress.h"

#include <gtest/gtest.h>

using namespace reloki;

TEST(FoxgloveAddress, APortAloneIsLoopbackWithNoWarning)
{
    const Result<FoxgloveAddress> parsed = parseFoxgloveAddress(QStringLiteral("8765"));
    ASSERT_TRUE(parsed) << parsed.error();
    EXPECT_EQ(parsed->address, QHostAddress(QHostAddress::LocalHost));
    EXPECT_EQ(parsed->port, 8765);
    EXPECT_EQ(parsed->text(), QStringLiteral("127.0.0.1:8765"));
    EXPECT_TRUE(parsed->exposureWarning().isEmpty());
}

TEST(FoxgloveAddress, AnAddressIsTakenAndANonLoopbackOneWarned)
{
    const Result<FoxgloveAddress> any = parseFoxgloveAddress(QStringLiteral("0.0.0.0:9000"));
    ASSERT_TRUE(any) << any.error();
    EXPECT_EQ(any->port, 9000);
    EXPECT_TRUE(any->exposureWarning().contains(QStringLiteral("anyone on that network can read the stream")));
    const Result<FoxgloveAddress> v6 = parseFoxgloveAddress(QStringLiteral("[::1]:9001"));
    ASSERT_TRUE(v6) << v6.error();
    EXPECT_EQ(v6->text(), QStringLiteral("[::1]:9001"));
    EXPECT_TRUE(v6->exposureWarning().isEmpty());
    EXPECT_TRUE(parseFoxgloveAddress(QStringLiteral("localhost:1"))->exposureWarning().isEmpty());
}

TEST(FoxgloveAddress, BadPortsAndAddressesSayWhatIsWrong)
{
    const auto refusal = [](const char *text) {
        const Result<FoxgloveAddress> parsed = parseFoxgloveAddress(QString::fromLatin1(text));
        return parsed ? std::string("taken") : parsed.error();
    };
    for (const char *text : {"", "0", "65536", "x", "127.0.0.1:", "127.0.0.1:-1"})
        EXPECT_NE(refusal(text).find("port from 1 to 65535"), std::string::npos) << text;
    for (const char *text : {":8765", "example.org:8765", "1.2.3.4.5:8765"})
        EXPECT_NE(refusal(text).find("not an IP address"), std::string::npos) << text;
}
