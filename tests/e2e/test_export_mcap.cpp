// `reloki export --mcap` checked with the reference MCAP reader: the real
// binary records the simulated boards, exports MCAP, and @mcap/core (Node,
// tests/mcap/read_mcap.mjs, installed by scripts/bootstrap) reads the file
// back indexed and streamed with CRCs; its counts must equal `reloki info
// --json` and its first messages the recording's rows. The Foxglove
// channels' messages are checked against @foxglove/schemas' JSON schemas
// (tests/mcap/foxglove_schemas.mjs, with ajv). A recording's swarm poses
// come out as the swarm's transforms and rows.
#include "Recorder.h"
#include "RelokiRun.h"
#include "SessionReader.h"

#include <QDir>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QStandardPaths>
#include <QTemporaryDir>

#include <gtest/gtest.h>

#include <cmath>
#include <map>

using reloki::test::CliRun;
using reloki::test::describe;
using reloki::test::runReloki;

namespace {

const QString kMcapDir = QStringLiteral(RELOKI_MCAP_DIR);

QJsonObject parseObject(const QString &text)
{
    QJsonParseError error;
    const QJsonDocument document = QJsonDocument::fromJson(text.toUtf8(), &error);
    EXPECT_EQ(error.error, QJsonParseError::NoError) << error.errorString().toStdString() << "\n" << text.toStdString();
    return document.object();
}

/// The reference reader's report on `mcapPath`; fails the test (never
/// skips) when Node.js or @mcap/core is missing.
QJsonObject readWithReferenceReader(const QString &mcapPath)
{
    const QString node = QStandardPaths::findExecutable(QStringLiteral("node"));
    if (node.isEmpty()) {
        ADD_FAILURE() << "node (Node.js) is not installed: run scripts/bootstrap, which installs the Debian packages "
                         "nodejs and npm and then @mcap/core into tests/mcap";
        return {};
    }
    for (const char *package : {"@mcap/core", "@foxglove/schemas", "ajv"}) {
        if (!QFileInfo::exists(kMcapDir +
                               QStringLiteral("/node_modules/%1/package.json").arg(QLatin1String(package)))) {
            ADD_FAILURE() << package << " is not installed in " << kMcapDir.toStdString()
                          << "/node_modules: run scripts/bootstrap (npm ci --prefix tests/mcap)";
            return {};
        }
    }
    QProcess process;
    process.setWorkingDirectory(kMcapDir);
    process.start(node, {kMcapDir + QStringLiteral("/read_mcap.mjs"), mcapPath});
    EXPECT_TRUE(process.waitForFinished(120000)) << "node read_mcap.mjs did not finish";
    const QString out = QString::fromUtf8(process.readAllStandardOutput());
    const QString err = QString::fromUtf8(process.readAllStandardError());
    EXPECT_EQ(process.exitCode(), 0) << "the reference reader refused the file:\n" << err.toStdString();
    return process.exitCode() == 0 ? parseObject(out) : QJsonObject{};
}

/// Sums the counts of the topics ending in `suffix` ("/estimates").
qint64 countOfTopics(const QJsonObject &topics, const QString &suffix)
{
    qint64 total = 0;
    for (auto it = topics.begin(); it != topics.end(); ++it) {
        if (it.key().endsWith(suffix))
            total += it.value().toObject().value(QStringLiteral("count")).toInteger();
    }
    return total;
}

class ExportMcap : public ::testing::Test {
protected:
    void SetUp() override
    {
        ASSERT_TRUE(m_dir.isValid());
        m_db = m_dir.filePath(QStringLiteral("session.db"));
        const CliRun record =
            runReloki({QStringLiteral("record"), QStringLiteral("--simulate"), QStringLiteral("--duration"),
                       QStringLiteral("3"), QStringLiteral("--output"), m_db},
                      90000);
        ASSERT_EQ(record.exitCode, 0) << describe(record);
    }

    QTemporaryDir m_dir;
    QString m_db;
};

} // namespace

