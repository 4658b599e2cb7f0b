// `reloki config get|set|apply|diff` against `reloki sim --pty`, through
// the real serial path, as a user runs them.
#include "ConfigFile.h"
#include "RelokiRun.h"
#include "SimProcess.h"

#include <QFile>
#include <QTemporaryDir>

#include <gtest/gtest.h>

using namespace reloki;
using reloki::test::CliRun;
using reloki::test::describe;
using reloki::test::getConfig;
using reloki::test::realValue;
using reloki::test::runReloki;
using reloki::test::SimProcess;

namespace {

SimProcess startSim(int seed)
{
    return SimProcess(
        {QStringLiteral("--seed"), QString::number(seed), QStringLiteral("--duration"), QStringLiteral("120")});
}

} // namespace

TEST(ConfigCli, GetWritesAValidFile)
{
    SimProcess sim = startSim(11);
    ASSERT_FALSE(sim.path().isEmpty()) << sim.firstLine().toStdString();
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("board.json"));
    const CliRun run = runReloki({QStringLiteral("config"), QStringLiteral("get"), QStringLiteral("--port"), sim.path(),
                                  QStringLiteral("--output"), path});
    ASSERT_EQ(run.exitCode, 0) << describe(run);
    EXPECT_TRUE(run.out.contains(QStringLiteral("of board 3"))) << describe(run);

    const Result<ConfigFile> file = loadConfigFile(path.toStdString());
    ASSERT_TRUE(file) << file.error();
    EXPECT_EQ(file->boardId, 3);
    EXPECT_FALSE(file->firmware.empty());
    EXPECT_EQ(file->arrayKind, "rta");
    EXPECT_TRUE(file->array);
    EXPECT_TRUE(file->unknownParameters.empty());
    EXPECT_EQ(file->parameters.size(), ParameterSchema::board().size());
    EXPECT_EQ(realValue(*file, "pdoa.threshold_deg"), 165.0);
    // Against the board it came from, the file changes nothing.
    EXPECT_FALSE(diffConfig(file->parameters, *file).anyDifference());
}

TEST(ConfigCli, SetVerifiesEachValueAndAFollowingGetShowsIt)
{
    SimProcess sim = startSim(12);
    ASSERT_FALSE(sim.path().isEmpty()) << sim.firstLine().toStdString();
    // Display units: 150 deg, 5 cm.
    const CliRun run = runReloki({QStringLiteral("config"), QStringLiteral("set"), QStringLiteral("--port"), sim.path(),
                                  QStringLiteral("pdoa.threshold_deg"), QStringLiteral("150"),
                                  QStringLiteral("twr.range_offset_m"), QStringLiteral("5")});
    ASSERT_EQ(run.exitCode, 0) << describe(run);
    EXPECT_TRUE(run.out.contains(QStringLiteral("pdoa.threshold_deg = 150 deg: verified"))) << describe(run);
    EXPECT_TRUE(run.out.contains(QStringLiteral("twr.range_offset_m = 5 cm: verified"))) << describe(run);
    EXPECT_TRUE(run.out.contains(QStringLiteral("verified 2 of 2"))) << describe(run);

    const ConfigFile after = getConfig(sim.path());
    EXPECT_EQ(realValue(after, "pdoa.threshold_deg"), 150.0);
    EXPECT_DOUBLE_EQ(realValue(after, "twr.range_offset_m"), 0.05);
}

