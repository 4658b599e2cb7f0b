// `reloki conform` against `reloki sim --pty`, through the real serial
// path: the clean simulator passes every requirement of docs/protocol.md,
// and each `--misbehave` fails the one requirement it breaks, by its id.
#include "ConfigFile.h"
#include "LastLineJson.h"
#include "RelokiRun.h"
#include "SimProcess.h"

#include <QJsonArray>
#include <QProcess>

#include <gtest/gtest.h>

#include <memory>
#include <set>

using namespace reloki;
using reloki::test::CliRun;
using reloki::test::describe;
using reloki::test::getConfig;
using reloki::test::lastLineJson;
using reloki::test::runReloki;
using reloki::test::SimProcess;

namespace {

constexpr int kRequirements = 22;

QStringList conformArguments(const QString &port, bool allowWrites)
{
    QStringList arguments{QStringLiteral("conform"),    QStringLiteral("--port"), port,
                          QStringLiteral("--duration"), QStringLiteral("3"),      QStringLiteral("--json")};
    if (allowWrites)
        arguments.append(QStringLiteral("--allow-writes"));
    return arguments;
}

/// The ids of the failed requirements in a `--json` summary.
std::set<std::string> failedIds(const QJsonObject &summary)
{
    std::set<std::string> failed;
    for (const QJsonValue &requirement : summary.value(QStringLiteral("requirements")).toArray()) {
        if (!requirement[QStringLiteral("ok")].toBool())
            failed.insert(requirement[QStringLiteral("id")].toString().toStdString());
    }
    return failed;
}

void expectEveryRequirementPasses(const CliRun &run)
{
    ASSERT_EQ(run.exitCode, 0) << describe(run);
    const QJsonObject summary = lastLineJson(run.out);
    EXPECT_EQ(summary.value(QStringLiteral("passed")).toInt(), kRequirements) << describe(run);
    EXPECT_EQ(summary.value(QStringLiteral("failed")).toInt(), 0);
    const QJsonArray requirements = summary.value(QStringLiteral("requirements")).toArray();
    ASSERT_EQ(requirements.size(), kRequirements);
    for (int i = 0; i < kRequirements; ++i) {
        const QString id = QStringLiteral("R%1").arg(i + 1);
        EXPECT_EQ(requirements[i][QStringLiteral("id")].toString(), id);
        EXPECT_FALSE(requirements[i][QStringLiteral("seen")].toString().isEmpty()) << id.toStdString();
        // One line per requirement before the summary.
        EXPECT_TRUE(run.out.contains(QLatin1Char('\n') + id + QStringLiteral(" pass ")) ||
                    run.out.startsWith(id + QStringLiteral(" pass ")))
            << id.toStdString();
    }
}

} // namespace

TEST(ConformCli, TheCleanSimulatorPassesEveryRequirementReadOnly)
{
    SimProcess sim({QStringLiteral("--duration"), QStringLiteral("60")});
    ASSERT_FALSE(sim.path().isEmpty()) << sim.firstLine().toStdString();
    expectEveryRequirementPasses(runReloki(conformArguments(sim.path(), false), 60000));
}

TEST(ConformCli, TheCleanSimulatorPassesWithWritesAndKeepsItsParameters)
{
    SimProcess sim({QStringLiteral("--duration"), QStringLiteral("90")});
    ASSERT_FALSE(sim.path().isEmpty()) << sim.firstLine().toStdString();
    // A live value that is not the default and not saved, on the parameter
    // the write checks set.
    const CliRun set = runReloki({QStringLiteral("config"), QStringLiteral("set"), QStringLiteral("--port"), sim.path(),
                                  QStringLiteral("twr.range_offset_m"), QStringLiteral("30")});
    ASSERT_EQ(set.exitCode, 0) << describe(set);
    const ConfigFile before = getConfig(sim.path());
    ASSERT_FALSE(before.parameters.empty());

    expectEveryRequirementPasses(runReloki(conformArguments(sim.path(), true), 90000));
    const ConfigFile after = getConfig(sim.path());
    EXPECT_EQ(after.parameters, before.parameters);
    EXPECT_EQ(after.boardId, before.boardId);
}

TEST(ConformCli, EachMisbehaviourFailsTheRequirementItBreaksAndNoOther)
{
    struct Case {
        const char *misbehaviour;
        const char *breaks;
        bool needsWrites;
    };
    const std::vector<Case> cases{
        {"wrong-crc-init", "R3", false},   {"seq-not-reset", "R5", true},         {"time-back", "R6", false},
        {"oversize-frame", "R2", false},   {"echo-before-ack", "R16", true},      {"accept-out-of-range", "R19", true},
        {"no-echo", "R15", true},          {"silent-on-malformed", "R17", false}, {"invalid-utf8", "R9", false},
        {"health-interval", "R12", false},
    };
    // All at once: each pair has a pseudo-terminal of its own.
    std::vector<std::unique_ptr<SimProcess>> sims;
    std::vector<std::unique_ptr<QProcess>> conforms;
    for (const Case &c : cases) {
        sims.push_back(std::make_unique<SimProcess>(QStringList{QStringLiteral("--duration"), QStringLiteral("90"),
                                                                QStringLiteral("--misbehave"),
                                                                QString::fromLatin1(c.misbehaviour)}));
        ASSERT_FALSE(sims.back()->path().isEmpty()) << c.misbehaviour;
        conforms.push_back(std::make_unique<QProcess>());
        conforms.back()->start(QStringLiteral(RELOKI_CLI), conformArguments(sims.back()->path(), c.needsWrites));
    }
    for (std::size_t i = 0; i < cases.size(); ++i) {
        QProcess &conform = *conforms[i];
        ASSERT_TRUE(conform.waitForFinished(90000)) << cases[i].misbehaviour;
        const QString out = QString::fromUtf8(conform.readAllStandardOutput());
        const QString err = QString::fromUtf8(conform.readAllStandardError());
        EXPECT_EQ(conform.exitCode(), 1) << cases[i].misbehaviour << "\n" << out.toStdString() << err.toStdString();
        const QJsonObject summary = lastLineJson(out);
        EXPECT_EQ(failedIds(summary), std::set<std::string>{cases[i].breaks}) << cases[i].misbehaviour << "\n"
                                                                              << out.toStdString() << err.toStdString();
        EXPECT_EQ(summary.value(QStringLiteral("failed")).toInt(), 1) << cases[i].misbehaviour;
        EXPECT_TRUE(out.contains(QString::fromLatin1(cases[i].breaks) + QStringLiteral(" FAIL ")))
            << cases[i].misbehaviour;
    }
}

TEST(ConformCli, UsageErrorsAndAPortThatCannotBeOpenedExitTwo)
{
    EXPECT_EQ(runReloki({QStringLiteral("conform")}).exitCode, 2);
    EXPECT_EQ(runReloki({QStringLiteral("conform"), QStringLiteral("--port"), QStringLiteral("/dev/null"),
                         QStringLiteral("--duration"), QStringLiteral("soon")})
                  .exitCode,
              2);
    const CliRun missing =
        runReloki({QStringLiteral("conform"), QStringLiteral("--port"), QStringLiteral("/nonexistent/ttyRELOKI"),
                   QStringLiteral("--duration"), QStringLiteral("1")});
    EXPECT_EQ(missing.exitCode, 2) << describe(missing);
    EXPECT_TRUE(missing.err.contains(QStringLiteral("reloki conform:"))) << describe(missing);
}