TEST_F(ExportMcap, TheReferenceReaderFindsEveryRecordedRowOnItsTopic)
{
    const CliRun info = runReloki({QStringLiteral("info"), m_db, QStringLiteral("--json")});
    ASSERT_EQ(info.exitCode, 0) << describe(info);
    const QJsonObject summary = parseObject(info.out);
    const QJsonObject framesByType = summary.value(QStringLiteral("frames_by_type")).toObject();
    ASSERT_GT(summary.value(QStringLiteral("estimates")).toInteger(), 0) << info.out.toStdString();

    const QString mcap = m_dir.filePath(QStringLiteral("session.mcap"));
    const CliRun exported = runReloki({QStringLiteral("export"), m_db, QStringLiteral("--mcap"), mcap}, 120000);
    ASSERT_EQ(exported.exitCode, 0) << describe(exported);
    EXPECT_TRUE(exported.out.contains(QStringLiteral("exported "))) << exported.out.toStdString();
    EXPECT_FALSE(QFileInfo::exists(mcap + QStringLiteral(".partial")));

    const QJsonObject report = readWithReferenceReader(mcap);
    ASSERT_FALSE(report.isEmpty());
    const QJsonObject topics = report.value(QStringLiteral("topics")).toObject();

    EXPECT_EQ(countOfTopics(topics, QStringLiteral("/estimates")),
              summary.value(QStringLiteral("estimates")).toInteger());
    EXPECT_EQ(countOfTopics(topics, QStringLiteral("/measurements")),
              framesByType.value(QStringLiteral("rpp_report")).toInteger());
    EXPECT_EQ(countOfTopics(topics, QStringLiteral("/health")),
              framesByType.value(QStringLiteral("health")).toInteger());
    EXPECT_EQ(countOfTopics(topics, QStringLiteral("/info")),
              framesByType.value(QStringLiteral("board_info")).toInteger());
    EXPECT_GT(framesByType.value(QStringLiteral("health")).toInteger(), 0) << info.out.toStdString();

    const qint64 messages = report.value(QStringLiteral("messages")).toInteger();
    EXPECT_EQ(report.value(QStringLiteral("streamed_messages")).toInteger(), messages);
    EXPECT_EQ(report.value(QStringLiteral("statistics_messages")).toInteger(), messages);
    EXPECT_TRUE(report.value(QStringLiteral("stream_done")).toBool()) << "the streamed read did not reach the footer";
    EXPECT_TRUE(report.value(QStringLiteral("indexed_in_log_time_order")).toBool());

    // One topic of each kind per recorded board, every one JSON with a JSON schema.
    for (const QJsonValue &board : summary.value(QStringLiteral("boards")).toArray()) {
        for (const char *kind : {"estimates", "measurements", "health", "info"}) {
            const QString topic = QStringLiteral("/board/%1/%2").arg(board.toInteger()).arg(QLatin1String(kind));
            ASSERT_TRUE(topics.contains(topic)) << topic.toStdString() << " missing";
            const QJsonObject channel = topics.value(topic).toObject();
            EXPECT_EQ(channel.value(QStringLiteral("message_encoding")).toString(), QStringLiteral("json"));
            EXPECT_EQ(channel.value(QStringLiteral("schema_encoding")).toString(), QStringLiteral("jsonschema"));
            EXPECT_TRUE(channel.value(QStringLiteral("schema_parses")).toBool());
        }
    }
}

