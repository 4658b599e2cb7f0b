#include "ReferencePdoa.h"

#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QStringList>
#include <QTemporaryDir>

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

namespace {

struct CliRun {
    int exitCode = -1;
    std::string out;
    std::string err;
};

CliRun runReloki(const QStringList &arguments, const std::string &input = {})
{
    QProcess process;
    process.start(QStringLiteral(RELOKI_CLI), arguments);
    EXPECT_TRUE(process.waitForStarted(10000));
    process.write(input.data(), static_cast<qint64>(input.size()));
    process.closeWriteChannel();
    EXPECT_TRUE(process.waitForFinished(60000));
    CliRun run;
    run.exitCode = process.exitStatus() == QProcess::NormalExit ? process.exitCode() : -1;
    run.out = process.readAllStandardOutput().toStdString();
    run.err = process.readAllStandardError().toStdString();
    return run;
}

QString dataFile(const char *name) { return QStringLiteral(RELOKI_TEST_DATA_DIR "/") + QLatin1String(name); }

std::vector<std::string> splitLines(const std::string &text)
{
    std::vector<std::string> lines;
    std::istringstream stream(text);
    for (std::string line; std::getline(stream, line);)
        lines.push_back(line);
    return lines;
}

std::vector<std::string> splitFields(const std::string &line)
{
    std::vector<std::string> fields;
    std::size_t start = 0;
    while (true) {
        const std::size_t comma = line.find(',', start);
        fields.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
        if (comma == std::string::npos)
            return fields;
        start = comma + 1;
    }
}

const char kInputHeader[] = "range_m,phi1_deg,phi2_deg,phi3_deg,phi4_deg\n";
const char kOutputHeader[] = "x_m,y_m,z_m,ux,uy,uz,az_deg,el_deg,mask,status";

struct Case {
    QStringList arguments;
    reference::Config config;
};

// Random rows: half near-ideal phases for a random direction (so most have
// a bearing), half arbitrary phases (every mask and status shows up).
std::string randomInput(const reference::Config &config, int rows, std::uint64_t seed,
                        std::vector<std::pair<double, std::array<double, 4>>> &kept)
{
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> normal;
    std::uniform_real_distribution<double> anyPhase(-400.0, 400.0);
    std::uniform_real_distribution<double> range(0.2, 9.0);
    const double k = 2 * reference::kPi / reference::wavelength(config.channel);
    std::ostringstream text;
    text.precision(17);
    text << kInputHeader;
    for (int i = 0; i < rows; ++i) {
        std::array<double, 4> phi{};
        if (i % 2 == 0) {
            const Eigen::Vector3d u = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
            const double common = anyPhase(rng);
            for (int n = 0; n < 4; ++n)
                phi[n] = k * config.positions[n].dot(u) * 180.0 / reference::kPi + common + 2.0 * normal(rng);
        } else {
            for (double &p : phi)
                p = anyPhase(rng);
        }
        const double r = range(rng);
        kept.emplace_back(r, phi);
        text << r << ',' << phi[0] << ',' << phi[1] << ',' << phi[2] << ',' << phi[3] << '\n';
    }
    return text.str();
}

void expectAgreesWithReference(const Case &c, std::uint64_t seed)
{
    std::vector<std::pair<double, std::array<double, 4>>> rows;
    const std::string input = randomInput(c.config, 400, seed, rows);
    const CliRun run = runReloki(QStringList{QStringLiteral("estimate")} + c.arguments, input);
    ASSERT_EQ(run.exitCode, 0) << run.err;
    const auto lines = splitLines(run.out);
    ASSERT_EQ(lines.size(), rows.size() + 1);
    ASSERT_EQ(lines[0], kOutputHeader);
    int withBearing = 0;
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const auto fields = splitFields(lines[i + 1]);
        ASSERT_EQ(fields.size(), 10u) << lines[i + 1];
        const reference::Estimate expected = reference::estimate(c.config, rows[i].second);
        ASSERT_EQ(fields[8], expected.mask) << "row " << i;
        ASSERT_EQ(fields[9], expected.status) << "row " << i;
        if (expected.status != "ok") {
            for (int f = 0; f < 8; ++f)
                EXPECT_TRUE(fields[f].empty());
            continue;
        }
        ++withBearing;
        const Eigen::Vector3d q = rows[i].first * expected.u;
        const double az = std::atan2(expected.u.y(), expected.u.x()) * 180.0 / reference::kPi;
        const double el = std::asin(expected.u.z()) * 180.0 / reference::kPi;
        const double values[8] = {q.x(), q.y(), q.z(), expected.u.x(), expected.u.y(), expected.u.z(), az, el};
        for (int f = 0; f < 8; ++f)
            EXPECT_NEAR(std::stod(fields[f]), values[f], f < 6 ? 1e-9 : 1e-7) << "row " << i << " field " << f;
    }
    EXPECT_GT(withBearing, 50);
}

