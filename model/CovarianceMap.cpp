#include "CovarianceMap.h"

#include "Angles.h"
#include "Direction.h"
#include "EstimateCsv.h"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <tuple>

namespace reloki {

namespace {

void appendField(std::string &line, const std::optional<double> &value)
{
    line += ',';
    if (value)
        line += formatNumber(*value);
}

std::string cellFields(const SweepCellTruth &cell)
{
    return formatNumber(cell.rangeM) + ',' + formatNumber(cell.panDeg) + ',' + formatNumber(cell.tiltDeg);
}

// |az err| + |el err|, when the cell has both.
std::optional<double> combinedError(const std::optional<CellFigures> &figures)
{
    if (!figures || !figures->azErrDeg || !figures->elErrDeg)
        return std::nullopt;
    return std::abs(*figures->azErrDeg) + std::abs(*figures->elErrDeg);
}

} // namespace

Eigen::Vector3d SweepCellTruth::position() const
{
    return rangeM * directionFromAzEl(degToRad(panDeg), degToRad(tiltDeg));
}

bool SweepCellOrder::operator()(const SweepCellTruth &a, const SweepCellTruth &b) const
{
    return std::tie(a.rangeM, a.tiltDeg, a.panDeg) < std::tie(b.rangeM, b.tiltDeg, b.panDeg);
}

CellFigures computeCellFigures(const SweepCellTruth &cell, std::span<const Eigen::Vector3d> positions, int noBearing)
{
    CellFigures figures;
    figures.cell = cell;
    figures.noBearing = noBearing;
    figures.readings = static_cast<int>(positions.size()) + noBearing;
    if (positions.empty())
        return figures;

    const Eigen::Vector3d truth = cell.position();
    const Eigen::Vector3d trueDirection = directionFromAzEl(degToRad(cell.panDeg), degToRad(cell.tiltDeg));
    const double trueAz = degToRad(cell.panDeg);
    const double trueEl = degToRad(cell.tiltDeg);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double azSum = 0.0, elSum = 0.0, azAbsSum = 0.0, elAbsSum = 0.0, gcSum = 0.0;
    for (const Eigen::Vector3d &q : positions) {
        sum += q;
        const Eigen::Vector3d u = q.normalized();
        const AzEl azEl = azElFromDirection(u);
        const double azErr = radToDeg(wrapAngle(azEl.azimuth - trueAz));
        const double elErr = radToDeg(wrapAngle(azEl.elevation - trueEl));
        azSum += azErr;
        elSum += elErr;
        azAbsSum += std::abs(azErr);
        elAbsSum += std::abs(elErr);
        gcSum += radToDeg(greatCircleAngle(u, trueDirection));
    }
    const double n = static_cast<double>(positions.size());
    figures.azErrDeg = azSum / n;
    figures.elErrDeg = elSum / n;
    figures.azAbsErrDeg = azAbsSum / n;
    figures.elAbsErrDeg = elAbsSum / n;
    figures.gcErrDeg = gcSum / n;

    if (positions.size() < 2)
        return figures; // one reading has no spread: the sample covariance is undefined
    const Eigen::Vector3d mean = sum / n;
    const Eigen::Vector3d bias = mean - truth;
    Eigen::Matrix3d spread = Eigen::Matrix3d::Zero();
    for (const Eigen::Vector3d &q : positions)
        spread += (q - mean) * (q - mean).transpose();
    spread /= n - 1.0;
    const Eigen::Matrix3d total = Eigen::Matrix3d(bias.cwiseProduct(bias).asDiagonal()) + spread;
    // The sum of two PSD matrices: a negative determinant is rounding.
    const double det = std::max(0.0, total.determinant());
    figures.detCov = det;
    if (det > 0.0)
        figures.log10DetCov = std::log10(det);
    return figures;
}

CovarianceMap::Readings &CovarianceMap::cellReadings(const SweepCellTruth &cell) { return m_cells[cell]; }

void CovarianceMap::addCell(const SweepCellTruth &cell) { cellReadings(cell); }

void CovarianceMap::addReading(const SweepCellTruth &cell, const std::optional<Eigen::Vector3d> &position)
{
    Readings &readings = cellReadings(cell);
    ++m_readings;
    if (position && position->allFinite() && position->norm() > 0.0)
        readings.positions.push_back(*position);
    else
        ++readings.noBearing;
}

MapReadingCounts countMapReadings(std::span<const CellFigures> cells)
{
    MapReadingCounts counts;
    for (const CellFigures &cell : cells) {
        counts.withPosition += cell.withPosition();
        counts.noBearing += cell.noBearing;
    }
    return counts;
}

std::vector<CellFigures> CovarianceMap::figures() const
{
    std::vector<CellFigures> result;
    result.reserve(m_cells.size());
    for (const auto &[cell, readings] : m_cells)
        result.push_back(computeCellFigures(cell, readings.positions, readings.noBearing));
    return result;
}

std::string_view cellClassName(CellClass cellClass)
{
    switch (cellClass) {
    case CellClass::Green:
        return "green";
    case CellClass::Yellow:
        return "yellow";
    case CellClass::Red:
        return "red";
    case CellClass::None:
        break;
    }
    return "none";
}

MapComparison compareMaps(std::span<const CellFigures> a, std::span<const CellFigures> b)
{
    std::map<SweepCellTruth, CellComparison, SweepCellOrder> cells;
    for (const CellFigures &figures : a) {
        CellComparison &cell = cells[figures.cell];
        cell.cell = figures.cell;
        cell.a = figures;
    }
    for (const CellFigures &figures : b) {
        CellComparison &cell = cells[figures.cell];
        cell.cell = figures.cell;
        cell.b = figures;
    }
    MapComparison comparison;
    comparison.cells.reserve(cells.size());
    for (auto &[truth, cell] : cells) {
        cell.errorADeg = combinedError(cell.a);
        cell.errorBDeg = combinedError(cell.b);
        if (cell.errorADeg && cell.errorBDeg) {
            const double d = *cell.errorADeg - *cell.errorBDeg;
            cell.differenceDeg = d;
            cell.cellClass = d < -kComparableWithinDeg  ? CellClass::Green
                             : d > kComparableWithinDeg ? CellClass::Red
                                                        : CellClass::Yellow;
        }
        switch (cell.cellClass) {
        case CellClass::Green:
            ++comparison.green;
            break;
        case CellClass::Yellow:
            ++comparison.yellow;
            break;
        case CellClass::Red:
            ++comparison.red;
            break;
        case CellClass::None:
            ++comparison.none;
            break;
        }
        comparison.cells.push_back(cell);
    }
    return comparison;
}

std::string formatCellFiguresCsv(const CellFigures &figures)
{
    std::string line = cellFields(figures.cell);
    line += ',' + std::to_string(figures.readings) + ',' + std::to_string(figures.noBearing);
    for (const std::optional<double> *value : {&figures.azErrDeg, &figures.elErrDeg, &figures.gcErrDeg, &figures.detCov,
                                               &figures.log10DetCov, &figures.azAbsErrDeg, &figures.elAbsErrDeg})
        appendField(line, *value);
    return line;
}

std::string formatCellComparisonCsv(const CellComparison &comparison)
{
    std::string line = cellFields(comparison.cell);
    for (const std::optional<CellFigures> *side : {&comparison.a, &comparison.b}) {
        if (!*side) {
            line += ",,,,";
            continue;
        }
        line += ',' + std::to_string((*side)->readings) + ',' + std::to_string((*side)->noBearing);
        appendField(line, (*side)->azErrDeg);
        appendField(line, (*side)->elErrDeg);
    }
    appendField(line, comparison.errorADeg);
    appendField(line, comparison.errorBDeg);
    appendField(line, comparison.differenceDeg);
    line += ',';
    line += cellClassName(comparison.cellClass);
    return line;
}

} // namespace reloki