TEST_F(ExportMcap, FirstMessagesCarryTheRecordingsValues)
{
    const QString mcap = m_dir.filePath(QStringLiteral("session.mcap"));
    const CliRun exported = runReloki({QStringLiteral("export"), m_db, QStringLiteral("--mcap"), mcap}, 120000);
    ASSERT_EQ(exported.exitCode, 0) << describe(exported);
    const QJsonObject topics = readWithReferenceReader(mcap).value(QStringLiteral("topics")).toObject();
    ASSERT_FALSE(topics.isEmpty());

    auto reader = reloki::SessionReader::open(m_db);
    ASSERT_TRUE(reader) << reader.error();

    reloki::SessionEstimate firstEstimate;
    ASSERT_FALSE((*reader)->forEachEstimate([&](const reloki::SessionEstimate &row) {
        firstEstimate = row;
        return false;
    }));
    const QString estimateTopic = QStringLiteral("/board/%1/estimates").arg(firstEstimate.boardId);
    const QJsonObject estimate = topics.value(estimateTopic).toObject().value(QStringLiteral("first")).toObject();
    ASSERT_FALSE(estimate.isEmpty()) << estimateTopic.toStdString();
    EXPECT_EQ(estimate.value(QStringLiteral("host_time_us")).toInteger(), firstEstimate.hostUs);
    EXPECT_EQ(estimate.value(QStringLiteral("device_time_us")).toInteger(), firstEstimate.deviceUs);
    EXPECT_EQ(estimate.value(QStringLiteral("neighbour_id")).toInt(), firstEstimate.neighbourId);
    EXPECT_EQ(estimate.value(QStringLiteral("source")).toString().toStdString(), firstEstimate.source);
    EXPECT_EQ(estimate.value(QStringLiteral("mask")).toInt(), firstEstimate.mask);
    EXPECT_EQ(estimate.value(QStringLiteral("status")).toString().toStdString(), firstEstimate.status);
    const auto expectNumber = [&](const char *field, const std::optional<double> &value) {
        const QJsonValue json = estimate.value(QLatin1String(field));
        if (value)
            EXPECT_DOUBLE_EQ(json.toDouble(), *value) << field;
        else
            EXPECT_TRUE(json.isNull()) << field;
    };
    expectNumber("range_m", firstEstimate.rangeM);
    expectNumber("x_m", firstEstimate.xM);
    expectNumber("y_m", firstEstimate.yM);
    expectNumber("z_m", firstEstimate.zM);
    expectNumber("az_deg", firstEstimate.azDeg);
    expectNumber("el_deg", firstEstimate.elDeg);
    // log_time is the host time in nanoseconds.
    EXPECT_EQ(topics.value(estimateTopic).toObject().value(QStringLiteral("first_log_time_ns")).toString(),
              QString::number(firstEstimate.hostUs * 1000));

    reloki::SessionMeasurement firstMeasurement;
    ASSERT_FALSE((*reader)->forEachMeasurement([&](const reloki::SessionMeasurement &row) {
        firstMeasurement = row;
        return false;
    }));
    ASSERT_TRUE(firstMeasurement.boardId);
    const QJsonObject measurement =
        topics.value(QStringLiteral("/board/%1/measurements").arg(*firstMeasurement.boardId))
            .toObject()
            .value(QStringLiteral("first"))
            .toObject();
    EXPECT_EQ(measurement.value(QStringLiteral("host_time_us")).toInteger(), firstMeasurement.hostUs);
    const QJsonArray antennas = measurement.value(QStringLiteral("antennas")).toArray();
    ASSERT_EQ(antennas.size(), static_cast<qsizetype>(firstMeasurement.antennas.size()));
    for (qsizetype n = 0; n < antennas.size(); ++n) {
        const QJsonObject antenna = antennas.at(n).toObject();
        const reloki::SessionAntenna &recorded = firstMeasurement.antennas[static_cast<std::size_t>(n)];
        EXPECT_EQ(antenna.value(QStringLiteral("antenna")).toInt(), n + 1);
        EXPECT_EQ(antenna.value(QStringLiteral("i")).toInt(), recorded.i);
        EXPECT_EQ(antenna.value(QStringLiteral("q")).toInt(), recorded.q);
        EXPECT_EQ(antenna.value(QStringLiteral("first_path_index")).toInt(), recorded.firstPathIndex);
        if (recorded.rxPowerDbm) {
            EXPECT_DOUBLE_EQ(antenna.value(QStringLiteral("rx_power_dbm")).toDouble(), *recorded.rxPowerDbm);
        }
    }

    // Health and board info are decoded frames: the counters and the identity.
    for (auto it = topics.begin(); it != topics.end(); ++it) {
        const QJsonObject first = it.value().toObject().value(QStringLiteral("first")).toObject();
        if (it.key().endsWith(QStringLiteral("/health"))) {
            EXPECT_TRUE(first.contains(QStringLiteral("rpp_attempts"))) << it.key().toStdString();
        }
        if (it.key().endsWith(QStringLiteral("/info"))) {
            EXPECT_EQ(QStringLiteral("/board/%1/info").arg(first.value(QStringLiteral("board_id")).toInt()), it.key());
            EXPECT_EQ(first.value(QStringLiteral("antenna_positions_mm")).toArray().size(), 4);
        }
    }
}