reference::Config config(reference::Positions positions, int channel = 5)
{
    reference::Config c;
    c.positions = positions;
    c.channel = channel;
    return c;
}

} // namespace

TEST(EstimateCli, DefaultsAreRtaChannel5Spacing095Exact165)
{
    expectAgreesWithReference({{}, config(reference::rta(0.95 * reference::wavelength(5) / 2))}, 1);
}

TEST(EstimateCli, AgreesWithTheReferenceAcrossOptions)
{
    const double l5 = reference::wavelength(5);
    const double l9 = reference::wavelength(9);
    std::vector<Case> cases;
    cases.push_back(
        {{QStringLiteral("--array"), QStringLiteral("orthogonal")}, config(reference::orthogonal(0.95 * l5 / 2))});
    cases.push_back({{QStringLiteral("--channel"), QStringLiteral("9")}, config(reference::rta(0.95 * l9 / 2), 9)});
    cases.push_back({{QStringLiteral("--array"), QStringLiteral("orthogonal"), QStringLiteral("--channel"),
                      QStringLiteral("9"), QStringLiteral("--spacing"), QStringLiteral("0.7")},
                     config(reference::orthogonal(0.7 * l9 / 2), 9)});
    cases.push_back({{QStringLiteral("--spacing"), QStringLiteral("0.5")}, config(reference::rta(0.5 * l5 / 2))});
    {
        Case paper{{QStringLiteral("--method"), QStringLiteral("paper")}, config(reference::rta(0.95 * l5 / 2))};
        paper.config.paper = true;
        cases.push_back(paper);
    }
    {
        Case threshold{{QStringLiteral("--threshold-deg"), QStringLiteral("120")},
                       config(reference::rta(0.95 * l5 / 2))};
        threshold.config.thresholdDeg = 120;
        cases.push_back(threshold);
    }
    {
        Case biased{{QStringLiteral("--bias-deg"), QStringLiteral("10,-20,30.5,-40,5,0"),
                     QStringLiteral("--threshold-deg"), QStringLiteral("180"), QStringLiteral("--method"),
                     QStringLiteral("paper")},
                    config(reference::rta(0.95 * l5 / 2))};
        biased.config.biasDeg = {10, -20, 30.5, -40, 5, 0};
        biased.config.thresholdDeg = 180;
        biased.config.paper = true;
        cases.push_back(biased);
    }
    cases.push_back(
        {{QStringLiteral("--array"), dataFile("array_custom.json")},
         config({{{0.011, 0.0, -0.002}, {-0.004, 0.009, 0.0}, {-0.006, -0.008, 0.001}, {0.001, 0.0, 0.012}}})});
    std::uint64_t seed = 100;
    for (const Case &c : cases) {
        SCOPED_TRACE(c.arguments.join(QLatin1Char(' ')).toStdString());
        expectAgreesWithReference(c, seed++);
    }
}

// docs/cli.md: --array takes a board config file (`reloki config get`),
// whose "array" holds the antenna positions.
TEST(EstimateCli, TakesTheArrayOfABoardConfigFile)
{
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    const QString board = dir.filePath(QStringLiteral("board.json"));
    {
        std::ofstream file(board.toStdString());
        file << R"({"array": {"positions_m": [[0.011, 0.0, -0.002], [-0.004, 0.009, 0.0], [-0.006, -0.008, 0.001], )"
                R"([0.001, 0.0, 0.012]]}, "array_kind": "custom", "board_id": 3, "firmware": "0.4.0", )"
                R"("parameters": {"array.kind": "custom"}, "schema_version": 1})";
    }
    expectAgreesWithReference(
        {{QStringLiteral("--array"), board},
         config({{{0.011, 0.0, -0.002}, {-0.004, 0.009, 0.0}, {-0.006, -0.008, 0.001}, {0.001, 0.0, 0.012}}})},
        200);
}

