#pragma once

#include "BearingEstimator.h"
#include "MlBearingEstimator.h"
#include "Result.h"

#include <array>
#include <cstddef>
#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace reloki {

class CorrectionTable;

/// The CSV contract of `reloki estimate` (docs/cli.md).
inline constexpr std::string_view kEstimateInputHeader = "range_m,phi1_deg,phi2_deg,phi3_deg,phi4_deg";
inline constexpr std::string_view kEstimateOutputHeader = "x_m,y_m,z_m,ux,uy,uz,az_deg,el_deg,mask,status";

/// Longest input line read; longer lines are a bad row, not a big allocation.
inline constexpr std::size_t kMaxEstimateLineBytes = 4096;

/// Where each input column sits, found by name in the header.
struct EstimateColumns {
    std::size_t fieldCount = 5;
    std::size_t range = 0;
    std::array<std::size_t, kAntennaCount> phi{1, 2, 3, 4};
    /// a1_rx_power_dbm.. and a1_first_path_power_dbm.., where the header
    /// has them (what `reloki export --what measurements` writes).
    std::array<std::optional<std::size_t>, kAntennaCount> rxPower{};
    std::array<std::optional<std::size_t>, kAntennaCount> firstPathPower{};
};

struct EstimateInputRow {
    double rangeM = 0.0;
    std::array<double, kAntennaCount> phiDeg{};
    /// NaN where the row has no such column or leaves it empty.
    std::array<double, kAntennaCount> rxPowerDbm{};
    std::array<double, kAntennaCount> firstPathPowerDbm{};
};

/// The header must name range_m and phi1_deg..phi4_deg (any order, extra
/// columns ignored); the power columns are optional.
Result<EstimateColumns> parseEstimateHeader(std::string_view line);
/// One data row; the error is the reason the row is bad_input.
Result<EstimateInputRow> parseEstimateRow(std::string_view line, const EstimateColumns &columns);

/// The output line (no newline) for an estimate of `row`.
std::string formatEstimateRow(double rangeM, const BearingEstimate &estimate);
/// The output line of a row that could not be read.
std::string formatBadInputRow();

/// Shortest text that reads back as the same double (at least the 9
/// significant digits users need; "1.5" stays "1.5").
std::string formatNumber(double value);

struct EstimateRunSummary {
    std::size_t rows = 0;
    std::size_t badRows = 0;
    bool headerError = false;

    /// 0 all rows read, 1 some rows bad_input, 2 no usable header.
    int exitCode() const { return headerError ? 2 : (badRows > 0 ? 1 : 0); }
};

/// An estimate of one row: its phases, and its first-path gap
/// (firstPathGapDb) when the row has the power columns.
using RowEstimator = std::function<BearingEstimate(const std::array<double, kAntennaCount> &phaseOfArrivalRad,
                                                   std::optional<double> firstPathGapDb)>;

/// Reads the input CSV, estimates every row in order and writes the output
/// CSV; each unreadable row becomes bad_input in the output and a line
/// "line N: reason" on `diagnostics`. Blank lines are skipped.
EstimateRunSummary runEstimateCsv(std::istream &input, std::ostream &output, std::ostream &diagnostics,
                                  const RowEstimator &estimate);
EstimateRunSummary runEstimateCsv(std::istream &input, std::ostream &output, std::ostream &diagnostics,
                                  const PhaseEstimator &estimate);
EstimateRunSummary runEstimateCsv(std::istream &input, std::ostream &output, std::ostream &diagnostics,
                                  const BearingEstimator &estimator);

/// How `reloki estimate` estimates each row on its array.
struct EstimateMethod {
    EstimatorConfig config;
    bool maximumLikelihood = false;                    ///< else the linear solve with config.incidence
    MlOptions ml;                                      ///< with maximumLikelihood
    std::shared_ptr<const CorrectionTable> correction; ///< around the estimates; nullptr: none
};
/// runEstimateCsv with the method's estimator on `geometry`, wrapped in the
/// correction (estimateWithCorrection) when the method has one.
EstimateRunSummary runEstimateCsv(std::istream &input, std::ostream &output, std::ostream &diagnostics,
                                  const ArrayGeometry &geometry, const EstimateMethod &method);

} // namespace reloki
