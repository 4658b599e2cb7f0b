#include "CorrectionTable.h"

#include "Angles.h"
#include "ArrayFile.h"
#include "Carrier.h"
#include "Direction.h"
#include "EstimateCsv.h"
#include "JsonDepth.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <complex>

namespace reloki {

namespace {

constexpr double kPositionToleranceM = 1e-4;
/// A board's antennas are within 200 mm of its origin on each axis (the
/// range of array.a1_x_mm .. a4_z_mm); beyond that, k b . u can overflow.
constexpr double kMaxAntennaCoordinateM = 0.2;
constexpr std::string_view kFormatName = "reloki-correction-table";
/// A board_info's USB serial is a short string; anything longer is no serial.
constexpr std::size_t kMaxUsbSerialChars = 128;

std::string describe(ArrayKind kind, int channel)
{
    return "the " + std::string(arrayKindName(kind)) + " array on channel " + std::to_string(channel);
}

std::optional<ArrayKind> arrayKindFromName(std::string_view name)
{
    for (const ArrayKind kind : {ArrayKind::Rta, ArrayKind::Orthogonal, ArrayKind::Custom}) {
        if (arrayKindName(kind) == name)
            return kind;
    }
    return std::nullopt;
}

/// Spreads below this are taken as this: a cell of a few identical
/// readings would otherwise claim a precision no reading has.
constexpr double kMinSpreadRad = degToRad(1.0);
/// Below this a gap's standard deviation is taken as this: a DW1000's
/// power estimates are not better than about half a dB.
constexpr double kMinGapSdDb = 0.5;

/// The von Mises concentration whose mean resultant length is that of a
/// wrapped normal of this circular standard deviation (Best and Fisher's
/// approximation of the inverse of I1/I0).
double concentrationOfSpread(double spreadRad)
{
    const double r = std::exp(-0.5 * spreadRad * spreadRad);
    if (r < 0.53)
        return 2.0 * r + r * r * r + 5.0 * std::pow(r, 5) / 6.0;
    if (r < 0.85)
        return -0.4 + 1.39 * r + 0.43 / (1.0 - r);
    return 1.0 / (r * r * r - 4.0 * r * r + 3.0 * r);
}

/// log(2 pi I0(kappa)) - kappa: what the von Mises density's normaliser
/// adds to kappa (1 - cos r) in its negative log.
double logVonMisesNormaliser(double kappa)
{
    if (kappa > 30.0) // I0's asymptotic form, well within 1e-4 here
        return std::log(2.0 * kPi) - 0.5 * std::log(2.0 * kPi * kappa) + std::log1p(1.0 / (8.0 * kappa));
    double term = 1.0;
    double sum = 1.0;
    const double quarter = 0.25 * kappa * kappa;
    for (int k = 1; k < 80 && term > 1e-17 * sum; ++k) {
        term *= quarter / (static_cast<double>(k) * k);
        sum += term;
    }
    return std::log(2.0 * kPi * sum) - kappa;
}

double gapTerm(double gapDb, double meanDb, double sdDb)
{
    const double sd = std::max(sdDb, kMinGapSdDb);
    const double z = (gapDb - meanDb) / sd;
    return 0.5 * z * z + std::log(sd);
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
    table.m_minReadings = minReadings;
    table.m_rows = static_cast<int>(std::lround(180.0 / stepDeg)) + 1;
    table.m_columns = static_cast<int>(std::lround(360.0 / stepDeg));
    table.m_cells.assign(static_cast<std::size_t>(table.m_rows * table.m_columns), CorrectionCell{});
    table.m_predicted.assign(table.m_cells.size(), {});
    table.m_concentration.assign(table.m_cells.size(), {});
    table.m_logNormaliser.assign(table.m_cells.size(), 0.0);
    table.m_wavenumber = 2.0 * kPi * target.frequencyHz / Carrier::kSpeedOfLight;
    for (std::size_t pair = 0; pair < kPairCount; ++pair)
        table.m_baselines[pair] = target.positionsM[kAntennaPairs[pair].n] - target.positionsM[kAntennaPairs[pair].o];
    for (int row = 0; row < table.m_rows; ++row) {
        for (int column = 0; column < table.m_columns; ++column)
            table.setCell(row, column, CorrectionCell{});
    }
    return table;
}

Result<CorrectionTable> CorrectionTable::learn(const ArrayGeometry &geometry,
                                               std::span<const CalibrationReading> readings, double stepDeg,
                                               int minReadings)
{
    Result<CorrectionTable> made = empty(CorrectionTarget::of(geometry), stepDeg, minReadings);
    if (!made)
        return made;
    CorrectionTable &table = made.value();
    const double k = geometry.carrier().wavenumber();
    const ArrayGeometry::PairMatrix &baselines = geometry.baselines();
    std::vector<std::array<std::complex<double>, kPairCount>> sums(table.m_cells.size());
    std::vector<int> counts(table.m_cells.size(), 0);
    std::vector<double> gapSums(table.m_cells.size(), 0.0);
    std::vector<double> gapSquares(table.m_cells.size(), 0.0);
    std::vector<int> gapCounts(table.m_cells.size(), 0);
    for (const CalibrationReading &reading : readings) {
        bool finite = reading.trueDirection.allFinite() && reading.trueDirection.norm() > 0.0;
        for (const double phase : reading.phaseOfArrivalRad)
            finite = finite && std::isfinite(phase);
        if (!finite)
            continue;
        const Eigen::Vector3d u = reading.trueDirection.normalized();
        const AzEl azEl = azElFromDirection(u);
        const int row =
            std::clamp(static_cast<int>(std::lround((radToDeg(azEl.elevation) + 90.0) / stepDeg)), 0, table.m_rows - 1);
        const int column = static_cast<int>(std::lround((radToDeg(azEl.azimuth) + 180.0) / stepDeg)) % table.m_columns;
        const auto at = static_cast<std::size_t>(table.index(row, column));
        for (std::size_t pair = 0; pair < kPairCount; ++pair) {
            const AntennaPair &ids = kAntennaPairs[pair];
            const double raw = reading.phaseOfArrivalRad[ids.n] - reading.phaseOfArrivalRad[ids.o];
            const double ideal = k * baselines.row(static_cast<Eigen::Index>(pair)).dot(u);
            sums[at][pair] += std::polar(1.0, raw - ideal);
        }
        ++counts[at];
        if (reading.firstPathGapDb && std::isfinite(*reading.firstPathGapDb)) {
            gapSums[at] += *reading.firstPathGapDb;
            gapSquares[at] += *reading.firstPathGapDb * *reading.firstPathGapDb;
            ++gapCounts[at];
        }
    }
    for (int row = 0; row < table.m_rows; ++row) {
        for (int column = 0; column < (table.isPole(row) ? 1 : table.m_columns); ++column) {
            const auto at = static_cast<std::size_t>(table.index(row, column));
            CorrectionCell cell;
            cell.readings = counts[at];
            for (std::size_t pair = 0; pair < kPairCount; ++pair) {
                if (counts[at] == 0)
                    continue;
                cell.errorRad[pair] = wrapAngle(std::arg(sums[at][pair]));
                // The circular standard deviation sqrt(-2 ln R) of the errors.
                const double resultant = std::clamp(std::abs(sums[at][pair]) / counts[at], 1e-3, 1.0);
                cell.spreadRad[pair] = std::max(std::sqrt(-2.0 * std::log(resultant)), kMinSpreadRad);
            }
            cell.gapReadings = gapCounts[at];
            if (gapCounts[at] > 0) {
                const double n = gapCounts[at];
                cell.gapMeanDb = gapSums[at] / n;
                cell.gapSdDb =
                    n > 1 ? std::sqrt(std::max(gapSquares[at] - n * cell.gapMeanDb * cell.gapMeanDb, 0.0) / (n - 1.0))
                          : 0.0;
            }
            table.setCell(row, column, cell);
        }
    }
    return made;
}

double CorrectionTable::elevationDeg(int row) const { return -90.0 + row * m_stepDeg; }

double CorrectionTable::azimuthDeg(int column) const { return -180.0 + column * m_stepDeg; }

int CorrectionTable::index(int row, int column) const
{
    // A pole is one direction: every azimuth of its row is column 0.
    return row * m_columns + (isPole(row) ? 0 : column);
}

const CorrectionCell &CorrectionTable::cell(int row, int column) const
{
    return m_cells[static_cast<std::size_t>(index(row, column))];
}

void CorrectionTable::setCell(int row, int column, const CorrectionCell &cell)
{
    const auto at = static_cast<std::size_t>(index(row, column));
    m_cells[at] = cell;
    const Eigen::Vector3d u = nodeDirection(row, column);
    m_logNormaliser[at] = 0.0;
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        m_predicted[at][pair] = std::polar(1.0, m_wavenumber * m_baselines[pair].dot(u) + cell.errorRad[pair]);
        m_concentration[at][pair] = concentrationOfSpread(std::max(cell.spreadRad[pair], kMinSpreadRad));
        m_logNormaliser[at] += logVonMisesNormaliser(m_concentration[at][pair]);
    }
}

Eigen::Vector3d CorrectionTable::nodeDirection(int row, int column) const
{
    return directionFromAzEl(degToRad(isPole(row) ? 0.0 : azimuthDeg(column)), degToRad(elevationDeg(row)));
}

std::array<double, kPairCount> CorrectionTable::rawDifferences(const std::array<double, kAntennaCount> &phases) const
{
    std::array<double, kPairCount> raw{};
    for (std::size_t pair = 0; pair < kPairCount; ++pair)
        raw[pair] = phases[kAntennaPairs[pair].n] - phases[kAntennaPairs[pair].o];
    return raw;
}

double CorrectionTable::nodeNegativeLogLikelihood(std::size_t at,
                                                  const std::array<std::complex<double>, kPairCount> &measured,
                                                  std::optional<double> gapDb) const
{
    double phase = m_logNormaliser[at];
    for (std::size_t pair = 0; pair < kPairCount; ++pair)
        phase += m_concentration[at][pair] * (1.0 - (measured[pair] * std::conj(m_predicted[at][pair])).real());
    const CorrectionCell &node = m_cells[at];
    const bool gap = gapDb && node.gapReadings >= m_minReadings;
    return 0.5 * phase + (gap ? gapTerm(*gapDb, node.gapMeanDb, node.gapSdDb) : 0.0);
}

double CorrectionTable::negativeLogLikelihood(const std::array<double, kAntennaCount> &phases,
                                              std::optional<double> gapDb, const Eigen::Vector3d &unit) const
{
    return negativeLogLikelihood(phases, gapDb, unit, describeAt(unit));
}

double CorrectionTable::negativeLogLikelihood(const std::array<double, kAntennaCount> &phases,
                                              std::optional<double> gapDb, const Eigen::Vector3d &unit,
                                              const Description &here) const
{
    const std::array<double, kPairCount> raw = rawDifferences(phases);
    double phase = 0.0;
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        const double kappa = concentrationOfSpread(here.spreadRad[pair]);
        const double residual = raw[pair] - m_wavenumber * m_baselines[pair].dot(unit) - here.errorRad[pair];
        phase += kappa * (1.0 - std::cos(residual)) + logVonMisesNormaliser(kappa);
    }
    const bool gap = gapDb && std::isfinite(*gapDb) && here.hasGap;
    return 0.5 * phase + (gap ? gapTerm(*gapDb, here.gapMeanDb, here.gapSdDb) : 0.0);
}