TEST(EstimateCli, AByteOrderMarkBeforeTheHeaderIsAccepted)
{
    const CliRun run =
        runReloki({QStringLiteral("estimate")}, "\xEF\xBB\xBF" + std::string(kInputHeader) + "2,10,20,30,40\n");
    EXPECT_EQ(run.exitCode, 0) << run.err;
    EXPECT_EQ(splitLines(run.out).size(), 2u) << run.out;
}

TEST(EstimateCli, BadRowsAreReportedAndTheRestEstimated)
{
    const std::string input = std::string(kInputHeader) + "1,10,20,30,40\n"
                                                          "1,10,20\n"
                                                          "2,ten,20,30,40\n"
                                                          "3,nan,20,30,40\n"
                                                          "4,10,20,30,-inf\n"
                                                          "5,10,20,30,40\n";
    const CliRun run = runReloki({QStringLiteral("estimate")}, input);
    EXPECT_EQ(run.exitCode, 1);
    const auto lines = splitLines(run.out);
    ASSERT_EQ(lines.size(), 7u);
    EXPECT_NE(lines[1].find(",ok"), std::string::npos);
    for (int i = 2; i <= 5; ++i)
        EXPECT_EQ(lines[i], ",,,,,,,,,bad_input");
    EXPECT_EQ(lines[6].substr(lines[6].size() - 3), ",ok");
    for (const char *expected : {"line 3: bad_input: too few fields", "line 4: bad_input: phi1_deg is not a number",
                                 "line 5: bad_input: phi1_deg is NaN", "line 6: bad_input: phi4_deg is infinite"})
        EXPECT_NE(run.err.find(expected), std::string::npos) << expected << "\n" << run.err;
}

TEST(EstimateCli, InvalidOptionsExitTwoNamingTheProblem)
{
    struct Bad {
        QStringList arguments;
        const char *message;
    };
    const std::vector<Bad> cases{
        {{QStringLiteral("--channel"), QStringLiteral("7")}, "--channel must be 5 or 9"},
        {{QStringLiteral("--spacing"), QStringLiteral("0")}, "--spacing must be a positive number"},
        {{QStringLiteral("--spacing"), QStringLiteral("abc")}, "--spacing"},
        {{QStringLiteral("--method"), QStringLiteral("ml2")}, "--method must be exact, paper or ml"},
        {{QStringLiteral("--method"), QStringLiteral("ml"), QStringLiteral("--noise-deg"), QStringLiteral("0")},
         "--noise-deg"},
        {{QStringLiteral("--noise-deg"), QStringLiteral("x")}, "--noise-deg"},
        {{QStringLiteral("--threshold-deg"), QStringLiteral("200")}, "--threshold-deg"},
        {{QStringLiteral("--threshold-deg"), QStringLiteral("nan")}, "--threshold-deg"},
        {{QStringLiteral("--bias-deg"), QStringLiteral("1,2,3")}, "--bias-deg takes 6"},
        {{QStringLiteral("--bias-deg"), QStringLiteral("1,2,3,4,5,x")}, "--bias-deg value 6 (pair (4,3))"},
        {{QStringLiteral("--array"), QStringLiteral("tetra")}, "--array: cannot open tetra"},
        {{QStringLiteral("--array"), dataFile("array_coplanar.json")}, "do not span 3D"},
        {{QStringLiteral("--array"), dataFile("array_coincide.json")}, "antennas 1 and 3 coincide"},
        {{QStringLiteral("--array"), dataFile("array_truncated.json")}, "not valid JSON"},
        {{QStringLiteral("--array"), dataFile("array_three.json")}, "list of 4 positions"},
        {{QStringLiteral("--frobnicate")}, "Unknown option 'frobnicate'"},
        {{QStringLiteral("extra")}, "unexpected argument 'extra'"},
        {{QStringLiteral("--input"), QStringLiteral("/nonexistent/in.csv")}, "--input: cannot open"},
        {{QStringLiteral("--output"), QStringLiteral("/nonexistent/dir/out.csv")}, "--output: cannot create"},
    };
    for (const Bad &bad : cases) {
        const CliRun run = runReloki(QStringList{QStringLiteral("estimate")} + bad.arguments,
                                     std::string(kInputHeader) + "1,0,0,0,0\n");
        EXPECT_EQ(run.exitCode, 2) << bad.arguments.join(QLatin1Char(' ')).toStdString();
        EXPECT_NE(run.err.find(bad.message), std::string::npos)
            << bad.arguments.join(QLatin1Char(' ')).toStdString() << " -> " << run.err;
        EXPECT_TRUE(run.out.empty()) << run.out;
    }
}