// A negative value is a value, not the options -5 -5, and options may
// still follow the pairs.
TEST(ConfigCli, SetTakesNegativeValues)
{
    SimProcess sim = startSim(17);
    ASSERT_FALSE(sim.path().isEmpty()) << sim.firstLine().toStdString();
    const CliRun run =
        runReloki({QStringLiteral("config"), QStringLiteral("set"), QStringLiteral("--port"), sim.path(),
                   QStringLiteral("pdoa.bias_21_deg"), QStringLiteral("-55"), QStringLiteral("twr.range_offset_m"),
                   QStringLiteral("-2.5"), QStringLiteral("--save")});
    ASSERT_EQ(run.exitCode, 0) << describe(run);
    EXPECT_TRUE(run.out.contains(QStringLiteral("pdoa.bias_21_deg = -55 deg: verified"))) << describe(run);
    EXPECT_TRUE(run.out.contains(QStringLiteral("twr.range_offset_m = -2.5 cm: verified"))) << describe(run);
    EXPECT_TRUE(run.out.contains(QStringLiteral("saved"))) << describe(run);

    const ConfigFile after = getConfig(sim.path());
    EXPECT_DOUBLE_EQ(realValue(after, "pdoa.bias_21_deg"), -55.0);
    EXPECT_DOUBLE_EQ(realValue(after, "twr.range_offset_m"), -0.025);
}

TEST(ConfigCli, AnInvalidSetExitsTwoNamesTheProblemAndWritesNothing)
{
    SimProcess sim = startSim(13);
    ASSERT_FALSE(sim.path().isEmpty()) << sim.firstLine().toStdString();
    struct Case {
        QStringList pairs;
        QStringList mentions;
    };
    const QString threshold = QStringLiteral("pdoa.threshold_deg");
    for (const Case &c : {
             Case{{threshold, QStringLiteral("200")},
                  {threshold, QStringLiteral("90..180 deg"), QStringLiteral("200")}},
             Case{{QStringLiteral("pdoa.no_such"), QStringLiteral("1")},
                  {QStringLiteral("unknown parameter 'pdoa.no_such'")}},
             Case{{threshold, QStringLiteral("steep")},
                  {threshold, QStringLiteral("steep"), QStringLiteral("90 deg to 180 deg")}},
             Case{{QStringLiteral("pdoa.sfd_correction"), QStringLiteral("7")},
                  {QStringLiteral("pdoa.sfd_correction"), QStringLiteral("'7'")}},
             Case{
                 {QStringLiteral("twr.range_offset_m"), QStringLiteral("500")},
                 {QStringLiteral("twr.range_offset_m"), QStringLiteral("-200 cm to 200 cm"), QStringLiteral("500 cm")}},
             Case{{QStringLiteral("board.schema_version"), QStringLiteral("1")}, {QStringLiteral("read-only")}},
             Case{{threshold, QStringLiteral("60")}, {threshold, QStringLiteral("90..180 deg"), QStringLiteral("60")}},
             // Cross-field: valid values one by one, a custom array in one plane together.
             Case{{QStringLiteral("array.kind"), QStringLiteral("custom"), QStringLiteral("array.a1_z_mm"),
                   QStringLiteral("0"), QStringLiteral("array.a2_z_mm"), QStringLiteral("0"),
                   QStringLiteral("array.a3_z_mm"), QStringLiteral("0"), QStringLiteral("array.a4_z_mm"),
                   QStringLiteral("0")},
                  {QStringLiteral("array.a1_x_mm .. array.a4_z_mm"), QStringLiteral("do not span 3D"),
                   QStringLiteral("one plane")}},
             Case{{QStringLiteral("array.kind"), QStringLiteral("custom"), QStringLiteral("array.a1_x_mm"),
                   QStringLiteral("10"), QStringLiteral("array.a1_y_mm"), QStringLiteral("0"),
                   QStringLiteral("array.a1_z_mm"), QStringLiteral("0"), QStringLiteral("array.a2_x_mm"),
                   QStringLiteral("10"), QStringLiteral("array.a2_y_mm"), QStringLiteral("0"),
                   QStringLiteral("array.a2_z_mm"), QStringLiteral("0")},
                  {QStringLiteral("antennas A1 and A2 coincide at (10.00, 0.00, 0.00) mm")}},
             // A valid value beside an invalid one is not written either.
             Case{{threshold, QStringLiteral("120"), QStringLiteral("rpp.packet_size_bytes"), QStringLiteral("121")},
                  {QStringLiteral("rpp.packet_size_bytes"), QStringLiteral("16..120 bytes"), QStringLiteral("121")}},
         }) {
        const CliRun run = runReloki(
            QStringList{QStringLiteral("config"), QStringLiteral("set"), QStringLiteral("--port"), sim.path()} +
            c.pairs);
        EXPECT_EQ(run.exitCode, 2) << describe(run);
        for (const QString &mention : c.mentions)
            EXPECT_TRUE(run.err.contains(mention)) << mention.toStdString() << "\n" << describe(run);
        EXPECT_TRUE(run.err.contains(QStringLiteral("nothing was written"))) << describe(run);
        EXPECT_FALSE(run.out.contains(QStringLiteral("verified"))) << describe(run);
    }
    const ConfigFile after = getConfig(sim.path());
    ParameterValues defaults;
    for (const ParameterSpec &spec : ParameterSchema::board().parameters())
        defaults[spec.name] = spec.defaultValue;
    defaults["board.node_id"] = std::int32_t{3}; // the simulator's board
    const ConfigDiff diff = diffConfig(defaults, after);
    EXPECT_EQ(diff.changed, 0u);
    EXPECT_EQ(diff.unchanged, ParameterSchema::board().size());
}

