// The correction table's grid: its nodes and cells, what it was learned
// for, and the interpolation between nodes. Learning and the likelihood
// are in CorrectionLearning.cpp, the file format in CorrectionTableFile.cpp.

#include "CorrectionTable.h"

#include "Angles.h"
#include "Carrier.h"
#include "CorrectionStatistics.h"
#include "Direction.h"
#include "EstimateCsv.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>

namespace reloki {

using correction::concentrationOfSpread;
using correction::kMinSpreadRad;
using correction::summedLogVonMisesNormalisers;

namespace {

constexpr double kPositionToleranceM = 1e-4;

std::string describe(ArrayKind kind, int channel)
{
    return "the " + std::string(arrayKindName(kind)) + " array on channel " + std::to_string(channel);
}

bool stepDividesHalfTurn(double stepDeg)
{
    if (!std::isfinite(stepDeg) || stepDeg < 1.0 || stepDeg > 90.0)
        return false;
    const double parts = 180.0 / stepDeg;
    return std::abs(parts - std::round(parts)) < 1e-9;
}

} // namespace

CorrectionTarget CorrectionTarget::of(const ArrayGeometry &geometry)
{
    return {geometry.kind(), geometry.positions(), geometry.carrier().channel, geometry.carrier().frequencyHz};
}

std::optional<std::string> CorrectionTarget::mismatch(const ArrayGeometry &geometry) const
{
    bool same = geometry.kind() == kind && std::abs(geometry.carrier().frequencyHz - frequencyHz) < 1.0;
    for (std::size_t n = 0; same && n < kAntennaCount; ++n)
        same = (geometry.positions()[n] - positionsM[n]).norm() <= kPositionToleranceM;
    if (same)
        return std::nullopt;
    std::string text = "the table was learned for " + describe(kind, channel) + ", the board has " +
                       describe(geometry.kind(), geometry.carrier().channel);
    if (geometry.kind() == kind && geometry.carrier().channel == channel)
        text += " with other antenna positions";
    return text;
}

std::optional<std::string> CorrectionBoard::mismatch(int boardId, std::string_view boardSerial) const
{
    if (usbSerial.empty() || boardSerial.empty() || usbSerial == boardSerial)
        return std::nullopt;
    return "the table was learned on board " + std::to_string(id) + " (USB serial " + usbSerial + "), this is board " +
           std::to_string(boardId) + " (USB serial " + std::string(boardSerial) + ")";
}

Result<CorrectionTable> CorrectionTable::empty(const CorrectionTarget &target, double stepDeg, int minReadings)
{
    if (!stepDividesHalfTurn(stepDeg))
        return Error{"the grid step must divide 180 deg (1 to 90 deg), got " + formatNumber(stepDeg)};
    if (minReadings < 1)
        return Error{"the minimum of readings per cell must be at least 1, got " + std::to_string(minReadings)};
    CorrectionTable table;
    table.m_target = target;
    table.m_stepDeg = stepDeg;
    table.m_inverseStepDeg = 1.0 / stepDeg;
    table.m_minReadings = minReadings;
    table.m_rows = static_cast<int>(std::lround(180.0 / stepDeg)) + 1;
    table.m_columns = static_cast<int>(std::lround(360.0 / stepDeg));
    table.m_cells.assign(static_cast<std::size_t>(table.m_rows) * static_cast<std::size_t>(table.m_columns),
                         CorrectionCell{});
    table.m_nodeTerms.resize(table.m_cells.size());
    table.m_errorPhasor.assign(table.m_cells.size(), {});
    table.m_wavenumber = 2.0 * kPi * target.frequencyHz / Carrier::kSpeedOfLight;
    for (std::size_t pair = 0; pair < kPairCount; ++pair)
        table.m_baselines[pair] = target.positionsM[kAntennaPairs[pair].n] - target.positionsM[kAntennaPairs[pair].o];
    for (int row = 0; row < table.m_rows; ++row) {
        for (int column = 0; column < table.m_columns; ++column)
            table.setCell(row, column, CorrectionCell{});
    }
    return table;
}

double CorrectionTable::elevationDeg(int row) const { return -90.0 + row * m_stepDeg; }

double CorrectionTable::azimuthDeg(int column) const { return -180.0 + column * m_stepDeg; }

std::size_t CorrectionTable::nodeIndex(int row, int column) const
{
    // A pole is one direction: every azimuth of its row is column 0.
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(m_columns) +
           static_cast<std::size_t>(isPole(row) ? 0 : column);
}

const CorrectionCell &CorrectionTable::cell(int row, int column) const { return m_cells[nodeIndex(row, column)]; }

void CorrectionTable::setCell(int row, int column, const CorrectionCell &cell)
{
    const auto at = nodeIndex(row, column);
    m_cells[at] = cell;
    const Eigen::Vector3d u = nodeDirection(row, column);
    NodeTerms &terms = m_nodeTerms;
    const bool used = cell.readings >= m_minReadings;
    terms.used[at] = used ? 1 : 0;
    terms.gapWeight[at] = cell.gapReadings >= m_minReadings ? 1.0 : 0.0;
    terms.gapMeanDb[at] = cell.gapMeanDb;
    terms.gapInverseSd[at] = 1.0 / std::max(cell.gapSdDb, correction::kMinGapSdDb);
    terms.gapFloor[at] = correction::gapFloor(cell.gapSdDb);
    std::array<double, kPairCount> concentration{};
    double concentrations = 0.0;
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        const std::complex<double> predicted =
            std::polar(1.0, m_wavenumber * m_baselines[pair].dot(u) + cell.errorRad[pair]);
        concentration[pair] = concentrationOfSpread(std::max(cell.spreadRad[pair], kMinSpreadRad));
        concentrations += concentration[pair];
        terms.weightedRe[pair][at] = 0.5 * concentration[pair] * predicted.real();
        terms.weightedIm[pair][at] = 0.5 * concentration[pair] * predicted.imag();
        m_errorPhasor[at][pair] = std::polar(1.0, cell.errorRad[pair]);
    }
    terms.constant[at] = used ? 0.5 * (summedLogVonMisesNormalisers(concentration) + concentrations)
                              : std::numeric_limits<double>::infinity();
}