TEST(EstimateCli, ReadsAndWritesFiles)
{
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    const QString in = dir.filePath(QStringLiteral("in.csv"));
    const QString out = dir.filePath(QStringLiteral("out.csv"));
    {
        std::ofstream file(in.toStdString());
        file << kInputHeader << "2,10,20,30,40\n";
    }
    const CliRun run =
        runReloki({QStringLiteral("estimate"), QStringLiteral("--input"), in, QStringLiteral("--output"), out});
    EXPECT_EQ(run.exitCode, 0) << run.err;
    EXPECT_TRUE(run.out.empty());
    std::ifstream result(out.toStdString());
    std::stringstream content;
    content << result.rdbuf();
    const auto lines = splitLines(content.str());
    ASSERT_EQ(lines.size(), 2u);
    EXPECT_EQ(lines[0], kOutputHeader);
}

TEST(EstimateCli, UnknownCommandAndHelp)
{
    EXPECT_EQ(runReloki({QStringLiteral("frobnicate")}).exitCode, 2);
    EXPECT_EQ(runReloki({}).exitCode, 2);
    const CliRun help = runReloki({QStringLiteral("estimate"), QStringLiteral("--help")});
    EXPECT_EQ(help.exitCode, 0);
    EXPECT_NE(help.out.find("--threshold-deg"), std::string::npos);
}

TEST(EstimateCli, MlMethodFindsNoiseFreeDirectionsWithEveryPairUsed)
{
    // Directions where the paper method masks rows or loses the bearing:
    // the orthogonal array near its axes.
    reference::Config config;
    config.positions = reference::orthogonal(0.95 * reference::wavelength(5) / 2);
    const double k = 2 * reference::kPi / reference::wavelength(5);
    const std::vector<Eigen::Vector3d> directions{Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0.1, 0.99).normalized(),
                                                  Eigen::Vector3d(-0.3, 0.9, 0.2).normalized(),
                                                  Eigen::Vector3d(0, 0, -1)};
    std::ostringstream input;
    input.precision(17);
    input << kInputHeader;
    for (const Eigen::Vector3d &u : directions) {
        input << "2";
        for (const Eigen::Vector3d &p : config.positions)
            input << ',' << (k * p.dot(u) + 0.4) * 180 / reference::kPi;
        input << '\n';
    }
    const CliRun run = runReloki({QStringLiteral("estimate"), QStringLiteral("--array"), QStringLiteral("orthogonal"),
                                  QStringLiteral("--method"), QStringLiteral("ml")},
                                 input.str());
    ASSERT_EQ(run.exitCode, 0) << run.err;
    const std::vector<std::string> lines = splitLines(run.out);
    ASSERT_EQ(lines.size(), directions.size() + 1);
    EXPECT_EQ(lines[0], kOutputHeader);
    for (std::size_t i = 0; i < directions.size(); ++i) {
        const std::vector<std::string> fields = splitFields(lines[i + 1]);
        ASSERT_EQ(fields.size(), 10u) << lines[i + 1];
        EXPECT_EQ(fields[8], "111111");
        EXPECT_EQ(fields[9], "ok");
        const Eigen::Vector3d u(std::stod(fields[3]), std::stod(fields[4]), std::stod(fields[5]));
        EXPECT_LT(std::acos(std::min(1.0, u.dot(directions[i]))) * 180 / reference::kPi, 0.01) << lines[i + 1];
        EXPECT_NEAR(std::stod(fields[2]), 2 * directions[i].z(), 1e-6);
    }
}

TEST(EstimateCli, MlMethodSaysAmbiguousWhereTwoDirectionsGiveTheSamePhases)
{
    // A wavelength per edge: u = (0.5, 0.866, 0) and its mirror in x give
    // phases 2 pi apart on antenna 1.
    // Antennas 1..3 a wavelength along x, y, z: Phi = 360 deg times u_x,
    // u_y, u_z, and 0 at antenna 4.
    std::ostringstream input;
    input.precision(17);
    input << kInputHeader << "1,180," << 360.0 * std::sqrt(0.75) << ",0,0\n";
    const CliRun run =
        runReloki({QStringLiteral("estimate"), QStringLiteral("--array"), QStringLiteral("orthogonal"),
                   QStringLiteral("--spacing"), QStringLiteral("2"), QStringLiteral("--method"), QStringLiteral("ml")},
                  input.str());
    ASSERT_EQ(run.exitCode, 0) << run.err;
    const std::vector<std::string> lines = splitLines(run.out);
    ASSERT_EQ(lines.size(), 2u);
    EXPECT_EQ(lines[1], ",,,,,,,,111111,ambiguous");
}

