// Learning a correction table from readings of known direction, the
// likelihood of a reading under it, and the corrected estimate.

#include "CorrectionTable.h"

#include "Angles.h"
#include "CorrectionStatistics.h"
#include "Direction.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>

namespace reloki {

double correction::concentrationOfSpread(double spreadRad)
{
    const double r = std::exp(-0.5 * spreadRad * spreadRad);
    if (r < 0.53) {
        const double cube = r * r * r;
        return 2.0 * r + cube + 5.0 * cube * r * r / 6.0;
    }
    if (r < 0.85)
        return -0.4 + 1.39 * r + 0.43 / (1.0 - r);
    return 1.0 / (r * r * r - 4.0 * r * r + 3.0 * r);
}

namespace {

// I0(kappa) = sum_k q^k / (k!)^2 with q = kappa^2 / 4; these are the
// 1 / (k!)^2. 48 terms reach 1e-17 of the sum for kappa up to 30.
constexpr std::size_t kI0SeriesTerms = 48;
constexpr std::array<double, kI0SeriesTerms> kI0SeriesCoefficients = [] {
    std::array<double, kI0SeriesTerms> coefficients{};
    double factorial = 1.0;
    for (std::size_t k = 0; k < kI0SeriesTerms; ++k) {
        factorial *= k > 0 ? static_cast<double>(k) : 1.0;
        coefficients[k] = 1.0 / (factorial * factorial);
    }
    return coefficients;
}();

// Above this I0's asymptotic form is well within 1e-4.
constexpr double kI0SeriesLimit = 30.0;

} // namespace

double correction::summedLogVonMisesNormalisers(const std::array<double, kPairCount> &kappa)
{
    // One log of a product, where the likelihood took one per pair: each
    // pair puts in 2 pi I0(kappa) from the series (its kappa taken off
    // after the log), or 2 pi I0(kappa) e^-kappa from the asymptotic form.
    std::array<double, kPairCount> quarter{};
    double largestInSeries = 0.0;
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        const bool series = kappa[pair] <= kI0SeriesLimit;
        quarter[pair] = series ? 0.25 * kappa[pair] * kappa[pair] : 0.0;
        largestInSeries = std::max(largestInSeries, series ? kappa[pair] : 0.0);
    }
    // As many terms as the largest concentration needs (the series of a
    // smaller one has converged by then): Horner's rule, the six pairs in
    // step so that their chains run side by side.
    const std::size_t terms = std::min(kI0SeriesTerms, 15 + static_cast<std::size_t>(1.1 * largestInSeries));
    std::array<double, kPairCount> sum{};
    sum.fill(kI0SeriesCoefficients[terms - 1]);
    for (std::size_t k = terms - 1; k-- > 0;) {
        for (std::size_t pair = 0; pair < kPairCount; ++pair)
            sum[pair] = sum[pair] * quarter[pair] + kI0SeriesCoefficients[k];
    }
    double product = 1.0;
    double kappaInSeries = 0.0;
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        if (kappa[pair] <= kI0SeriesLimit) {
            product *= 2.0 * kPi * sum[pair];
            kappaInSeries += kappa[pair];
        } else {
            product *= std::sqrt(2.0 * kPi / kappa[pair]) * (1.0 + 1.0 / (8.0 * kappa[pair]));
        }
    }
    return std::log(product) - kappaInSeries;
}

double correction::gapFloor(double sdDb) { return std::log(std::max(sdDb, kMinGapSdDb)); }

using correction::concentrationOfSpread;
using correction::gapFloor;
using correction::kMinGapSdDb;
using correction::kMinSpreadRad;
using correction::summedLogVonMisesNormalisers;

namespace {

double gapTerm(double gapDb, double meanDb, double sdDb)
{
    const double sd = std::max(sdDb, kMinGapSdDb);
    const double z = (gapDb - meanDb) / sd;
    return 0.5 * z * z + gapFloor(sdDb);
}

} // namespace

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
        const auto at = table.nearestNode(u);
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
            const auto at = table.nodeIndex(row, column);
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

std::array<double, kPairCount> CorrectionTable::rawDifferences(const std::array<double, kAntennaCount> &phases) const
{
    std::array<double, kPairCount> raw{};
    for (std::size_t pair = 0; pair < kPairCount; ++pair)
        raw[pair] = phases[kAntennaPairs[pair].n] - phases[kAntennaPairs[pair].o];
    return raw;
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
    std::array<double, kPairCount> kappa{};
    std::array<double, kPairCount> residual{};
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        kappa[pair] = concentrationOfSpread(here.spreadRad[pair]);
        residual[pair] = raw[pair] - m_wavenumber * m_baselines[pair].dot(unit) - here.errorRad[pair];
    }
    const std::array<double, kPairCount> cosine = vectorisableCos(residual);
    double phase = 0.0;
    for (std::size_t pair = 0; pair < kPairCount; ++pair)
        phase += kappa[pair] * (1.0 - cosine[pair]);
    phase += summedLogVonMisesNormalisers(kappa);
    const bool gap = gapDb && std::isfinite(*gapDb) && here.hasGap;
    return 0.5 * phase + (gap ? gapTerm(*gapDb, here.gapMeanDb, here.gapSdDb) : 0.0);
}

// The node search is the largest part of a corrected estimate's
// arithmetic. Where the processor has AVX2, a clone of it takes four nodes
// per instruction where SSE2 takes two (the program picks the clone when
// it loads). The "avx2" target leaves FMA out, so no multiply and add are
// fused: each node's cost is the same to the bit in either clone. GCC on
// x86-64 only, and not under a sanitizer (the clone is chosen before its
// runtime starts); elsewhere the one function as it is.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__) &&               \
    !defined(__SANITIZE_THREAD__)
