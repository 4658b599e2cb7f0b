#include "Angles.h"
#include "ArrayGeometry.h"
#include "CorrectionTable.h"
#include "EstimateCsv.h"
#include "MeasurementModel.h"

#include <gtest/gtest.h>

#include <charconv>
#include <optional>
#include <sstream>

using namespace reloki;

namespace {

struct RunOutput {
    std::string out;
    std::string err;
    EstimateRunSummary summary;
};

RunOutput run(const std::string &input)
{
    const BearingEstimator estimator(*ArrayGeometry::rta(*Carrier::forChannel(5)), EstimatorConfig{});
    std::istringstream in(input);
    std::ostringstream out;
    std::ostringstream err;
    const EstimateRunSummary summary = runEstimateCsv(in, out, err, estimator);
    return {out.str(), err.str(), summary};
}

std::vector<std::string> lines(const std::string &text)
{
    std::vector<std::string> result;
    std::istringstream stream(text);
    for (std::string line; std::getline(stream, line);)
        result.push_back(line);
    return result;
}

std::vector<std::string> fields(const std::string &line)
{
    std::vector<std::string> result;
    std::size_t start = 0;
    while (true) {
        const std::size_t comma = line.find(',', start);
        result.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
        if (comma == std::string::npos)
            return result;
        start = comma + 1;
    }
}

const std::string kHeader = std::string{kEstimateInputHeader} + "\n";

/// An input row of a range and phases of arrival, exactly (17 digits).
std::string rowOf(double rangeM, const std::array<double, kAntennaCount> &phi)
{
    std::ostringstream row;
    row.precision(17);
    row << rangeM << ',' << radToDeg(phi[0]) << ',' << radToDeg(phi[1]) << ',' << radToDeg(phi[2]) << ','
        << radToDeg(phi[3]) << "\n";
    return row.str();
}

} // namespace

TEST(EstimateCsv, HeaderColumnsAreFoundByName)
{
    const auto columns = parseEstimateHeader("phi4_deg, phi3_deg,range_m,phi1_deg,phi2_deg,comment");
    ASSERT_TRUE(columns) << columns.error();
    EXPECT_EQ(columns->fieldCount, 6u);
    EXPECT_EQ(columns->range, 2u);
    EXPECT_EQ(columns->phi[0], 3u);
    EXPECT_EQ(columns->phi[3], 0u);
}

TEST(EstimateCsv, PowerColumnsGiveEachRowItsFirstPathGap)
{
    const std::string header = "range_m,phi1_deg,phi2_deg,phi3_deg,phi4_deg,a1_first_path_power_dbm,a1_rx_power_dbm,"
                               "a2_first_path_power_dbm,a2_rx_power_dbm,a3_first_path_power_dbm,a3_rx_power_dbm,"
                               "a4_first_path_power_dbm,a4_rx_power_dbm\n";
    std::vector<std::optional<double>> gaps;
    const RowEstimator recordGap = [&](const std::array<double, kAntennaCount> &, std::optional<double> gap) {
        gaps.push_back(gap);
        return BearingEstimate{};
    };
    std::istringstream in(header + "3,10,20,30,40,-84,-80,-83,-81,-85,-82,-82,-80\n" // gaps 4, 2, 3, 2
                                   "3,10,20,30,40,,-80,-83,-81,,,-82,-80\n"          // antennas 2 and 4 only
                                   "3,10,20,30,40,,,,,,,,\n"                         // no powers
                                   "3,10,20,30,40,-84,loud,-83,-81,-85,-82,-82,-80\n");
    std::ostringstream out;
    std::ostringstream err;
    const EstimateRunSummary summary = runEstimateCsv(in, out, err, recordGap);
    ASSERT_EQ(gaps.size(), 3u);
    ASSERT_TRUE(gaps[0] && gaps[1]);
    EXPECT_NEAR(*gaps[0], 2.75, 1e-12);
    EXPECT_NEAR(*gaps[1], 2.0, 1e-12);
    EXPECT_FALSE(gaps[2]);
    EXPECT_EQ(summary.badRows, 1u);
    EXPECT_NE(err.str().find("line 5: bad_input: a1_rx_power_dbm is not a number: 'loud'"), std::string::npos)
        << err.str();

    // Without the columns, no row has a gap.
    gaps.clear();
    std::istringstream plain("range_m,phi1_deg,phi2_deg,phi3_deg,phi4_deg\n3,10,20,30,40\n");
    runEstimateCsv(plain, out, err, recordGap);
    ASSERT_EQ(gaps.size(), 1u);
    EXPECT_FALSE(gaps[0]);
}