TEST(AccuracyCli, JsonOnTheLastLineHoldsEveryMethodsFigures)
{
    const CliRun run = runReloki({QStringLiteral("accuracy"), QStringLiteral("--array"), QStringLiteral("orthogonal"),
                                  QStringLiteral("--n"), QStringLiteral("300"), QStringLiteral("--seed"),
                                  QStringLiteral("4"), QStringLiteral("--json")});
    ASSERT_EQ(run.exitCode, 0) << run.err;
    const std::vector<std::string> lines = splitLines(run.out);
    ASSERT_GE(lines.size(), 2u);
    const QJsonDocument json = QJsonDocument::fromJson(QByteArray::fromStdString(lines.back()));
    ASSERT_TRUE(json.isObject()) << lines.back();
    for (const char *method : {"paper", "exact", "ml"}) {
        const QJsonObject figures = json.object().value(QLatin1String(method)).toObject();
        for (const char *key : {"median_deg", "p90_deg", "p99_deg", "no_bearing_rate", "crlb_median_deg"})
            EXPECT_TRUE(figures.value(QLatin1String(key)).isDouble()) << method << " " << key << "\n" << lines.back();
    }
    EXPECT_EQ(json.object().value(QStringLiteral("ml")).toObject().value(QStringLiteral("no_bearing_rate")).toDouble(),
              0.0);
    // The table names every method and the bound.
    for (const char *row : {"paper ", "exact ", "ml ", "crlb "})
        EXPECT_NE(run.out.find(row), std::string::npos) << run.out;
    // Same seed, same figures.
    const CliRun again = runReloki({QStringLiteral("accuracy"), QStringLiteral("--array"), QStringLiteral("orthogonal"),
                                    QStringLiteral("--n"), QStringLiteral("300"), QStringLiteral("--seed"),
                                    QStringLiteral("4"), QStringLiteral("--json")});
    EXPECT_EQ(again.out, run.out);
}

TEST(AccuracyCli, OneMethodAlone)
{
    const CliRun run = runReloki({QStringLiteral("accuracy"), QStringLiteral("--method"), QStringLiteral("ml"),
                                  QStringLiteral("--n"), QStringLiteral("100"), QStringLiteral("--json")});
    ASSERT_EQ(run.exitCode, 0) << run.err;
    const QJsonObject json = QJsonDocument::fromJson(QByteArray::fromStdString(splitLines(run.out).back())).object();
    EXPECT_EQ(json.keys(), QStringList{QStringLiteral("ml")});
}

TEST(AccuracyCli, BadOptionsExitTwoNamingTheProblem)
{
    struct Bad {
        QStringList arguments;
        const char *message;
    };
    const std::vector<Bad> cases{
        {{QStringLiteral("--array"), QStringLiteral("tetra")}, "--array must be rta or orthogonal"},
        {{QStringLiteral("--method"), QStringLiteral("best")}, "--method must be paper, exact, ml or all"},
        {{QStringLiteral("--noise-deg"), QStringLiteral("-1")}, "--noise-deg"},
        {{QStringLiteral("--noise-deg"), QStringLiteral("nan")}, "--noise-deg"},
        {{QStringLiteral("--n"), QStringLiteral("0")}, "--n must be a whole number"},
        {{QStringLiteral("--n"), QStringLiteral("1.5")}, "--n must be a whole number"},
        {{QStringLiteral("--seed"), QStringLiteral("-3")}, "--seed must be a whole number"},
        {{QStringLiteral("--frobnicate")}, "Unknown option 'frobnicate'"},
        {{QStringLiteral("extra")}, "unexpected argument 'extra'"},
    };
    for (const Bad &bad : cases) {
        const CliRun run = runReloki(QStringList{QStringLiteral("accuracy")} + bad.arguments);
        EXPECT_EQ(run.exitCode, 2) << bad.arguments.join(QLatin1Char(' ')).toStdString();
        EXPECT_NE(run.err.find(bad.message), std::string::npos)
            << bad.arguments.join(QLatin1Char(' ')).toStdString() << " -> " << run.err;
        EXPECT_TRUE(run.out.empty()) << run.out;
    }
}
