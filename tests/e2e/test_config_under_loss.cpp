// `reloki config apply` through a pseudo-terminal that loses 10 % of the
// frames both ways (`reloki sim --pty --drop-rate 0.1 --host-drop-rate
// 0.1`): every parameter the file changes ends reported verified or
// failed, and reading the board back shows none silently wrong.
#include "ConfigFile.h"
#include "ParameterSchema.h"
#include "RelokiRun.h"
#include "SimProcess.h"

#include <QTemporaryDir>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <ostream>
#include <string>

using namespace reloki;
using reloki::test::CliRun;
using reloki::test::describe;
using reloki::test::runReloki;
using reloki::test::SimProcess;

namespace {

/// Reads at most this often: a read of every parameter over the lossy
/// link may itself fail, which is reported, so it is asked again.
constexpr int kReadAttempts = 6;

/// What the file changes: values within the schema's limits that pass
/// the cross-field checks, none of them on the array.
const std::map<std::string, ParameterValue> &changes()
{
    static const std::map<std::string, ParameterValue> values{
        {"pdoa.threshold_deg", 150.0},
        {"pdoa.bias_21_deg", 1.5},
        {"pdoa.bias_32_deg", -2.25},
        {"pdoa.bias_13_deg", 3.0},
        {"pdoa.bias_41_deg", -4.5},
        {"pdoa.bias_42_deg", 5.75},
        {"pdoa.bias_43_deg", -6.0},
        {"twr.antenna_delay", std::int32_t{16400}},
        {"twr.range_offset_m", 0.05},
        {"rpp.packet_size_bytes", std::int32_t{100}},
        {"board.health_interval_ms", std::int32_t{2000}},
        {"csma.backoff_min_ms", std::int32_t{3}},
        {"csma.backoff_max_ms", std::int32_t{15}},
        {"filter.lowpass_alpha", 0.5},
        {"report.cir_snapshots", false},
    };
    return values;
}

bool sameValue(const ParameterValue &a, const ParameterValue &b)
{
    if (a.index() != b.index())
        return false;
    if (const auto *x = std::get_if<double>(&a))
        return std::abs(*x - std::get<double>(b)) <= 1e-6 * std::max(1.0, std::abs(*x));
    return a == b;
}

std::string valueText(const ParameterValue &value)
{
    return std::visit([](const auto &v) { return std::to_string(v); }, value);
}

/// `reloki config get` until it reads every parameter (each failure is
/// reported by the command and counted here).
std::optional<ConfigFile> readBoard(const QString &port, const QString &path, int &failedReads)
{
    for (int attempt = 0; attempt < kReadAttempts; ++attempt) {
        const CliRun run = runReloki({QStringLiteral("config"), QStringLiteral("get"), QStringLiteral("--port"), port,
                                      QStringLiteral("--output"), path},
                                     60000);
        if (run.exitCode == 0) {
            Result<ConfigFile> file = loadConfigFile(path.toStdString());
            EXPECT_TRUE(file) << (file ? std::string() : file.error());
            return file ? std::optional<ConfigFile>(std::move(file).value()) : std::nullopt;
        }
        // A failed read says why and exits 1; it never writes a file.
        EXPECT_EQ(run.exitCode, 1) << describe(run);
        EXPECT_TRUE(run.err.contains(QStringLiteral("reloki config get: "))) << describe(run);
        std::printf("get read nothing, and said: %s", qPrintable(run.err));
        ++failedReads;
    }
    return std::nullopt;
}

/// What the apply's report says of one parameter.
enum class Outcome { Absent, Verified, Failed, Twice };

Outcome outcomeOf(const QString &report, const std::string &name)
{
    Outcome outcome = Outcome::Absent;
    const QString prefix = QString::fromStdString(name) + QStringLiteral(" = ");
    for (const QString &line : report.split(QLatin1Char('\n'))) {
        if (!line.startsWith(prefix))
            continue;
        const Outcome here = line.contains(QStringLiteral(": verified"))   ? Outcome::Verified
                             : line.contains(QStringLiteral(": FAILED: ")) ? Outcome::Failed
                                                                           : Outcome::Absent;
        if (here == Outcome::Absent)
            continue;
        outcome = outcome == Outcome::Absent ? here : Outcome::Twice;
    }
    return outcome;
}

/// One run: the simulation's seed and the share of frames lost each way.
struct LossCase {
    int seed;
    double loss;
};

/// How a run is named in the test's output.
void PrintTo(const LossCase &run, std::ostream *out)
{
    *out << "seed " << run.seed << ", " << run.loss * 100.0 << " % loss each way";
}

class ConfigUnderLoss : public testing::TestWithParam<LossCase> {};

} // namespace

