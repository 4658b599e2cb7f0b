// `reloki bridge --simulate` as Foxglove sees it: the reference client
// (@foxglove/ws-protocol's FoxgloveClient, tests/mcap/foxglove_live.mjs)
// subscribes to every advertised channel, receives messages on each and
// validates every well-known-schema message against @foxglove/schemas;
// another client leaves mid-stream. Waits are for events, never durations.
#include "RelokiRun.h"

#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QStandardPaths>
#include <QTcpServer>

#include <gtest/gtest.h>

using namespace reloki::test;

namespace {

const QString kMcapDir = QStringLiteral(RELOKI_MCAP_DIR);

/// A port free now (the bridge binds it next).
quint16 freePort()
{
    QTcpServer probe;
    EXPECT_TRUE(probe.listen(QHostAddress::LocalHost, 0));
    return probe.serverPort();
}

/// node SCRIPT ARGS...: its last stdout line as JSON.
QJsonObject runNode(const QStringList &arguments)
{
    const QString node = QStandardPaths::findExecutable(QStringLiteral("node"));
    EXPECT_FALSE(node.isEmpty()) << "node (Node.js) is not installed: run scripts/bootstrap";
    if (!QFile::exists(kMcapDir + QStringLiteral("/node_modules/@foxglove/ws-protocol/package.json")))
        ADD_FAILURE() << "@foxglove/ws-protocol is missing: run scripts/bootstrap (npm ci --prefix tests/mcap)";
    QProcess process;
    process.setProcessChannelMode(QProcess::ForwardedErrorChannel);
    process.start(node, QStringList{kMcapDir + QStringLiteral("/foxglove_live.mjs")} + arguments);
    EXPECT_TRUE(process.waitForFinished(180000)) << "node foxglove_live.mjs did not finish";
    const QList<QByteArray> lines = process.readAllStandardOutput().trimmed().split('\n');
    return QJsonDocument::fromJson(lines.last()).object();
}

} // namespace

TEST(BridgeCli, FoxgloveClientsGetEveryChannelInTheWellKnownSchemasAndOneMayLeaveMidStream)
{
    const quint16 port = freePort();
    QProcess bridge;
    bridge.start(QStringLiteral(RELOKI_CLI),
                 {QStringLiteral("bridge"), QStringLiteral("--simulate"), QStringLiteral("--duration"),
                  QStringLiteral("20"), QStringLiteral("--foxglove"), QStringLiteral("127.0.0.1:%1").arg(port)});
    ASSERT_TRUE(bridge.waitForStarted(30000));
    QByteArray out;
    while (!out.contains("serving Foxglove on ws://127.0.0.1:") && bridge.waitForReadyRead(60000))
        out += bridge.readAllStandardOutput();
    ASSERT_TRUE(out.contains("serving Foxglove")) << out.toStdString() << bridge.readAllStandardError().toStdString();

    const QString url = QStringLiteral("ws://127.0.0.1:%1").arg(port);
    const QJsonObject leaving = runNode({url, QStringLiteral("--leave-after"), QStringLiteral("20")});
    EXPECT_TRUE(leaving.value(QStringLiteral("left")).toBool()) << QJsonDocument(leaving).toJson().toStdString();
    const QJsonObject seen = runNode({url});

    ASSERT_TRUE(bridge.waitForFinished(120000));
    out += bridge.readAllStandardOutput();
    EXPECT_EQ(bridge.exitCode(), 0) << bridge.readAllStandardError().toStdString();
    EXPECT_TRUE(out.contains("served ")) << out.toStdString();

    EXPECT_EQ(seen.value(QStringLiteral("server_info")).toObject().value(QStringLiteral("name")).toString().left(14),
              QStringLiteral("ReLoki Station"));
    const QJsonObject topics = seen.value(QStringLiteral("topics")).toObject();
    ASSERT_FALSE(topics.isEmpty()) << QJsonDocument(seen).toJson().toStdString();
    int wellKnown = 0;
    for (auto it = topics.begin(); it != topics.end(); ++it) {
        const QJsonObject topic = it.value().toObject();
        const std::string name = it.key().toStdString();
        EXPECT_GT(topic.value(QStringLiteral("count")).toInteger(), 0) << name << " sent nothing";
        EXPECT_EQ(topic.value(QStringLiteral("invalid")).toInteger(), 0)
            << name << ": " << topic.value(QStringLiteral("first_error")).toString().toStdString();
        EXPECT_EQ(topic.value(QStringLiteral("encoding")).toString(), QStringLiteral("json")) << name;
        EXPECT_EQ(topic.value(QStringLiteral("schema_encoding")).toString(), QStringLiteral("jsonschema")) << name;
        wellKnown += topic.value(QStringLiteral("well_known")).toBool() ? 1 : 0;
    }
    EXPECT_TRUE(topics.contains(QStringLiteral("/transforms")));
    EXPECT_TRUE(topics.contains(QStringLiteral("/board/1/scene")));
    EXPECT_GE(wellKnown, 3);
}

TEST(BridgeCli, BadAddressesAreUsageErrors)
{
    const CliRun noFoxglove = runReloki({QStringLiteral("bridge"), QStringLiteral("--simulate")});
    EXPECT_EQ(noFoxglove.exitCode, 2) << describe(noFoxglove);
    const CliRun badPort = runReloki(
        {QStringLiteral("bridge"), QStringLiteral("--simulate"), QStringLiteral("--foxglove"), QStringLiteral("0")});
    EXPECT_EQ(badPort.exitCode, 2) << describe(badPort);
}