void CorrectionTable::NodeTerms::resize(std::size_t nodes)
{
    for (std::vector<double> *column : {&constant, &gapWeight, &gapMeanDb, &gapInverseSd, &gapFloor})
        column->assign(nodes, 0.0);
    used.assign(nodes, 0);
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        weightedRe[pair].assign(nodes, 0.0);
        weightedIm[pair].assign(nodes, 0.0);
    }
}

AzEl CorrectionTable::nodeAzEl(int row, int column) const
{
    return {degToRad(isPole(row) ? 0.0 : azimuthDeg(column)), degToRad(elevationDeg(row))};
}

Eigen::Vector3d CorrectionTable::nodeDirection(int row, int column) const
{
    const AzEl azEl = nodeAzEl(row, column);
    return directionFromAzEl(azEl.azimuth, azEl.elevation);
}

long long CorrectionTable::readingCount() const
{
    long long total = 0;
    for (int row = 0; row < m_rows; ++row) {
        for (int column = 0; column < (isPole(row) ? 1 : m_columns); ++column)
            total += cell(row, column).readings;
    }
    return total;
}

CorrectionTable::CellCounts CorrectionTable::cellCounts() const
{
    CellCounts counts;
    for (int row = 0; row < m_rows; ++row) {
        for (int column = 0; column < (isPole(row) ? 1 : m_columns); ++column) {
            const int readings = cell(row, column).readings;
            counts.withReadings += readings > 0 ? 1 : 0;
            counts.used += readings >= m_minReadings ? 1 : 0;
        }
    }
    return counts;
}

int CorrectionTable::cornersAt(const AzEl &direction, Corners &corners) const
{
    if (m_cells.empty() || !std::isfinite(direction.azimuth) || !std::isfinite(direction.elevation))
        return 0;
    const double rowPosition = std::clamp((radToDeg(direction.elevation) + 90.0) * m_inverseStepDeg, 0.0, m_rows - 1.0);
    const int row0 = std::min(static_cast<int>(std::floor(rowPosition)), m_rows - 2);
    const double rowFraction = rowPosition - row0;
    const double columnPosition = (radToDeg(wrapAngle(direction.azimuth)) + 180.0) * m_inverseStepDeg;
    const double columnFloor = std::floor(columnPosition);
    const double columnFraction = columnPosition - columnFloor;
    // The wrapped azimuth puts the column in [0, columns], so a comparison
    // does what an integer remainder did.
    int column0 = static_cast<int>(columnFloor);
    column0 += column0 < 0 ? m_columns : 0;
    column0 -= column0 >= m_columns ? m_columns : 0;
    const int column1 = column0 + 1 == m_columns ? 0 : column0 + 1;

    int count = 0;
    double weights = 0.0;
    auto add = [&](int row, int column, double weight) {
        const auto at = nodeIndex(row, column);
        if (weight <= 0.0 || m_nodeTerms.used[at] == 0)
            return;
        weights += weight;
        corners[static_cast<std::size_t>(count++)] = {at, weight};
    };
    add(row0, column0, (1.0 - rowFraction) * (1.0 - columnFraction));
    add(row0, column1, (1.0 - rowFraction) * columnFraction);
    add(row0 + 1, column0, rowFraction * (1.0 - columnFraction));
    add(row0 + 1, column1, rowFraction * columnFraction);
    if (count > 0) {
        const double inverse = 1.0 / weights; // one division, not four
        for (int i = 0; i < count; ++i)
            corners[static_cast<std::size_t>(i)].second *= inverse;
    }
    return count;
}