std::optional<Eigen::Vector3d> CorrectionTable::bestMatchingNode(const std::array<double, kAntennaCount> &phases,
                                                                 std::optional<double> gapDb) const
{
    const std::array<double, kPairCount> raw = rawDifferences(phases);
    std::array<std::complex<double>, kPairCount> measured{};
    for (std::size_t pair = 0; pair < kPairCount; ++pair)
        measured[pair] = std::polar(1.0, raw[pair]);
    if (gapDb && !std::isfinite(*gapDb))
        gapDb.reset();
    std::optional<Eigen::Vector3d> best;
    double bestCost = 0.0;
    for (int row = 0; row < m_rows; ++row) {
        for (int column = 0; column < (isPole(row) ? 1 : m_columns); ++column) {
            const auto at = static_cast<std::size_t>(index(row, column));
            if (m_cells[at].readings < m_minReadings)
                continue;
            const double cost = nodeNegativeLogLikelihood(at, measured, gapDb);
            if (!best || cost < bestCost) {
                bestCost = cost;
                best = nodeDirection(row, column);
            }
        }
    }
    return best;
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

int CorrectionTable::cornersAt(const Eigen::Vector3d &unit,
                               std::array<std::pair<std::size_t, double>, 4> &corners) const
{
    if (m_cells.empty() || !unit.allFinite() || !(unit.norm() > 0.0))
        return 0;
    const AzEl azEl = azElFromDirection(unit.normalized());
    const double rowPosition = std::clamp((radToDeg(azEl.elevation) + 90.0) / m_stepDeg, 0.0, m_rows - 1.0);
    const int row0 = std::min(static_cast<int>(std::floor(rowPosition)), m_rows - 2);
    const double rowFraction = rowPosition - row0;
    const double columnPosition = (radToDeg(azEl.azimuth) + 180.0) / m_stepDeg;
    const double columnFloor = std::floor(columnPosition);
    const double columnFraction = columnPosition - columnFloor;
    const int column0 = ((static_cast<int>(columnFloor) % m_columns) + m_columns) % m_columns;
    const int column1 = (column0 + 1) % m_columns;

    int count = 0;
    double weights = 0.0;
    auto add = [&](int row, int column, double weight) {
        const auto at = static_cast<std::size_t>(index(row, column));
        if (weight <= 0.0 || m_cells[at].readings < m_minReadings)
            return;
        weights += weight;
        corners[static_cast<std::size_t>(count++)] = {at, weight};
    };
    add(row0, column0, (1.0 - rowFraction) * (1.0 - columnFraction));
    add(row0, column1, (1.0 - rowFraction) * columnFraction);
    add(row0 + 1, column0, rowFraction * (1.0 - columnFraction));
    add(row0 + 1, column1, rowFraction * columnFraction);
    for (int i = 0; i < count; ++i)
        corners[static_cast<std::size_t>(i)].second /= weights;
    return count;
}

CorrectionTable::Description CorrectionTable::describeAt(const Eigen::Vector3d &unit) const
{
    Description here;
    here.spreadRad.fill(CorrectionCell::kDefaultSpreadRad);
    std::array<std::pair<std::size_t, double>, 4> corners{};
    const int count = cornersAt(unit, corners);
    if (count == 0)
        return here;
    std::array<std::complex<double>, kPairCount> sum{};
    here.spreadRad.fill(0.0);
    double gapWeights = 0.0;
    double gapMean = 0.0;
    double gapSd = 0.0;
    for (int i = 0; i < count; ++i) {
        const auto [at, weight] = corners[static_cast<std::size_t>(i)];
        const CorrectionCell &node = m_cells[at];
        for (std::size_t pair = 0; pair < kPairCount; ++pair) {
            sum[pair] += std::polar(weight, node.errorRad[pair]);
            here.spreadRad[pair] += weight * node.spreadRad[pair];
        }
        if (node.gapReadings >= m_minReadings) {
            gapWeights += weight;
            gapMean += weight * node.gapMeanDb;
            gapSd += weight * node.gapSdDb;
        }
    }
    // Between nodes that disagree, the interpolated value is uncertain by
    // as much as they disagree: that adds to the spread.
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        here.errorRad[pair] = std::abs(sum[pair]) > 0.0 ? std::arg(sum[pair]) : 0.0;
        const double resultant = std::clamp(std::abs(sum[pair]), 1e-3, 1.0);
        const double disagreement = -2.0 * std::log(resultant);
        const double spread = here.spreadRad[pair];
        here.spreadRad[pair] = std::max(std::sqrt(spread * spread + disagreement), kMinSpreadRad);
    }
    if (gapWeights > 0.0) {
        here.hasGap = true;
        here.gapMeanDb = gapMean / gapWeights;
        double disagreement = 0.0;
        for (int i = 0; i < count; ++i) {
            const auto [at, weight] = corners[static_cast<std::size_t>(i)];
            const CorrectionCell &node = m_cells[at];
            const double off = node.gapMeanDb - here.gapMeanDb;
            if (node.gapReadings >= m_minReadings)
                disagreement += weight / gapWeights * off * off;
        }
        const double sd = gapSd / gapWeights;
        here.gapSdDb = std::sqrt(sd * sd + disagreement);
    }
    return here;
}

