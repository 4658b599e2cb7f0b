#include "EstimateCsv.h"

#include "CorrectionTable.h"

#include <charconv>
#include <cmath>
#include <istream>
#include <limits>
#include <ostream>
#include <vector>

namespace reloki {

namespace {

std::string_view trim(std::string_view text)
{
    const auto isSpace = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
    while (!text.empty() && isSpace(text.front()))
        text.remove_prefix(1);
    while (!text.empty() && isSpace(text.back()))
        text.remove_suffix(1);
    return text;
}

// Splits on commas into at most `maxFields` + 1 views (one more than allowed
// is enough to know there are too many).
std::size_t splitFields(std::string_view line, std::string_view *fields, std::size_t capacity)
{
    std::size_t count = 0;
    std::size_t start = 0;
    while (count < capacity) {
        const std::size_t comma = line.find(',', start);
        fields[count++] =
            trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
        if (comma == std::string_view::npos)
            return count;
        start = comma + 1;
    }
    return count + 1; // more fields than capacity
}

constexpr std::size_t kMaxColumns = 64;

const std::array<std::string_view, kAntennaCount> kPhiNames{"phi1_deg", "phi2_deg", "phi3_deg", "phi4_deg"};
const std::array<std::string_view, kAntennaCount> kRxPowerNames{"a1_rx_power_dbm", "a2_rx_power_dbm", "a3_rx_power_dbm",
                                                                "a4_rx_power_dbm"};
const std::array<std::string_view, kAntennaCount> kFirstPathPowerNames{
    "a1_first_path_power_dbm", "a2_first_path_power_dbm", "a3_first_path_power_dbm", "a4_first_path_power_dbm"};

Result<double> parseNumber(std::string_view field, std::string_view name)
{
    std::string_view digits = field;
    if (!digits.empty() && digits.front() == '+')
        digits.remove_prefix(1);
    double value = 0.0;
    const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    if (field.empty())
        return Error{std::string{name} + " is empty"};
    if (error == std::errc::result_out_of_range)
        return Error{std::string{name} + " is out of range: '" + std::string{field} + "'"};
    if (error != std::errc{} || end != digits.data() + digits.size())
        return Error{std::string{name} + " is not a number: '" + std::string{field} + "'"};
    if (std::isnan(value))
        return Error{std::string{name} + " is NaN"};
    if (std::isinf(value))
        return Error{std::string{name} + " is infinite"};
    return value;
}

} // namespace

Result<EstimateColumns> parseEstimateHeader(std::string_view line)
{
    std::array<std::string_view, kMaxColumns> fields;
    const std::size_t count = splitFields(line, fields.data(), fields.size());
    if (count > kMaxColumns)
        return Error{"the header has more than " + std::to_string(kMaxColumns) + " columns"};

    EstimateColumns columns;
    columns.fieldCount = count;
    auto findOptional = [&](std::string_view name) -> Result<std::optional<std::size_t>> {
        std::optional<std::size_t> index;
        for (std::size_t i = 0; i < count; ++i) {
            if (fields[i] == name) {
                if (index)
                    return Error{"the header names column " + std::string{name} + " twice"};
                index = i;
            }
        }
        return index;
    };
    auto find = [&](std::string_view name) -> Result<std::size_t> {
        Result<std::optional<std::size_t>> index = findOptional(name);
        if (!index)
            return Error{index.error()};
        if (!*index)
            return Error{"the header lacks column " + std::string{name} + " (expected " +
                         std::string{kEstimateInputHeader} + ")"};
        return **index;
    };
    const Result<std::size_t> range = find("range_m");
    if (!range)
        return Error{range.error()};
    columns.range = *range;
    for (std::size_t antenna = 0; antenna < kAntennaCount; ++antenna) {
        const Result<std::size_t> phi = find(kPhiNames[antenna]);
        if (!phi)
            return Error{phi.error()};
        columns.phi[antenna] = *phi;
        const Result<std::optional<std::size_t>> rx = findOptional(kRxPowerNames[antenna]);
        const Result<std::optional<std::size_t>> firstPath = findOptional(kFirstPathPowerNames[antenna]);
        if (!rx || !firstPath)
            return Error{!rx ? rx.error() : firstPath.error()};
        columns.rxPower[antenna] = *rx;
        columns.firstPathPower[antenna] = *firstPath;
    }
    return columns;
}

Result<EstimateInputRow> parseEstimateRow(std::string_view line, const EstimateColumns &columns)
{
    std::array<std::string_view, kMaxColumns> fields;
    const std::size_t count = splitFields(line, fields.data(), columns.fieldCount);
    if (count < columns.fieldCount)
        return Error{"too few fields: " + std::to_string(count) + " of " + std::to_string(columns.fieldCount)};
    if (count > columns.fieldCount)
        return Error{"too many fields: more than " + std::to_string(columns.fieldCount)};

    EstimateInputRow row;
    const Result<double> range = parseNumber(fields[columns.range], "range_m");
    if (!range)
        return Error{range.error()};
    row.rangeM = *range;
    for (std::size_t antenna = 0; antenna < kAntennaCount; ++antenna) {
        const Result<double> phi = parseNumber(fields[columns.phi[antenna]], kPhiNames[antenna]);
        if (!phi)
            return Error{phi.error()};
        row.phiDeg[antenna] = *phi;
        // A power column may be empty (the export leaves a value the board
        // did not measure empty); then that antenna has no gap.
        auto power = [&](const std::optional<std::size_t> &column, std::string_view name) -> Result<double> {
            if (!column || fields[*column].empty())
                return std::numeric_limits<double>::quiet_NaN();
            return parseNumber(fields[*column], name);
        };
        const Result<double> rx = power(columns.rxPower[antenna], kRxPowerNames[antenna]);
        const Result<double> firstPath = power(columns.firstPathPower[antenna], kFirstPathPowerNames[antenna]);
        if (!rx || !firstPath)
            return Error{!rx ? rx.error() : firstPath.error()};
        row.rxPowerDbm[antenna] = *rx;
        row.firstPathPowerDbm[antenna] = *firstPath;
    }
    return row;
}

std::string formatNumber(double value)
{
    // -0 reads back as the integer 0 in JSON: written as 0, a file's text
    // survives a load and a save unchanged.
    if (value == 0.0)
        value = 0.0;
    char buffer[32];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    return std::string(buffer, result.ptr);
}

std::string formatEstimateRow(double rangeM, const BearingEstimate &estimate)
{
    if (estimate.status == BearingStatus::BadInput)
        return formatBadInputRow();
    std::string line;
    line.reserve(192);
    if (estimate.hasBearing()) {
        const Eigen::Vector3d position = relativePosition(rangeM, estimate);
        for (const double value :
             {position.x(), position.y(), position.z(), estimate.direction.x(), estimate.direction.y(),
              estimate.direction.z(), radToDeg(estimate.azEl.azimuth), radToDeg(estimate.azEl.elevation)}) {
            line += formatNumber(value);
            line += ',';
        }
    } else {
        line.append(8, ',');
    }
    line += estimate.maskString();
    line += ',';
    line += bearingStatusName(estimate.status);
    return line;
}

std::string formatBadInputRow() { return ",,,,,,,,,bad_input"; }

EstimateRunSummary runEstimateCsv(std::istream &input, std::ostream &output, std::ostream &diagnostics,
                                  const BearingEstimator &estimator)
{
    return runEstimateCsv(input, output, diagnostics, [&estimator](const std::array<double, kAntennaCount> &phases) {
        return estimator.estimate(phases);
    });
}

EstimateRunSummary runEstimateCsv(std::istream &input, std::ostream &output, std::ostream &diagnostics,
                                  const ArrayGeometry &geometry, const EstimateMethod &method)
{
    std::optional<BearingEstimator> linear;
    std::optional<MlBearingEstimator> ml;
    PhaseEstimator base;
    if (method.maximumLikelihood)
        base = [&ml = ml.emplace(geometry, method.config, method.ml)](const std::array<double, kAntennaCount> &phases) {
            return ml.estimate(phases);
        };
    else
        base = [&linear = linear.emplace(geometry, method.config)](const std::array<double, kAntennaCount> &phases) {
            return linear.estimate(phases);
        };
    if (!method.correction)
        return runEstimateCsv(input, output, diagnostics, base);
    return runEstimateCsv(input, output, diagnostics,
                          RowEstimator([&](const std::array<double, kAntennaCount> &phases, std::optional<double> gap) {
                              return estimateWithCorrection(*method.correction, base, method.config.biasRad, phases,
                                                            gap);
                          }));
}

EstimateRunSummary runEstimateCsv(std::istream &input, std::ostream &output, std::ostream &diagnostics,
                                  const PhaseEstimator &estimate)
{
    return runEstimateCsv(input, output, diagnostics,
                          RowEstimator([&estimate](const std::array<double, kAntennaCount> &phases,
                                                   std::optional<double>) { return estimate(phases); }));
}

EstimateRunSummary runEstimateCsv(std::istream &input, std::ostream &output, std::ostream &diagnostics,
                                  const RowEstimator &estimate)
{
    EstimateRunSummary summary;
    std::vector<char> buffer(kMaxEstimateLineBytes + 1);
    std::size_t lineNumber = 0;
    bool haveHeader = false;
    EstimateColumns columns;

    while (true) {
        input.getline(buffer.data(), static_cast<std::streamsize>(buffer.size()));
        const bool tooLong =
            input.fail() && !input.eof() && input.gcount() == static_cast<std::streamsize>(buffer.size() - 1);
        if (input.fail() && !tooLong && input.gcount() == 0)
            break; // end of input
        ++lineNumber;
        std::string_view line(buffer.data());
        // Spreadsheets save UTF-8 CSV with a byte order mark before the header.
        if (constexpr std::string_view kUtf8Bom = "\xEF\xBB\xBF"; lineNumber == 1 && line.starts_with(kUtf8Bom))
            line.remove_prefix(kUtf8Bom.size());
        if (tooLong) {
            input.clear();
            input.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
        }

        if (!haveHeader) {
            if (trim(line).empty() && !tooLong)
                continue;
            Result<EstimateColumns> header =
                tooLong ? Result<EstimateColumns>{Error{"the header line is too long"}} : parseEstimateHeader(line);
            if (!header) {
                diagnostics << "line " << lineNumber << ": " << header.error() << '\n';
                summary.headerError = true;
                return summary;
            }
            columns = *header;
            haveHeader = true;
            output << kEstimateOutputHeader << '\n';
            continue;
        }

        if (!tooLong && trim(line).empty())
            continue;
        ++summary.rows;
        Result<EstimateInputRow> row =
            tooLong ? Result<EstimateInputRow>{Error{"line longer than " + std::to_string(kMaxEstimateLineBytes) +
                                                     " characters"}}
                    : parseEstimateRow(line, columns);
        if (!row) {
            ++summary.badRows;
            diagnostics << "line " << lineNumber << ": bad_input: " << row.error() << '\n';
            output << formatBadInputRow() << '\n';
            continue;
        }
        std::array<double, kAntennaCount> phiRad{};
        for (std::size_t antenna = 0; antenna < kAntennaCount; ++antenna)
            phiRad[antenna] = degToRad(row->phiDeg[antenna]);
        const std::optional<double> gap = firstPathGapDb(row->rxPowerDbm, row->firstPathPowerDbm);
        output << formatEstimateRow(row->rangeM, estimate(phiRad, gap)) << '\n';
    }

    if (!haveHeader) {
        diagnostics << "the input is empty: expected the header " << kEstimateInputHeader << '\n';
        summary.headerError = true;
    }
    return summary;
}

} // namespace reloki