TEST_F(ExportMcap, TheNeighboursReachFoxglovesThreeDPanelInTheWellKnownSchemas)
{
    const QString mcap = m_dir.filePath(QStringLiteral("session.mcap"));
    const CliRun exported = runReloki({QStringLiteral("export"), m_db, QStringLiteral("--mcap"), mcap}, 120000);
    ASSERT_EQ(exported.exitCode, 0) << describe(exported);
    const QJsonObject topics = readWithReferenceReader(mcap).value(QStringLiteral("topics")).toObject();
    ASSERT_FALSE(topics.isEmpty());

    // One scene message per station estimate with a position, per board.
    auto reader = reloki::SessionReader::open(m_db);
    ASSERT_TRUE(reader) << reader.error();
    std::map<int, qint64> positionsByBoard;
    ASSERT_FALSE((*reader)->forEachEstimate([&](const reloki::SessionEstimate &row) {
        if (row.source == "station" && row.xM && row.rangeM)
            ++positionsByBoard[row.boardId];
        return true;
    }));
    ASSERT_FALSE(positionsByBoard.empty());
    qint64 wellKnownMessages = 0;
    for (const auto &[boardId, positions] : positionsByBoard) {
        const QString topic = QStringLiteral("/board/%1/scene").arg(boardId);
        const QJsonObject scene = topics.value(topic).toObject();
        ASSERT_FALSE(scene.isEmpty()) << topic.toStdString() << " missing";
        EXPECT_EQ(scene.value(QStringLiteral("schema_name")).toString(), QStringLiteral("foxglove.SceneUpdate"));
        EXPECT_EQ(scene.value(QStringLiteral("count")).toInteger(), positions) << topic.toStdString();
        const QJsonObject entity = scene.value(QStringLiteral("first"))
                                       .toObject()
                                       .value(QStringLiteral("entities"))
                                       .toArray()
                                       .at(0)
                                       .toObject();
        EXPECT_EQ(entity.value(QStringLiteral("frame_id")).toString(), QStringLiteral("board_%1").arg(boardId));
        EXPECT_TRUE(entity.value(QStringLiteral("id")).toString().startsWith(QStringLiteral("neighbour_")));
    }
    const QJsonObject transforms = topics.value(QStringLiteral("/transforms")).toObject();
    EXPECT_EQ(transforms.value(QStringLiteral("schema_name")).toString(), QStringLiteral("foxglove.FrameTransforms"));
    EXPECT_GE(transforms.value(QStringLiteral("count")).toInteger(), static_cast<qint64>(positionsByBoard.size()));

    // Every message of every well-known channel is valid under the schema
    // @foxglove/schemas publishes and under the one the file holds.
    for (auto it = topics.begin(); it != topics.end(); ++it) {
        const QJsonObject topic = it.value().toObject();
        if (!topic.value(QStringLiteral("schema_name")).toString().startsWith(QStringLiteral("foxglove.")))
            continue;
        ASSERT_TRUE(topic.contains(QStringLiteral("invalid"))) << it.key().toStdString() << " was not checked";
        EXPECT_EQ(topic.value(QStringLiteral("invalid")).toInteger(), 0)
            << it.key().toStdString() << ": " << topic.value(QStringLiteral("first_error")).toString().toStdString();
        EXPECT_EQ(topic.value(QStringLiteral("message_encoding")).toString(), QStringLiteral("json"));
        EXPECT_EQ(topic.value(QStringLiteral("schema_encoding")).toString(), QStringLiteral("jsonschema"));
        wellKnownMessages += topic.value(QStringLiteral("count")).toInteger();
    }
    EXPECT_GT(wellKnownMessages, 0);
}