TEST(ConfigCli, DiffExitCodes)
{
    QTemporaryDir dir;
    ConfigFile a = makeConfigFile({{"pdoa.threshold_deg", 165.0}, {"rpp.timeout_ms", std::int32_t{50}}}, 3, "0.4.0");
    ConfigFile b = a;
    b.parameters["pdoa.threshold_deg"] = 150.0;
    const QString pathA = dir.filePath(QStringLiteral("a.json"));
    const QString pathB = dir.filePath(QStringLiteral("b.json"));
    const QString bad = dir.filePath(QStringLiteral("bad.json"));
    ASSERT_FALSE(saveConfigFile(a, pathA.toStdString()));
    ASSERT_FALSE(saveConfigFile(b, pathB.toStdString()));
    {
        const std::string text = formatConfigJson(a);
        QFile file(bad);
        ASSERT_TRUE(file.open(QIODevice::WriteOnly));
        file.write(text.data(), static_cast<qint64>(text.size() / 2)); // truncated
    }
    const QString config = QStringLiteral("config");
    const QString diff = QStringLiteral("diff");

    const CliRun same = runReloki({config, diff, pathA, pathA});
    EXPECT_EQ(same.exitCode, 0) << describe(same);
    EXPECT_TRUE(same.out.contains(QStringLiteral("0 changed"))) << describe(same);

    const CliRun differ = runReloki({config, diff, pathA, pathB});
    EXPECT_EQ(differ.exitCode, 1) << describe(differ);
    EXPECT_TRUE(differ.out.contains(QStringLiteral("changed    pdoa.threshold_deg: 165 deg -> 150 deg")))
        << describe(differ);
    EXPECT_FALSE(differ.out.contains(QStringLiteral("rpp.timeout_ms"))) << describe(differ);
    EXPECT_TRUE(differ.out.contains(QStringLiteral("1 changed, 1 unchanged"))) << describe(differ);

    const CliRun truncated = runReloki({config, diff, pathA, bad});
    EXPECT_EQ(truncated.exitCode, 2) << describe(truncated);
    EXPECT_TRUE(truncated.err.contains(QStringLiteral("truncated JSON"))) << describe(truncated);

    const CliRun missing = runReloki({config, diff, pathA, dir.filePath(QStringLiteral("none.json"))});
    EXPECT_EQ(missing.exitCode, 2) << describe(missing);
    EXPECT_EQ(runReloki({config, diff, pathA}).exitCode, 2);
}