std::array<double, kPairCount> CorrectionTable::pairErrorAt(const Eigen::Vector3d &unit) const
{
    return describeAt(unit).errorRad;
}

std::optional<double> firstPathGapDb(const std::array<double, kAntennaCount> &rxPowerDbm,
                                     const std::array<double, kAntennaCount> &firstPathPowerDbm)
{
    double sum = 0.0;
    int count = 0;
    for (std::size_t n = 0; n < kAntennaCount; ++n) {
        if (!std::isfinite(rxPowerDbm[n]) || !std::isfinite(firstPathPowerDbm[n]))
            continue;
        sum += rxPowerDbm[n] - firstPathPowerDbm[n];
        ++count;
    }
    if (count == 0)
        return std::nullopt;
    return sum / count;
}

std::array<double, kAntennaCount> antennaTermsFromPairs(const std::array<double, kPairCount> &pairRad)
{
    // A spanning tree first (antenna 1 as the reference: pairs (2,1),
    // (1,3), (4,1)), so the wrapped residuals of the other pairs are small;
    // then one least-squares step on all six. On the complete graph of four
    // antennas the least-squares update with sum zero is D^T r / 4.
    std::array<double, kAntennaCount> terms{0.0, pairRad[0], -pairRad[2], pairRad[3]};
    std::array<double, kAntennaCount> update{};
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        const AntennaPair &ids = kAntennaPairs[pair];
        const double residual = wrapAngle(pairRad[pair] - (terms[ids.n] - terms[ids.o]));
        update[ids.n] += residual / 4.0;
        update[ids.o] -= residual / 4.0;
    }
    double mean = 0.0;
    for (std::size_t n = 0; n < kAntennaCount; ++n) {
        terms[n] += update[n];
        mean += terms[n] / kAntennaCount;
    }
    for (double &term : terms)
        term -= mean;
    return terms;
}