TEST(ExportMcapSwarm, TheSwarmsPosesAreItsTransformsInTheReferenceBoardsFrameAndItsRows)
{
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    const QString db = dir.filePath(QStringLiteral("swarm.db"));
    const auto pose = [](std::uint16_t boardId, double hostTimeS, reloki::SwarmStatus status) {
        reloki::SwarmPose p;
        p.hostTimeS = hostTimeS;
        p.boardId = boardId;
        p.referenceBoardId = 3;
        p.status = status;
        p.positionM = Eigen::Vector3d(2.5, 0.5 * boardId, 0.0);
        p.orientation = reloki::quaternionFromYawPitchRoll({90.0, 0.0, 0.0});
        p.sigmaPositionM = 0.25;
        if (status == reloki::SwarmStatus::Unplaced) {
            p.positionM = Eigen::Vector3d::Constant(std::nan(""));
            p.orientation = Eigen::Quaterniond(std::nan(""), std::nan(""), std::nan(""), std::nan(""));
            p.sigmaPositionM = std::nan("");
        }
        return p;
    };
    {
        reloki::Recorder recorder;
        ASSERT_EQ(recorder.start(db), std::nullopt);
        using reloki::SwarmStatus;
        recorder.recordSwarmPoses({pose(3, 1718000001.0, SwarmStatus::Ok), pose(1, 1718000001.0, SwarmStatus::Ok),
                                   pose(2, 1718000001.0, SwarmStatus::Unplaced)});
        recorder.recordSwarmPoses({pose(3, 1718000001.5, SwarmStatus::Ok), pose(1, 1718000001.5, SwarmStatus::Ok),
                                   pose(2, 1718000001.5, SwarmStatus::Ok)});
        ASSERT_TRUE(recorder.stop(QStringLiteral("duration")));
    }
    const QString mcap = dir.filePath(QStringLiteral("swarm.mcap"));
    const CliRun exported = runReloki({QStringLiteral("export"), db, QStringLiteral("--mcap"), mcap}, 120000);
    ASSERT_EQ(exported.exitCode, 0) << describe(exported);
    const QJsonObject topics = readWithReferenceReader(mcap).value(QStringLiteral("topics")).toObject();

    // One FrameTransforms per update, of the placed boards but the reference,
    // valid under @foxglove/schemas.
    const QJsonObject transforms = topics.value(QStringLiteral("/swarm/transforms")).toObject();
    ASSERT_FALSE(transforms.isEmpty()) << QJsonDocument(topics).toJson().toStdString();
    EXPECT_EQ(transforms.value(QStringLiteral("schema_name")).toString(), QStringLiteral("foxglove.FrameTransforms"));
    EXPECT_EQ(transforms.value(QStringLiteral("count")).toInteger(), 2);
    EXPECT_EQ(transforms.value(QStringLiteral("invalid")).toInteger(), 0)
        << transforms.value(QStringLiteral("first_error")).toString().toStdString();
    const QJsonArray first =
        transforms.value(QStringLiteral("first")).toObject().value(QStringLiteral("transforms")).toArray();
    ASSERT_EQ(first.size(), 1);
    const QJsonObject board1 = first.at(0).toObject();
    EXPECT_EQ(board1.value(QStringLiteral("parent_frame_id")).toString(), QStringLiteral("board_3"));
    EXPECT_EQ(board1.value(QStringLiteral("child_frame_id")).toString(), QStringLiteral("board_1"));
    const QJsonObject translation = board1.value(QStringLiteral("translation")).toObject();
    EXPECT_DOUBLE_EQ(translation.value(QStringLiteral("x")).toDouble(), 2.5);
    EXPECT_DOUBLE_EQ(translation.value(QStringLiteral("y")).toDouble(), 0.5);
    const QJsonObject rotation = board1.value(QStringLiteral("rotation")).toObject();
    EXPECT_NEAR(rotation.value(QStringLiteral("z")).toDouble(), std::sqrt(0.5), 1e-9);
    EXPECT_NEAR(rotation.value(QStringLiteral("w")).toDouble(), std::sqrt(0.5), 1e-9);

    // Every row, placed or not, in the station's own schema.
    const QJsonObject poses = topics.value(QStringLiteral("/swarm/poses")).toObject();
    EXPECT_EQ(poses.value(QStringLiteral("schema_name")).toString(), QStringLiteral("reloki.SwarmPose"));
    EXPECT_EQ(poses.value(QStringLiteral("count")).toInteger(), 6);
    const QJsonObject row = poses.value(QStringLiteral("first")).toObject();
    EXPECT_EQ(row.value(QStringLiteral("reference_board_id")).toInt(), 3);
    EXPECT_EQ(row.value(QStringLiteral("status")).toString(), QStringLiteral("ok"));
    EXPECT_DOUBLE_EQ(row.value(QStringLiteral("host_time_s")).toDouble(), 1718000001.0);
    for (const char *field : {"board_id", "x_m", "y_m", "z_m", "yaw_deg", "pitch_deg", "roll_deg", "sigma_pos_m"})
        EXPECT_TRUE(row.contains(QLatin1String(field))) << field;
}

TEST_F(ExportMcap, BadOutputsAreUsageErrorsAndLeaveNoFile)
{
    const CliRun toStdout = runReloki({QStringLiteral("export"), m_db, QStringLiteral("--mcap"), QStringLiteral("-")});
    EXPECT_EQ(toStdout.exitCode, 2) << describe(toStdout);
    EXPECT_TRUE(toStdout.err.contains(QStringLiteral("--mcap"))) << describe(toStdout);

    const QString missingFolder = m_dir.filePath(QStringLiteral("no/such/folder/out.mcap"));
    const CliRun unwritable = runReloki({QStringLiteral("export"), m_db, QStringLiteral("--mcap"), missingFolder});
    EXPECT_NE(unwritable.exitCode, 0) << describe(unwritable);
    EXPECT_TRUE(unwritable.err.contains(QStringLiteral("cannot create"))) << describe(unwritable);
    EXPECT_FALSE(QFileInfo::exists(missingFolder));

    const QString foreign = m_dir.filePath(QStringLiteral("foreign.db"));
    QFile file(foreign);
    ASSERT_TRUE(file.open(QIODevice::WriteOnly));
    file.write("not a recording at all, just some bytes\n");
    file.close();
    const QString out = m_dir.filePath(QStringLiteral("foreign.mcap"));
    const CliRun refused = runReloki({QStringLiteral("export"), foreign, QStringLiteral("--mcap"), out});
    EXPECT_NE(refused.exitCode, 0) << describe(refused);
    EXPECT_FALSE(QFileInfo::exists(out));
}