TEST_P(ConfigUnderLoss, EveryParameterEndsVerifiedOrReportedFailedAndNoneSilentlyWrong)
{
    const auto [seed, loss] = GetParam();
    SimProcess sim({QStringLiteral("--seed"), QString::number(seed), QStringLiteral("--drop-rate"),
                    QString::number(loss), QStringLiteral("--host-drop-rate"), QString::number(loss),
                    QStringLiteral("--duration"), QStringLiteral("900")});
    ASSERT_FALSE(sim.path().isEmpty()) << sim.firstLine().toStdString();
    QTemporaryDir dir;
    int failedReads = 0;
    const std::optional<ConfigFile> before =
        readBoard(sim.path(), dir.filePath(QStringLiteral("before.json")), failedReads);
    ASSERT_TRUE(before) << "no complete read of the board in " << kReadAttempts << " attempts";

    ConfigFile target = *before;
    for (const auto &[name, value] : changes()) {
        ASSERT_TRUE(target.parameters.count(name)) << name;
        ASSERT_FALSE(sameValue(target.parameters.at(name), value)) << name << " already holds the new value";
        target.parameters[name] = value;
    }
    const QString file = dir.filePath(QStringLiteral("target.json"));
    ASSERT_FALSE(saveConfigFile(target, file.toStdString()));

    // The apply reads the board first; a read that fails writes nothing
    // and says so, and is run again.
    CliRun run;
    int failedApplyReads = 0;
    for (int attempt = 0; attempt < kReadAttempts; ++attempt) {
        run = runReloki({QStringLiteral("config"), QStringLiteral("apply"), QStringLiteral("--port"), sim.path(), file},
                        180000);
        if (run.out.contains(QStringLiteral("changed    ")))
            break;
        EXPECT_EQ(run.exitCode, 1) << describe(run);
        EXPECT_FALSE(run.out.contains(QStringLiteral("verified"))) << describe(run);
        std::printf("apply read nothing, and said: %s", qPrintable(run.err));
        ++failedApplyReads;
    }
    ASSERT_TRUE(run.out.contains(QStringLiteral("changed    "))) << describe(run);

    std::vector<std::string> verified;
    std::vector<std::string> failed;
    for (const auto &[name, value] : changes()) {
        const Outcome outcome = outcomeOf(run.out, name);
        ASSERT_TRUE(outcome == Outcome::Verified || outcome == Outcome::Failed)
            << name << " is not reported exactly once as verified or failed\n"
            << describe(run);
        (outcome == Outcome::Verified ? verified : failed).push_back(name);
    }
    const QString applied = QStringLiteral("applied %1 of %2").arg(verified.size()).arg(changes().size());
    EXPECT_TRUE(run.out.contains(applied)) << describe(run);
    // docs/cli.md: exit 0 when every change was verified, 1 otherwise,
    // and the summary names each parameter not applied.
    EXPECT_EQ(run.exitCode, failed.empty() ? 0 : 1) << describe(run);
    for (const std::string &name : failed)
        EXPECT_TRUE(run.out.contains(QStringLiteral("not applied: ")) && run.out.contains(QString::fromStdString(name)))
            << describe(run);

    const std::optional<ConfigFile> after =
        readBoard(sim.path(), dir.filePath(QStringLiteral("after.json")), failedReads);
    ASSERT_TRUE(after) << "no complete read of the board in " << kReadAttempts << " attempts";
    for (const std::string &name : verified) {
        EXPECT_TRUE(sameValue(after->parameters.at(name), changes().at(name)))
            << name << " was reported verified but the board holds " << valueText(after->parameters.at(name));
    }
    for (const std::string &name : failed) {
        const ParameterValue &held = after->parameters.at(name);
        EXPECT_TRUE(sameValue(held, before->parameters.at(name)) || sameValue(held, changes().at(name)))
            << name << " was reported failed and the board holds " << valueText(held)
            << ", neither the old value nor the new";
    }
    // Nothing outside the file's changes moved.
    for (const auto &[name, value] : before->parameters) {
        if (!changes().count(name)) {
            EXPECT_TRUE(sameValue(after->parameters.at(name), value)) << name << " changed without being asked";
        }
    }
    std::printf("seed %d, %.0f %% loss each way: %zu verified, %zu failed, %d failed reads of every parameter by get, "
                "%d by apply\n",
                seed, loss * 100.0, verified.size(), failed.size(), failedReads, failedApplyReads);
}

// Four seeds at the 10 % of issue #10, and one at 30 %, where some
// writes run out of retries, so that the failed path is walked too.
INSTANTIATE_TEST_SUITE_P(Runs, ConfigUnderLoss,
                         testing::Values(LossCase{1, 0.1}, LossCase{2, 0.1}, LossCase{3, 0.1}, LossCase{4, 0.1},
                                         LossCase{5, 0.3}),
                         [](const testing::TestParamInfo<LossCase> &run) {
                             return "Seed" + std::to_string(run.param.seed) + "Loss" +
                                    std::to_string(static_cast<int>(run.param.loss * 100)) + "Percent";
                         });