BearingEstimate estimateWithCorrection(const CorrectionTable &table, const PhaseEstimator &estimate,
                                       const std::array<double, kPairCount> &estimatorBiasRad,
                                       const std::array<double, kAntennaCount> &phases, std::optional<double> gapDb)
{
    const BearingEstimate uncorrected = estimate(phases);
    if (uncorrected.status == BearingStatus::BadInput)
        return uncorrected;
    // Every round's estimate is a candidate: where the table is steep (a
    // strong distortion), a later round can move away from a good one.
    std::optional<BearingEstimate> best;
    double bestCost = 0.0;
    auto refine = [&](const Eigen::Vector3d &start) {
        // One look-up per direction: what corrects the next round also
        // scores this round's estimate.
        CorrectionTable::Description here = table.describeAt(start);
        for (int round = 0; round < kCorrectionIterations; ++round) {
            std::array<double, kPairCount> removed{};
            for (std::size_t pair = 0; pair < kPairCount; ++pair)
                removed[pair] = wrapAngle(here.errorRad[pair] + estimatorBiasRad[pair]);
            const std::array<double, kAntennaCount> terms = antennaTermsFromPairs(removed);
            std::array<double, kAntennaCount> corrected = phases;
            for (std::size_t n = 0; n < kAntennaCount; ++n)
                corrected[n] -= terms[n];
            BearingEstimate next = estimate(corrected);
            if (!next.hasBearing())
                return;
            here = table.describeAt(next.direction);
            const double cost = table.negativeLogLikelihood(phases, gapDb, next.direction, here);
            if (!best || cost < bestCost) {
                best = std::move(next);
                bestCost = cost;
            }
        }
    };
    if (uncorrected.hasBearing())
        refine(uncorrected.direction);
    if (const std::optional<Eigen::Vector3d> node = table.bestMatchingNode(phases, gapDb))
        refine(*node);
    return best ? *best : uncorrected;
}