TEST(ConfigCli, ApplyDryRunWritesNothingAndApplyWritesAndReports)
{
    SimProcess sim = startSim(14);
    ASSERT_FALSE(sim.path().isEmpty()) << sim.firstLine().toStdString();
    QTemporaryDir dir;
    ConfigFile wanted = getConfig(sim.path());
    wanted.parameters["pdoa.threshold_deg"] = 140.0;
    wanted.parameters["csma.backoff_max_ms"] = std::int32_t{20};
    wanted.unknownParameters["vendor.extra"] = "1";
    wanted.boardId = 7; // another board: a warning, not a refusal
    const QString path = dir.filePath(QStringLiteral("wanted.json"));
    ASSERT_FALSE(saveConfigFile(wanted, path.toStdString()));
    const QStringList apply{QStringLiteral("config"), QStringLiteral("apply"), QStringLiteral("--port"), sim.path(),
                            path};

    const CliRun dry = runReloki(apply + QStringList{QStringLiteral("--dry-run")});
    ASSERT_EQ(dry.exitCode, 0) << describe(dry);
    EXPECT_TRUE(dry.out.contains(QStringLiteral("changed    pdoa.threshold_deg: 165 deg -> 140 deg"))) << describe(dry);
    EXPECT_TRUE(dry.out.contains(QStringLiteral("changed    csma.backoff_max_ms: 12 ms -> 20 ms"))) << describe(dry);
    EXPECT_TRUE(dry.out.contains(QStringLiteral("unknown    vendor.extra"))) << describe(dry);
    EXPECT_TRUE(dry.out.contains(QStringLiteral("2 changed"))) << describe(dry);
    EXPECT_TRUE(dry.out.contains(QStringLiteral("1 unknown"))) << describe(dry);
    EXPECT_TRUE(dry.out.contains(QStringLiteral("dry run: nothing written"))) << describe(dry);
    EXPECT_TRUE(dry.err.contains(QStringLiteral("is for board 7; this is board 3"))) << describe(dry);
    EXPECT_EQ(realValue(getConfig(sim.path()), "pdoa.threshold_deg"), 165.0);

    const CliRun run = runReloki(apply);
    ASSERT_EQ(run.exitCode, 0) << describe(run);
    EXPECT_TRUE(run.out.contains(QStringLiteral("pdoa.threshold_deg = 140 deg: verified"))) << describe(run);
    EXPECT_TRUE(run.out.contains(QStringLiteral("csma.backoff_max_ms = 20 ms: verified"))) << describe(run);
    EXPECT_TRUE(run.out.contains(QStringLiteral("applied 2 of 2"))) << describe(run);
    EXPECT_FALSE(run.out.contains(QStringLiteral("vendor.extra ="))) << describe(run);

    const ConfigFile after = getConfig(sim.path());
    EXPECT_EQ(realValue(after, "pdoa.threshold_deg"), 140.0);
    EXPECT_EQ(std::get<std::int32_t>(after.parameters.at("csma.backoff_max_ms")), 20);

    // Applied once, the file changes nothing more.
    const CliRun again = runReloki(apply);
    EXPECT_EQ(again.exitCode, 0) << describe(again);
    EXPECT_TRUE(again.out.contains(QStringLiteral("nothing to write"))) << describe(again);
}

TEST(ConfigCli, AnAmbiguousArrayIsWrittenWithAWarningNamingThePairs)
{
    SimProcess sim = startSim(15);
    ASSERT_FALSE(sim.path().isEmpty()) << sim.firstLine().toStdString();
    const CliRun run = runReloki({QStringLiteral("config"), QStringLiteral("set"), QStringLiteral("--port"), sim.path(),
                                  QStringLiteral("array.kind"), QStringLiteral("orthogonal")});
    ASSERT_EQ(run.exitCode, 0) << describe(run);
    EXPECT_TRUE(
        run.err.contains(QStringLiteral("warning: pairs (2,1) (31.03 mm), (3,2) (31.03 mm) and (1,3) (31.03 mm) "
                                        "are longer than lambda/2 = 23.10 mm on channel 5")))
        << describe(run);
    EXPECT_FALSE(run.err.contains(QStringLiteral("(4,1)"))) << describe(run);
    EXPECT_TRUE(run.out.contains(QStringLiteral("array.kind = orthogonal: verified"))) << describe(run);
    EXPECT_TRUE(run.out.contains(QStringLiteral("verified 1 of 1"))) << describe(run);
    EXPECT_FALSE(run.out.contains(QStringLiteral("saved to flash"))) << describe(run);
}