TEST(EstimateCsv, HeaderProblemsAreNamed)
{
    EXPECT_NE(parseEstimateHeader("range_m,phi1_deg,phi2_deg,phi3_deg").error().find("phi4_deg"), std::string::npos);
    EXPECT_NE(parseEstimateHeader("range_m,phi1_deg,phi2_deg,phi3_deg,phi4_deg,range_m").error().find("twice"),
              std::string::npos);
    EXPECT_FALSE(parseEstimateHeader("1,2,3,4,5"));
}

TEST(EstimateCsv, RowsAreReadStrictly)
{
    const EstimateColumns columns;
    const auto good = parseEstimateRow(" 2.5 ,+10,-20,1e1,0\r", columns);
    ASSERT_TRUE(good) << good.error();
    EXPECT_EQ(good->rangeM, 2.5);
    EXPECT_EQ(good->phiDeg[0], 10.0);
    EXPECT_EQ(good->phiDeg[2], 10.0);

    struct Case {
        const char *line;
        const char *reason;
    };
    for (const Case &c : {Case{"1,2,3,4", "too few fields"}, Case{"1,2,3,4,5,6", "too many fields"},
                          Case{"1,2,x,4,5", "phi2_deg is not a number"}, Case{"1,2,3,4,", "phi4_deg is empty"},
                          Case{"nan,2,3,4,5", "range_m is NaN"}, Case{"1,inf,3,4,5", "phi1_deg is infinite"},
                          Case{"1,-infinity,3,4,5", "infinite"}, Case{"1,2,3,4,1e999", "out of range"},
                          Case{"1,2,3,4,5x", "not a number"}, Case{"1,2,3,4,0x10", "not a number"}}) {
        const auto row = parseEstimateRow(c.line, columns);
        ASSERT_FALSE(row) << c.line;
        EXPECT_NE(row.error().find(c.reason), std::string::npos) << c.line << " -> " << row.error();
    }
}

TEST(EstimateCsv, NumbersRoundTripExactly)
{
    for (double value : {0.1, -1.0 / 3.0, 1.5, 123456.789012345, 1e-300, -0.0}) {
        const std::string text = formatNumber(value);
        double back = 0.0;
        std::from_chars(text.data(), text.data() + text.size(), back);
        EXPECT_EQ(back, value) << text;
    }
    // Non-terminating values keep their full precision (at least 9 digits).
    EXPECT_GE(formatNumber(1.0 / 3.0).size(), 11u);
}

TEST(EstimateCsv, OutputRowsFollowTheInputOrderWithStatuses)
{
    const ArrayGeometry geometry = *ArrayGeometry::rta(*Carrier::forChannel(5));
    const Eigen::Vector3d u = directionFromAzEl(degToRad(0.0), degToRad(20.0));
    const auto phi = idealPhasesOfArrival(geometry, u, 0.7);
    std::ostringstream input;
    input << kHeader << rowOf(3.0, phi);
    input << "1,abc,0,0,0\n";
    input << "\n";                 // blank lines are not rows
    input << "2,0,0.1,-0.1,170\n"; // rows 4..6 masked: rank deficient
    input << "2,0,0,0";            // last line, no newline, too few fields

    const RunOutput result = run(input.str());
    const auto out = lines(result.out);
    ASSERT_EQ(out.size(), 5u) << result.out;
    EXPECT_EQ(out[0], kEstimateOutputHeader);
    const auto first = fields(out[1]);
    ASSERT_EQ(first.size(), 10u);
    EXPECT_NEAR(std::stod(first[0]), 3.0 * u.x(), 1e-12);
    EXPECT_NEAR(std::stod(first[6]), 0.0, 1e-9);
    EXPECT_NEAR(std::stod(first[7]), 20.0, 1e-9);
    EXPECT_EQ(first[8], "111111");
    EXPECT_EQ(first[9], "ok");
    EXPECT_EQ(out[2], ",,,,,,,,,bad_input");
    EXPECT_EQ(out[3], ",,,,,,,,111000,rank_deficient");
    EXPECT_EQ(out[4], ",,,,,,,,,bad_input");

    EXPECT_EQ(result.summary.rows, 4u);
    EXPECT_EQ(result.summary.badRows, 2u);
    EXPECT_EQ(result.summary.exitCode(), 1);
    EXPECT_NE(result.err.find("line 3: bad_input: phi1_deg is not a number: 'abc'"), std::string::npos) << result.err;
    EXPECT_NE(result.err.find("line 6: bad_input: too few fields"), std::string::npos) << result.err;
}