BearingEstimate estimateWithCorrection(const CorrectionTable &table, const BearingEstimator &estimator,
                                       const std::array<double, kAntennaCount> &phases, std::optional<double> gapDb)
{
    return estimateWithCorrection(
        table, [&estimator](const std::array<double, kAntennaCount> &p) { return estimator.estimate(p); },
        estimator.config().biasRad, phases, gapDb);
}

std::string formatCorrectionJson(const CorrectionTable &table)
{
    const CorrectionTarget &target = table.target();
    std::string out = "{\n";
    out += "  \"format\": \"" + std::string(kFormatName) + "\",\n";
    out += "  \"format_version\": " + std::to_string(kCorrectionFormatVersion) + ",\n";
    out += "  \"array\": {\n    \"kind\": \"" + std::string(arrayKindName(target.kind)) + "\",\n    \"positions_m\": [";
    for (std::size_t n = 0; n < kAntennaCount; ++n) {
        const Eigen::Vector3d &p = target.positionsM[n];
        out += std::string(n ? ", " : "") + "[" + formatNumber(p.x()) + ", " + formatNumber(p.y()) + ", " +
               formatNumber(p.z()) + "]";
    }
    out += "]\n  },\n";
    out += "  \"channel\": " + std::to_string(target.channel) + ",\n";
    if (const std::optional<CorrectionBoard> &board = table.board())
        out += "  \"board\": {\"id\": " + std::to_string(board->id) +
               ", \"usb_serial\": " + nlohmann::json(board->usbSerial).dump() + "},\n";
    out += "  \"carrier_hz\": " + formatNumber(target.frequencyHz) + ",\n";
    out += "  \"grid\": {\"step_deg\": " + formatNumber(table.stepDeg()) +
           ", \"min_readings\": " + std::to_string(table.minReadings()) + "},\n";
    out += "  \"pairs\": [";
    for (std::size_t pair = 0; pair < kPairCount; ++pair)
        out += std::string(pair ? ", " : "") + "\"" + pairLabel(pair) + "\"";
    out += "],\n  \"cells\": [";
    bool first = true;
    for (int row = 0; row < table.rows(); ++row) {
        for (int column = 0; column < (table.isPole(row) ? 1 : table.columns()); ++column) {
            const CorrectionCell &cell = table.cell(row, column);
            if (cell.readings == 0)
                continue;
            out += std::string(first ? "" : ",") + "\n    {\"el_deg\": " + formatNumber(table.elevationDeg(row)) +
                   ", \"az_deg\": " + formatNumber(table.isPole(row) ? 0.0 : table.azimuthDeg(column)) +
                   ", \"n\": " + std::to_string(cell.readings) + ", \"error_deg\": [";
            for (std::size_t pair = 0; pair < kPairCount; ++pair) {
                // 1e-4 deg: far below any phase noise, and the file stays readable.
                const double deg = std::round(radToDeg(cell.errorRad[pair]) * 1e4) / 1e4;
                out += std::string(pair ? ", " : "") + formatNumber(deg);
            }
            out += "], \"spread_deg\": [";
            for (std::size_t pair = 0; pair < kPairCount; ++pair) {
                const double deg = std::round(radToDeg(cell.spreadRad[pair]) * 1e4) / 1e4;
                out += std::string(pair ? ", " : "") + formatNumber(deg);
            }
            out += "]";
            if (cell.gapReadings > 0)
                out += ", \"first_path_gap_db\": {\"n\": " + std::to_string(cell.gapReadings) +
                       ", \"mean\": " + formatNumber(std::round(cell.gapMeanDb * 1e4) / 1e4) +
                       ", \"sd\": " + formatNumber(std::round(cell.gapSdDb * 1e4) / 1e4) + "}";
            out += "}";
            first = false;
        }
    }
    out += "\n  ]\n}\n";
    return out;
}