CorrectionTable::WeightedErrors CorrectionTable::weightedErrors(const Corners &corners, int count) const
{
    // The sum's real and imaginary parts apart, and loops over the six
    // pairs alone, so that each loop takes two pairs per instruction.
    std::array<double, kPairCount> re{};
    std::array<double, kPairCount> im{};
    for (int i = 0; i < count; ++i) {
        const auto [at, weight] = corners[static_cast<std::size_t>(i)];
        for (std::size_t pair = 0; pair < kPairCount; ++pair) {
            re[pair] += weight * m_errorPhasor[at][pair].real(); // std::polar(weight, error), bit for bit
            im[pair] += weight * m_errorPhasor[at][pair].imag();
        }
    }
    WeightedErrors errors;
    for (std::size_t pair = 0; pair < kPairCount; ++pair)
        errors.length[pair] = std::sqrt(re[pair] * re[pair] + im[pair] * im[pair]);
    const std::array<double, kPairCount> angle = vectorisableAtan2(im, re);
    for (std::size_t pair = 0; pair < kPairCount; ++pair)
        errors.errorRad[pair] = errors.length[pair] > 0.0 ? angle[pair] : 0.0;
    return errors;
}

namespace {

// What a direction given as a vector is as azimuth and elevation; NaN
// (no corner) for one that is not a direction.
AzEl azElOfVector(const Eigen::Vector3d &unit)
{
    if (!unit.allFinite() || !(unit.norm() > 0.0))
        return {std::nan(""), std::nan("")};
    return azElFromDirection(unit.normalized());
}

} // namespace

CorrectionTable::Description CorrectionTable::describeAt(const Eigen::Vector3d &unit) const
{
    return describeAt(azElOfVector(unit));
}

CorrectionTable::Description CorrectionTable::describeAt(const AzEl &direction) const
{
    Description here;
    here.spreadRad.fill(CorrectionCell::kDefaultSpreadRad);
    Corners corners{};
    const int count = cornersAt(direction, corners);
    if (count == 0)
        return here;
    const WeightedErrors errors = weightedErrors(corners, count);
    here.errorRad = errors.errorRad;
    here.spreadRad.fill(0.0);
    double gapWeights = 0.0;
    double gapMean = 0.0;
    double gapSd = 0.0;
    for (int i = 0; i < count; ++i) {
        const auto [at, weight] = corners[static_cast<std::size_t>(i)];
        const CorrectionCell &node = m_cells[at];
        for (std::size_t pair = 0; pair < kPairCount; ++pair)
            here.spreadRad[pair] += weight * node.spreadRad[pair];
        if (node.gapReadings >= m_minReadings) {
            gapWeights += weight;
            gapMean += weight * node.gapMeanDb;
            gapSd += weight * node.gapSdDb;
        }
    }
    // Between nodes that disagree, the interpolated value is uncertain by
    // as much as they disagree: that adds to the spread.
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        const double resultant = std::clamp(errors.length[pair], 1e-3, 1.0);
        const double disagreement = -2.0 * std::log(resultant);
        const double spread = here.spreadRad[pair];
        here.spreadRad[pair] = std::max(std::sqrt(spread * spread + disagreement), kMinSpreadRad);
    }
    if (gapWeights > 0.0) {
        here.hasGap = true;
        const double inverse = 1.0 / gapWeights;
        here.gapMeanDb = gapMean * inverse;
        double disagreement = 0.0;
        for (int i = 0; i < count; ++i) {
            const auto [at, weight] = corners[static_cast<std::size_t>(i)];
            const CorrectionCell &node = m_cells[at];
            const double off = node.gapMeanDb - here.gapMeanDb;
            if (node.gapReadings >= m_minReadings)
                disagreement += weight * inverse * off * off;
        }
        const double sd = gapSd * inverse;
        here.gapSdDb = std::sqrt(sd * sd + disagreement);
    }
    return here;
}

std::array<double, kPairCount> CorrectionTable::pairErrorAt(const Eigen::Vector3d &unit) const
{
    return pairErrorAt(azElOfVector(unit));
}

std::array<double, kPairCount> CorrectionTable::pairErrorAt(const AzEl &direction) const
{
    Corners corners{};
    const int count = cornersAt(direction, corners);
    return count == 0 ? std::array<double, kPairCount>{} : weightedErrors(corners, count).errorRad;
}

} // namespace reloki