TEST(EstimateCsv, CrLfInputAndAllGoodRowsExitZero)
{
    const RunOutput result = run("range_m,phi1_deg,phi2_deg,phi3_deg,phi4_deg\r\n1,10,20,30,40\r\n");
    EXPECT_EQ(result.summary.exitCode(), 0);
    EXPECT_EQ(lines(result.out).size(), 2u);
    EXPECT_TRUE(result.err.empty()) << result.err;
}

// Spreadsheets save UTF-8 CSV with a byte order mark before the header.
TEST(EstimateCsv, AByteOrderMarkBeforeTheHeaderIsSkipped)
{
    const RunOutput result = run("\xEF\xBB\xBF" + kHeader + "1,10,20,30,40\n");
    EXPECT_EQ(result.summary.exitCode(), 0) << result.err;
    EXPECT_EQ(lines(result.out).size(), 2u);
    EXPECT_TRUE(result.err.empty()) << result.err;
    // Only the input's first bytes: one further on is part of a field.
    EXPECT_EQ(run(kHeader + "\xEF\xBB\xBF"
                            "1,10,20,30,40\n")
                  .summary.exitCode(),
              1);
}

TEST(EstimateCsv, MissingOrWrongHeaderExitsTwo)
{
    EXPECT_EQ(run("").summary.exitCode(), 2);
    EXPECT_EQ(run("\n\n").summary.exitCode(), 2);
    const RunOutput wrong = run("1,2,3,4,5\n");
    EXPECT_EQ(wrong.summary.exitCode(), 2);
    EXPECT_NE(wrong.err.find("line 1"), std::string::npos);
    EXPECT_TRUE(wrong.out.empty());
}

TEST(EstimateCsv, OverlongLinesAreBadRowsNotAllocations)
{
    const std::string longLine(kMaxEstimateLineBytes * 3, '1');
    const RunOutput result = run(kHeader + longLine + "\n1,10,20,30,40\n");
    const auto out = lines(result.out);
    ASSERT_EQ(out.size(), 3u);
    EXPECT_EQ(out[1], ",,,,,,,,,bad_input");
    EXPECT_NE(out[2].find(",ok"), std::string::npos);
    EXPECT_NE(result.err.find("line 2: bad_input: line longer than"), std::string::npos) << result.err;
}

TEST(EstimateCsv, TheMethodPicksTheLinearSolveOrMaximumLikelihoodAndTheCorrectionWrapsEither)
{
    const ArrayGeometry geometry = *ArrayGeometry::rta(*Carrier::forChannel(5));
    const Eigen::Vector3d u = directionFromAzEl(degToRad(30.0), degToRad(10.0));
    const auto phi = idealPhasesOfArrival(geometry, u, 0.3);
    std::ostringstream text;
    text << kHeader << rowOf(2.0, phi);
    const auto estimateWith = [&](const EstimateMethod &method) {
        std::istringstream in(text.str());
        std::ostringstream out;
        std::ostringstream err;
        EXPECT_EQ(runEstimateCsv(in, out, err, geometry, method).exitCode(), 0) << err.str();
        return lines(out.str());
    };

    EstimateMethod linear;
    const auto linearOut = estimateWith(linear);
    ASSERT_EQ(linearOut.size(), 2u);
    // The linear solve is exactly what an estimator of the same settings gives.
    EXPECT_EQ(linearOut, lines(run(text.str()).out));

    EstimateMethod ml;
    ml.maximumLikelihood = true;
    const auto mlOut = estimateWith(ml);
    ASSERT_EQ(mlOut.size(), 2u);
    const auto mlFields = fields(mlOut[1]);
    EXPECT_NEAR(std::stod(mlFields[6]), 30.0, 0.5);
    EXPECT_NEAR(std::stod(mlFields[7]), 10.0, 0.5);
    EXPECT_EQ(mlFields[9], "ok");

    // A table with no cell learned corrects nothing: the estimate as it was.
    EstimateMethod corrected = linear;
    corrected.correction =
        std::make_shared<const CorrectionTable>(*CorrectionTable::empty(CorrectionTarget::of(geometry)));
    EXPECT_EQ(estimateWith(corrected), linearOut);
}