namespace {

Result<double> numberAt(const nlohmann::json &object, const char *key, const std::string &where)
{
    const auto it = object.find(key);
    if (it == object.end())
        return Error{where + "missing \"" + key + "\""};
    if (!it->is_number() || !std::isfinite(it->get<double>()))
        return Error{where + "\"" + key + "\" must be a number, got " + it->dump()};
    return it->get<double>();
}

Result<int> integerAt(const nlohmann::json &object, const char *key, const std::string &where, int lo, int hi)
{
    const auto it = object.find(key);
    if (it == object.end())
        return Error{where + "missing \"" + key + "\""};
    const bool inRange = !it->is_number_integer()   ? false
                         : it->is_number_unsigned() ? it->get<std::uint64_t>() <= static_cast<std::uint64_t>(hi) &&
                                                          static_cast<std::int64_t>(it->get<std::uint64_t>()) >= lo
                                                    : it->get<std::int64_t>() >= lo && it->get<std::int64_t>() <= hi;
    if (!inRange)
        return Error{where + "\"" + key + "\" must be an integer " + std::to_string(lo) + ".." + std::to_string(hi) +
                     ", got " + it->dump()};
    return static_cast<int>(it->get<std::int64_t>());
}

Result<CorrectionTarget> targetOf(const nlohmann::json &document)
{
    CorrectionTarget target;
    const auto array = document.find("array");
    if (array == document.end() || !array->is_object())
        return Error{"missing the \"array\" object (its kind and positions_m)"};
    const auto kind = array->find("kind");
    if (kind == array->end() || !kind->is_string() || !arrayKindFromName(kind->get<std::string>()))
        return Error{"array.kind must be \"rta\", \"orthogonal\" or \"custom\", got " +
                     (kind == array->end() ? std::string("nothing") : kind->dump())};
    target.kind = *arrayKindFromName(kind->get<std::string>());
    const auto positions = array->find("positions_m");
    if (positions == array->end() || !positions->is_array() || positions->size() != kAntennaCount)
        return Error{"array.positions_m must hold four [x, y, z] positions in metres"};
    for (std::size_t n = 0; n < kAntennaCount; ++n) {
        const nlohmann::json &point = (*positions)[n];
        if (!point.is_array() || point.size() != 3)
            return Error{"array.positions_m[" + std::to_string(n) + "] must be [x, y, z]"};
        for (std::size_t axis = 0; axis < 3; ++axis) {
            if (!point[axis].is_number() || !std::isfinite(point[axis].get<double>()))
                return Error{"array.positions_m[" + std::to_string(n) + "] holds a value that is not a number"};
            if (std::abs(point[axis].get<double>()) > kMaxAntennaCoordinateM)
                return Error{"array.positions_m[" + std::to_string(n) + "] holds " +
                             formatNumber(point[axis].get<double>()) + " m, beyond a board's +-" +
                             formatNumber(kMaxAntennaCoordinateM) + " m"};
            target.positionsM[n](static_cast<Eigen::Index>(axis)) = point[axis].get<double>();
        }
    }
    Result<int> channel = integerAt(document, "channel", "", 0, 255);
    if (!channel)
        return Error{channel.error()};
    const std::optional<Carrier> carrier = Carrier::forChannel(*channel);
    if (!carrier)
        return Error{"\"channel\" must be 5 or 9, got " + std::to_string(*channel)};
    target.channel = *channel;
    target.frequencyHz = carrier->frequencyHz;
    if (Result<double> hz = numberAt(document, "carrier_hz", ""); !hz)
        return Error{hz.error()};
    else if (std::abs(*hz - carrier->frequencyHz) >= 1.0)
        return Error{"\"carrier_hz\" " + formatNumber(*hz) + " is not channel " + std::to_string(*channel) + "'s " +
                     formatNumber(carrier->frequencyHz)};
    return target;
}

} // namespace