#define RELOKI_NODE_SEARCH_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define RELOKI_NODE_SEARCH_CLONES
#endif

std::size_t CorrectionTable::nearestNode(const Eigen::Vector3d &unit) const
{
    const AzEl azEl = azElFromDirection(unit);
    const int row =
        std::clamp(static_cast<int>(std::lround((radToDeg(azEl.elevation) + 90.0) / m_stepDeg)), 0, m_rows - 1);
    const int column = static_cast<int>(std::lround((radToDeg(azEl.azimuth) + 180.0) / m_stepDeg)) % m_columns;
    return nodeIndex(row, column);
}

RELOKI_NODE_SEARCH_CLONES std::optional<CorrectionTable::Node>
CorrectionTable::bestMatchingNode(const std::array<double, kAntennaCount> &phases, std::optional<double> gapDb) const
{
    // Each pair's measured phasor e^(i (phi_n - phi_o)) from the antennas'
    // own: four sines and cosines where the pairs took six.
    std::array<std::complex<double>, kAntennaCount> antenna{};
    for (std::size_t n = 0; n < kAntennaCount; ++n)
        antenna[n] = std::polar(1.0, phases[n]);
    std::array<double, kPairCount> measuredRe{};
    std::array<double, kPairCount> measuredIm{};
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        const std::complex<double> measured =
            antenna[kAntennaPairs[pair].n] * std::conj(antenna[kAntennaPairs[pair].o]);
        measuredRe[pair] = measured.real();
        measuredIm[pair] = measured.imag();
    }
    const bool gap = gapDb && std::isfinite(*gapDb);
    const NodeTerms &nodes = m_nodeTerms;
    // Row-major over the nodes, as they are stored. An unused node costs
    // +inf, so it never beats the best so far (which starts at +inf).
    constexpr std::size_t kBlock = 64;
    std::array<double, kBlock> cost{};
    std::optional<std::size_t> best;
    double bestCost = std::numeric_limits<double>::infinity();
    auto search = [&](std::size_t begin, std::size_t end) {
        for (std::size_t start = begin; start < end; start += kBlock) {
            const std::size_t count = std::min(kBlock, end - start);
            for (std::size_t i = 0; i < count; ++i) {
                double phase = nodes.constant[start + i];
                for (std::size_t pair = 0; pair < kPairCount; ++pair)
                    phase -= measuredRe[pair] * nodes.weightedRe[pair][start + i] +
                             measuredIm[pair] * nodes.weightedIm[pair][start + i];
                cost[i] = phase;
            }
            if (gap) {
                // gapTerm, with the node's log of its deviation made once; a
                // node without a gap weighs it 0.
                for (std::size_t i = 0; i < count; ++i) {
                    const double z = (*gapDb - nodes.gapMeanDb[start + i]) * nodes.gapInverseSd[start + i];
                    cost[i] += nodes.gapWeight[start + i] * (0.5 * z * z + nodes.gapFloor[start + i]);
                }
            }
            for (std::size_t i = 0; i < count; ++i) {
                if (cost[i] < bestCost) {
                    bestCost = cost[i];
                    best = start + i;
                }
            }
        }
    };
    // A pole row's columns after the first hold no cell: the south pole's
    // node, then every row from the first above it to the north pole's
    // first column.
    const auto columns = static_cast<std::size_t>(m_columns);
    search(0, 1);
    search(columns, (static_cast<std::size_t>(m_rows) - 1) * columns + 1);
    if (!best)
        return std::nullopt;
    const int row = static_cast<int>(*best / columns);
    const int column = static_cast<int>(*best % columns);
    return Node{nodeDirection(row, column), nodeAzEl(row, column), m_cells[*best].errorRad};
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
    BearingEstimate uncorrected = estimate(phases);
    if (uncorrected.status == BearingStatus::BadInput)
        return uncorrected;
    // Every round's estimate is a candidate: where the table is steep (a
    // strong distortion), a later round can move away from a good one.
    std::optional<BearingEstimate> best;
    double bestCost = 0.0;
    // From the table's errors at a start: the start only corrects the
    // first round; each round's look-up both scores its estimate and
    // corrects the next round.
    auto refine = [&](std::array<double, kPairCount> error) {
        for (int round = 0; round < kCorrectionIterations; ++round) {
            std::array<double, kPairCount> removed{};
            for (std::size_t pair = 0; pair < kPairCount; ++pair)
                removed[pair] = wrapAngle(error[pair] + estimatorBiasRad[pair]);
            const std::array<double, kAntennaCount> terms = antennaTermsFromPairs(removed);
            std::array<double, kAntennaCount> corrected = phases;
            for (std::size_t n = 0; n < kAntennaCount; ++n)
                corrected[n] -= terms[n];
            BearingEstimate next = estimate(corrected);
            if (!next.hasBearing())
                return;
            const CorrectionTable::Description here = table.describeAt(next.azEl);
            error = here.errorRad;
            const double cost = table.negativeLogLikelihood(phases, gapDb, next.direction, here);
            if (!best || cost < bestCost) {
                best = std::move(next);
                bestCost = cost;
            }
        }
    };
    if (uncorrected.hasBearing())
        refine(table.pairErrorAt(uncorrected.azEl));
    if (const std::optional<CorrectionTable::Node> node = table.bestMatchingNode(phases, gapDb))
        refine(node->errorRad);
    return best ? *best : uncorrected;
}

BearingEstimate estimateWithCorrection(const CorrectionTable &table, const BearingEstimator &estimator,
                                       const std::array<double, kAntennaCount> &phases, std::optional<double> gapDb)
{
    return estimateWithCorrection(
        table, [&estimator](const std::array<double, kAntennaCount> &p) { return estimator.estimate(p); },
        estimator.config().biasRad, phases, gapDb);
}

} // namespace reloki