TEST(ConfigCli, SaveStoresTheVerifiedValuesInFlash)
{
    SimProcess sim = startSim(16);
    ASSERT_FALSE(sim.path().isEmpty()) << sim.firstLine().toStdString();
    const CliRun set =
        runReloki({QStringLiteral("config"), QStringLiteral("set"), QStringLiteral("--port"), sim.path(),
                   QStringLiteral("--save"), QStringLiteral("pdoa.threshold_deg"), QStringLiteral("150")});
    ASSERT_EQ(set.exitCode, 0) << describe(set);
    EXPECT_TRUE(
        set.out.contains(QStringLiteral("pdoa.threshold_deg = 150 deg: verified\nverified 1 of 1\nsaved to flash")))
        << describe(set);

    // apply saves after its writes too.
    QTemporaryDir dir;
    ConfigFile wanted = getConfig(sim.path());
    wanted.parameters["rpp.timeout_ms"] = std::int32_t{80};
    const QString path = dir.filePath(QStringLiteral("wanted.json"));
    ASSERT_FALSE(saveConfigFile(wanted, path.toStdString()));
    const QStringList apply{QStringLiteral("config"), QStringLiteral("apply"), QStringLiteral("--port"), sim.path(),
                            path};
    const CliRun applied = runReloki(apply + QStringList{QStringLiteral("--save")});
    ASSERT_EQ(applied.exitCode, 0) << describe(applied);
    EXPECT_TRUE(applied.out.contains(QStringLiteral("applied 1 of 1\nsaved to flash"))) << describe(applied);
    // Nothing left to write: the save still happens, as asked.
    const CliRun again = runReloki(apply + QStringList{QStringLiteral("--save")});
    ASSERT_EQ(again.exitCode, 0) << describe(again);
    EXPECT_TRUE(again.out.contains(QStringLiteral("nothing to write\nsaved to flash"))) << describe(again);

    const CliRun both = runReloki(apply + QStringList{QStringLiteral("--save"), QStringLiteral("--dry-run")});
    EXPECT_EQ(both.exitCode, 2) << describe(both);
    EXPECT_TRUE(both.err.contains(QStringLiteral("--dry-run"))) << describe(both);
}

TEST(ConfigCli, ApplyRefusesAFileWhoseGeometryDoesNotSpan3DAndWritesNothing)
{
    SimProcess sim = startSim(17);
    ASSERT_FALSE(sim.path().isEmpty()) << sim.firstLine().toStdString();
    QTemporaryDir dir;
    ConfigFile flat = getConfig(sim.path());
    flat.parameters["array.kind"] = std::int32_t{2}; // custom
    for (std::size_t antenna = 0; antenna < 4; ++antenna)
        flat.parameters[antennaPositionParameterName(antenna, 2)] = 0.0;
    flat.parameters["pdoa.threshold_deg"] = 140.0;
    const QString path = dir.filePath(QStringLiteral("flat.json"));
    ASSERT_FALSE(saveConfigFile(flat, path.toStdString()));
    for (const QStringList &extra : {QStringList{}, QStringList{QStringLiteral("--dry-run")}}) {
        const CliRun run = runReloki(
            QStringList{QStringLiteral("config"), QStringLiteral("apply"), QStringLiteral("--port"), sim.path(), path} +
            extra);
        EXPECT_EQ(run.exitCode, 2) << describe(run);
        EXPECT_TRUE(run.out.contains(QStringLiteral("changed    array.kind: rta -> custom"))) << describe(run);
        EXPECT_TRUE(run.err.contains(QStringLiteral("do not span 3D"))) << describe(run);
        EXPECT_TRUE(run.err.contains(QStringLiteral("nothing was written"))) << describe(run);
        EXPECT_FALSE(run.out.contains(QStringLiteral("verified"))) << describe(run);
    }
    const ConfigFile after = getConfig(sim.path());
    EXPECT_EQ(std::get<std::int32_t>(after.parameters.at("array.kind")), 0);
    EXPECT_EQ(realValue(after, "pdoa.threshold_deg"), 165.0);
    EXPECT_NE(realValue(after, "array.a4_z_mm"), 0.0);
}