Result<CorrectionTable> parseCorrectionJson(std::string_view text)
{
    Result<nlohmann::json> parsed = parseJsonDocument(text, "correction table");
    if (!parsed)
        return Error{parsed.error()};
    const nlohmann::json &document = *parsed;
    if (!document.is_object())
        return Error{"expected a JSON object (a correction table), got " + std::string(document.type_name())};
    const auto format = document.find("format");
    if (format == document.end() || *format != kFormatName)
        return Error{"not a correction table: \"format\" must be \"" + std::string(kFormatName) + "\", got " +
                     (format == document.end() ? std::string("nothing") : format->dump())};
    Result<int> version = integerAt(document, "format_version", "", 0, 1'000'000);
    if (!version)
        return Error{version.error()};
    if (*version < 1 || *version > kCorrectionFormatVersion)
        return Error{"the table has format version " + std::to_string(*version) +
                     "; this station reads versions 1 to " + std::to_string(kCorrectionFormatVersion)};
    Result<CorrectionTarget> target = targetOf(document);
    if (!target)
        return Error{target.error()};
    const auto grid = document.find("grid");
    if (grid == document.end() || !grid->is_object())
        return Error{"missing the \"grid\" object (step_deg, min_readings)"};
    Result<double> step = numberAt(*grid, "step_deg", "grid: ");
    if (!step)
        return Error{step.error()};
    Result<int> minReadings = integerAt(*grid, "min_readings", "grid: ", 1, 1'000'000'000);
    if (!minReadings)
        return Error{minReadings.error()};
    Result<CorrectionTable> made = CorrectionTable::empty(*target, *step, *minReadings);
    if (!made)
        return Error{"grid: " + made.error()};
    CorrectionTable &table = made.value();
    if (const auto board = document.find("board"); board != document.end()) {
        if (!board->is_object())
            return Error{"\"board\" must be an object with id and usb_serial"};
        Result<int> id = integerAt(*board, "id", "board: ", 0, 65535);
        if (!id)
            return Error{id.error()};
        const auto serial = board->find("usb_serial");
        if (serial == board->end() || !serial->is_string() || serial->get<std::string>().size() > kMaxUsbSerialChars)
            return Error{"board: \"usb_serial\" must be a string of at most " + std::to_string(kMaxUsbSerialChars) +
                         " characters" + (serial == board->end() ? std::string() : ", got " + serial->dump())};
        table.setBoard(CorrectionBoard{*id, serial->get<std::string>()});
    }

    const auto cells = document.find("cells");
    if (cells == document.end() || !cells->is_array())
        return Error{"missing the \"cells\" list"};
    std::vector<bool> seen(static_cast<std::size_t>(table.rows() * table.columns()), false);
    for (std::size_t i = 0; i < cells->size(); ++i) {
        const nlohmann::json &entry = (*cells)[i];
        const std::string where = "cells[" + std::to_string(i) + "]: ";
        if (!entry.is_object())
            return Error{where + "must be an object with el_deg, az_deg, n and error_deg"};
        Result<double> el = numberAt(entry, "el_deg", where);
        Result<double> az = numberAt(entry, "az_deg", where);
        if (!el || !az)
            return Error{!el ? el.error() : az.error()};
        const double rowPosition = (*el + 90.0) / table.stepDeg();
        const double columnPosition = (*az + 180.0) / table.stepDeg();
        if (std::abs(rowPosition - std::round(rowPosition)) > 1e-6 || rowPosition < -1e-6 ||
            rowPosition > table.rows() - 1 + 1e-6 || std::abs(columnPosition - std::round(columnPosition)) > 1e-6 ||
            columnPosition < -1e-6 || columnPosition > table.columns() + 1e-6)
            return Error{where + "(el " + formatNumber(*el) + ", az " + formatNumber(*az) +
                         ") deg is not a node of the " + formatNumber(table.stepDeg()) + " deg grid"};
        const int row = static_cast<int>(std::lround(rowPosition));
        const int column = static_cast<int>(std::lround(columnPosition)) % table.columns();
        const auto node = static_cast<std::size_t>(row * table.columns() + (table.isPole(row) ? 0 : column));
        if (seen[node])
            return Error{where + "(el " + formatNumber(*el) + ", az " + formatNumber(*az) + ") deg appears twice"};
        seen[node] = true;
        Result<int> n = integerAt(entry, "n", where, 0, 1'000'000'000);
        if (!n)
            return Error{n.error()};
        const auto errors = entry.find("error_deg");
        if (errors == entry.end() || !errors->is_array() || errors->size() != kPairCount)
            return Error{where + "\"error_deg\" must hold six numbers, one per pair"};
        CorrectionCell cell;
        cell.readings = *n;
        for (std::size_t pair = 0; pair < kPairCount; ++pair) {
            const nlohmann::json &value = (*errors)[pair];
            if (!value.is_number() || !std::isfinite(value.get<double>()) || std::abs(value.get<double>()) > 180.0)
                return Error{where + "error_deg[" + std::to_string(pair) + "] (pair " + pairLabel(pair) +
                             ") must be a number within -180..180, got " + value.dump()};
            cell.errorRad[pair] = degToRad(value.get<double>());
        }
        if (*version >= 2) {
            const auto spreads = entry.find("spread_deg");
            if (spreads == entry.end() || !spreads->is_array() || spreads->size() != kPairCount)
                return Error{where + "\"spread_deg\" must hold six numbers, one per pair"};
            for (std::size_t pair = 0; pair < kPairCount; ++pair) {
                const nlohmann::json &value = (*spreads)[pair];
                if (!value.is_number() || !std::isfinite(value.get<double>()) || value.get<double>() < 0.0 ||
                    value.get<double>() > 360.0)
                    return Error{where + "spread_deg[" + std::to_string(pair) + "] (pair " + pairLabel(pair) +
                                 ") must be a number within 0..360, got " + value.dump()};
                cell.spreadRad[pair] = degToRad(value.get<double>());
            }
            if (const auto gap = entry.find("first_path_gap_db"); gap != entry.end()) {
                const std::string gapWhere = where + "first_path_gap_db: ";
                if (!gap->is_object())
                    return Error{gapWhere + "must be an object with n, mean and sd"};
                Result<int> gapReadings = integerAt(*gap, "n", gapWhere, 0, 1'000'000'000);
                Result<double> mean = numberAt(*gap, "mean", gapWhere);
                Result<double> sd = numberAt(*gap, "sd", gapWhere);
                if (!gapReadings || !mean || !sd)
                    return Error{!gapReadings ? gapReadings.error() : !mean ? mean.error() : sd.error()};
                if (std::abs(*mean) > 200.0 || *sd < 0.0 || *sd > 200.0)
                    return Error{gapWhere + "mean must be within -200..200 dB and sd within 0..200 dB, got " +
                                 formatNumber(*mean) + " and " + formatNumber(*sd)};
                cell.gapReadings = *gapReadings;
                cell.gapMeanDb = *mean;
                cell.gapSdDb = *sd;
            }
        }
        table.setCell(row, column, cell);
    }
    return made;
}

Result<CorrectionTable> loadCorrectionFile(const std::string &path)
{
    Result<std::string> text = readTextFile(path, kMaxCorrectionFileBytes);
    if (!text)
        return Error{text.error()};
    Result<CorrectionTable> table = parseCorrectionJson(*text);
    if (!table)
        return Error{path + ": " + table.error()};
    return table;
}

std::optional<Error> saveCorrectionFile(const CorrectionTable &table, const std::string &path, const OutputRules &rules)
{
    return writeWholeFile(path, formatCorrectionJson(table), rules);
}

} // namespace reloki
