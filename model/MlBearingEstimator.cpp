#include "MlBearingEstimator.h"

#include "Direction.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace reloki {

namespace {

// 2048 directions, about 4.5 deg apart: the nearest one is within about
// 2.6 deg of any peak, well inside the basin of a peak for baselines up to
// a wavelength or two, where the lobes are 10 deg wide or more.
constexpr std::size_t kGridSize = 2048;
// Enough neighbours that a grid point beaten by none of them is a peak of
// the sampled likelihood, not a point on a ridge.
constexpr std::size_t kNeighbourCount = 8;
// Grid peaks refined: the best, and rivals for the ambiguity test.
constexpr std::size_t kMaxCandidates = 4;
// Grid peaks this far (in J) below the best are not refined: their
// likelihood is hopelessly lower for any noise a board shows.
constexpr double kCandidateMarginJ = 1.5;
// An alias's measured log-likelihood margin is its separation plus noise;
// noise adds 10 more nats with a probability of about e^-10.
const double kAliasSearchMargin = std::log(kAmbiguityLikelihoodRatio) + 10.0;
constexpr int kMaxNewtonIterations = 30;
constexpr double kMaxStepRad = 0.2;
constexpr double kConvergedStepRad = 1e-10;

using Vector2 = Eigen::Vector2d;
using Matrix2 = Eigen::Matrix2d;
using Tangent = Eigen::Matrix<double, 3, 2>;

// The Fibonacci grid and each point's nearest neighbours: the same for
// every geometry, so built once.
struct FibonacciGrid {
    std::vector<Eigen::Vector3d> directions;
    std::vector<std::array<std::uint16_t, kNeighbourCount>> neighbours;
};

FibonacciGrid buildFibonacciGrid()
{
    FibonacciGrid grid;
    grid.directions.resize(kGridSize);
    const double goldenAngle = kPi * (3.0 - std::sqrt(5.0));
    for (std::size_t i = 0; i < kGridSize; ++i) {
        const double z = 1.0 - (2.0 * static_cast<double>(i) + 1.0) / static_cast<double>(kGridSize);
        const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
        const double phi = goldenAngle * static_cast<double>(i);
        grid.directions[i] = {r * std::cos(phi), r * std::sin(phi), z};
    }
    // The points are ordered by z, so the near ones sit in an index window:
    // about 2.5 mean spacings around a point span this many indices.
    const double spacing = std::sqrt(4.0 * kPi / static_cast<double>(kGridSize));
    const auto window = static_cast<std::ptrdiff_t>(std::ceil(2.5 * spacing * static_cast<double>(kGridSize) / 2.0));
    grid.neighbours.resize(kGridSize);
    for (std::size_t i = 0; i < kGridSize; ++i) {
        std::array<std::pair<double, std::uint16_t>, kNeighbourCount> nearest;
        nearest.fill({-2.0, static_cast<std::uint16_t>(i)});
        const auto centre = static_cast<std::ptrdiff_t>(i);
        const std::ptrdiff_t first = std::max<std::ptrdiff_t>(0, centre - window);
        const std::ptrdiff_t last =
            std::min<std::ptrdiff_t>(static_cast<std::ptrdiff_t>(kGridSize) - 1, centre + window);
        for (std::ptrdiff_t j = first; j <= last; ++j) {
            if (j == centre)
                continue;
            const double closeness = grid.directions[i].dot(grid.directions[static_cast<std::size_t>(j)]);
            if (closeness <= nearest.back().first)
                continue;
            nearest.back() = {closeness, static_cast<std::uint16_t>(j)};
            std::sort(nearest.begin(), nearest.end(), [](const auto &a, const auto &b) { return a.first > b.first; });
        }
        for (std::size_t k = 0; k < kNeighbourCount; ++k)
            grid.neighbours[i][k] = nearest[k].second;
    }
    return grid;
}

const FibonacciGrid &fibonacciGrid()
{
    static const FibonacciGrid grid = buildFibonacciGrid();
    return grid;
}

// J(u) = sum_p cos(dPhi_p - g_p . u) and its derivatives in the tangent
// plane, for u(d) = (u + E d) / |u + E d|.
struct LocalFit {
    double score = 0.0;
    Vector2 gradient = Vector2::Zero();
    Matrix2 hessian = Matrix2::Zero();
    Matrix2 information = Matrix2::Zero(); ///< sum a a^T: J's curvature without noise
    Tangent basis;
};

LocalFit fitAt(const Eigen::Vector3d &u, const std::array<double, kPairCount> &phaseDifference,
               const std::array<Eigen::Vector3d, kPairCount> &wavevectors)
{
    LocalFit fit;
    fit.basis = azElTangentBasis(u);
    double radialCurvature = 0.0;
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        const double along = wavevectors[pair].dot(u);
        const double residual = phaseDifference[pair] - along;
        const double c = std::cos(residual);
        const double s = std::sin(residual);
        const Vector2 a = fit.basis.transpose() * wavevectors[pair];
        fit.score += c;
        fit.gradient += s * a;
        fit.hessian -= c * a * a.transpose();
        fit.information += a * a.transpose();
        // Staying on the sphere bends u back by -|d|^2 u / 2.
        radialCurvature += s * along;
    }
    fit.hessian -= radialCurvature * Matrix2::Identity();
    return fit;
}

Eigen::Vector3d moveOnSphere(const Eigen::Vector3d &u, const Tangent &basis, const Vector2 &step)
{
    return (u + basis * step).normalized();
}

struct Peak {
    Eigen::Vector3d direction;
    LocalFit fit;
};

// Newton ascent of J from a grid peak; a Gauss-Newton step where J is not
// concave, a halved step where a step would lose ground.
Peak refinePeak(Eigen::Vector3d u, const std::array<double, kPairCount> &phaseDifference,
                const std::array<Eigen::Vector3d, kPairCount> &wavevectors)
{
    LocalFit fit = fitAt(u, phaseDifference, wavevectors);
    for (int iteration = 0; iteration < kMaxNewtonIterations; ++iteration) {
        Vector2 step;
        const bool concave = fit.hessian(0, 0) < 0.0 && fit.hessian.determinant() > 0.0;
        if (concave) {
            step = -fit.hessian.inverse() * fit.gradient;
        } else if (fit.information.determinant() > 0.0) {
            step = fit.information.inverse() * fit.gradient;
        } else {
            step = fit.gradient;
        }
        const double length = step.norm();
        if (!std::isfinite(length))
            break;
        if (length > kMaxStepRad)
            step *= kMaxStepRad / length;
        bool moved = false;
        for (int halving = 0; halving < 12; ++halving) {
            const Eigen::Vector3d candidate = moveOnSphere(u, fit.basis, step);
            LocalFit next = fitAt(candidate, phaseDifference, wavevectors);
            if (next.score >= fit.score - 1e-14) {
                u = candidate;
                fit = next;
                moved = true;
                break;
            }
            step *= 0.5;
        }
        if (!moved || step.norm() < kConvergedStepRad)
            break;
    }
    return {u, fit};
}

// log-likelihood of a peak with noise sigma: |sum_n exp(i r_n)| / sigma^2.
double logLikelihood(double score, double sigma)
{
    return std::sqrt(std::max(0.0, 4.0 + 2.0 * score)) / (sigma * sigma);
}

// Coarse search: cos(dPhi - t) = cos dPhi cos t + sin dPhi sin t, a few
// multiply-adds per grid direction. `cosines` and `sines` are the grid's
// steering terms, pair-major.
void scoreGrid(const std::vector<float> &cosines, const std::vector<float> &sines,
               const std::array<float, kPairCount> &measuredCos, const std::array<float, kPairCount> &measuredSin,
               std::array<float, kGridSize> &scores)
{
    scores.fill(0.0f);
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        const float *pairCosines = cosines.data() + pair * kGridSize;
        const float *pairSines = sines.data() + pair * kGridSize;
        const float c = measuredCos[pair];
        const float s = measuredSin[pair];
        for (std::size_t g = 0; g < kGridSize; ++g)
            scores[g] += c * pairCosines[g] + s * pairSines[g];
    }
}

// The grid's local maxima near the best, best first; returns how many.
std::size_t gridPeaks(const std::array<float, kGridSize> &scores, std::array<std::size_t, kMaxCandidates> &candidates)
{
    const FibonacciGrid &grid = fibonacciGrid();
    const float bestScore = *std::max_element(scores.begin(), scores.end());
    std::array<float, kMaxCandidates> candidateScores{};
    std::size_t candidateCount = 0;
    const float floor = bestScore - static_cast<float>(kCandidateMarginJ);
    for (std::size_t g = 0; g < kGridSize; ++g) {
        const float score = scores[g];
        if (score < floor)
            continue;
        if (candidateCount == kMaxCandidates && score <= candidateScores[kMaxCandidates - 1])
            continue;
        bool isPeak = true;
        for (const std::uint16_t neighbour : grid.neighbours[g]) {
            if (scores[neighbour] > score) {
                isPeak = false;
                break;
            }
        }
        if (!isPeak)
            continue;
        std::size_t slot = std::min(candidateCount, kMaxCandidates - 1);
        while (slot > 0 && candidateScores[slot - 1] < score) {
            candidateScores[slot] = candidateScores[slot - 1];
            candidates[slot] = candidates[slot - 1];
            --slot;
        }
        candidateScores[slot] = score;
        candidates[slot] = g;
        candidateCount = std::min(candidateCount + 1, kMaxCandidates);
    }
    return candidateCount;
}

// Refines each grid peak, then keeps the distinct peaks, most likely
// first; returns how many.
std::size_t distinctPeaks(const std::array<std::size_t, kMaxCandidates> &candidates, std::size_t candidateCount,
                          const std::array<double, kPairCount> &phaseDifference,
                          const std::array<Eigen::Vector3d, kPairCount> &wavevectors,
                          std::array<Peak, kMaxCandidates> &peaks)
{
    const FibonacciGrid &grid = fibonacciGrid();
    for (std::size_t i = 0; i < candidateCount; ++i)
        peaks[i] = refinePeak(grid.directions[candidates[i]], phaseDifference, wavevectors);
    // An insertion sort of at most kMaxCandidates peaks (std::sort over part
    // of a fixed array trips GCC's -Warray-bounds in a release build).
    for (std::size_t i = 1; i < candidateCount; ++i)
        for (std::size_t j = i; j > 0 && peaks[j - 1].fit.score < peaks[j].fit.score; --j)
            std::swap(peaks[j - 1], peaks[j]);
    std::size_t distinctCount = 0;
    for (std::size_t i = 0; i < candidateCount; ++i) {
        bool distinct = true;
        for (std::size_t j = 0; j < distinctCount && distinct; ++j)
            distinct = greatCircleAngle(peaks[i].direction, peaks[j].direction) > kDistinctPeakRad;
        if (distinct)
            peaks[distinctCount++] = peaks[i];
    }
    return distinctCount;
}

// What the rivals of the best peak (peaks[0]) say: the odds they hold
// together, and whether one is an alias the array cannot tell apart.
struct Rivals {
    double odds = 0.0;
    bool ambiguous = false;
};

Rivals weighRivals(const std::array<Peak, kMaxCandidates> &peaks, std::size_t distinctCount, double sigma,
                   const std::array<Eigen::Vector3d, kPairCount> &wavevectors)
{
    const Peak &best = peaks[0];
    const double bestLogLikelihood = logLikelihood(best.fit.score, sigma);
    Rivals rivals;
    std::array<double, kPairCount> bestPattern{};
    for (std::size_t pair = 0; pair < kPairCount; ++pair)
        bestPattern[pair] = wrapAngle(wavevectors[pair].dot(best.direction));
    for (std::size_t i = 1; i < distinctCount; ++i) {
        const double margin = bestLogLikelihood - logLikelihood(peaks[i].fit.score, sigma);
        rivals.odds += std::exp(-margin);
        if (margin > kAliasSearchMargin)
            continue; // so much less likely that it cannot be an alias seen through noise
        // Whether the array itself can tell the two apart: how well a
        // direction near the rival explains the phases the best direction
        // gives without noise. The measured ratio cannot decide it: noise
        // alone moves two aliases' likelihoods apart by about a unit of
        // log-likelihood either way (it goes into the confidence).
        const Peak alias = refinePeak(peaks[i].direction, bestPattern, wavevectors);
        if (greatCircleAngle(alias.direction, best.direction) <= kDistinctPeakRad)
            continue; // no alias there: the climb led back to the best
        const double separation =
            logLikelihood(static_cast<double>(kPairCount), sigma) - logLikelihood(alias.fit.score, sigma);
        rivals.ambiguous = rivals.ambiguous || separation < std::log(kAmbiguityLikelihoodRatio);
    }
    return rivals;
}

// The negative log-likelihood -|S| / sigma^2, |S| = sqrt(4 + 2 J), has
// the Hessian -H_J / (|S| sigma^2) at a peak; its inverse is the
// covariance in the (azimuth, elevation) tangent basis, and azimuth
// moves 1 / cos(el) times faster than the tangent there. Zero where the
// peak is not one.
Matrix2 azElCovariance(const Peak &best, double sigma, double elevationRad)
{
    const Matrix2 curvature = -best.fit.hessian;
    const double magnitude = std::sqrt(std::max(0.0, 4.0 + 2.0 * best.fit.score));
    if (!(curvature(0, 0) > 0.0 && curvature.determinant() > 0.0 && magnitude > 0.0))
        return Matrix2::Zero();
    const Matrix2 tangentCovariance = sigma * sigma * magnitude * curvature.inverse();
    const double cosEl = std::max(std::cos(elevationRad), 1e-9);
    const Eigen::DiagonalMatrix<double, 2> toAzEl(1.0 / cosEl, 1.0);
    return toAzEl * tangentCovariance * toAzEl;
}

} // namespace

struct MlBearingEstimator::Steering {
    // cos and sin of g_p . u_g, pair-major: [pair * kGridSize + g]. Floats:
    // the coarse search only ranks directions; the refinement is in double.
    std::vector<float> cosines;
    std::vector<float> sines;
};

std::size_t MlBearingEstimator::gridSize() { return kGridSize; }

MlBearingEstimator::MlBearingEstimator(const ArrayGeometry &geometry, const EstimatorConfig &config,
                                       const MlOptions &options)
    : m_geometry(geometry), m_config(config), m_options(options)
{
    const double k = m_geometry.carrier().wavenumber();
    for (std::size_t pair = 0; pair < kPairCount; ++pair)
        m_pairWavevectors[pair] = k * m_geometry.baselines().row(static_cast<Eigen::Index>(pair)).transpose();

    const FibonacciGrid &grid = fibonacciGrid();
    auto steering = std::make_shared<Steering>();
    steering->cosines.resize(kPairCount * kGridSize);
    steering->sines.resize(kPairCount * kGridSize);
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        for (std::size_t g = 0; g < kGridSize; ++g) {
            const double phase = m_pairWavevectors[pair].dot(grid.directions[g]);
            steering->cosines[pair * kGridSize + g] = static_cast<float>(std::cos(phase));
            steering->sines[pair * kGridSize + g] = static_cast<float>(std::sin(phase));
        }
    }
    m_steering = std::move(steering);
}

BearingEstimate MlBearingEstimator::estimate(const std::array<double, kAntennaCount> &phi) const
{
    BearingEstimate result;
    for (const double phase : phi) {
        if (!std::isfinite(phase)) {
            result.status = BearingStatus::BadInput;
            return result;
        }
    }

    const double k = m_geometry.carrier().wavenumber();
    std::array<double, kPairCount> phaseDifference{};
    std::array<float, kPairCount> measuredCos{};
    std::array<float, kPairCount> measuredSin{};
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        const AntennaPair &ids = kAntennaPairs[pair];
        phaseDifference[pair] = wrapAngle(phi[ids.n] - phi[ids.o] + m_config.biasRad[pair]);
        if (!std::isfinite(phaseDifference[pair])) { // a bias that is not a number
            result.status = BearingStatus::BadInput;
            return result;
        }
        measuredCos[pair] = static_cast<float>(std::cos(phaseDifference[pair]));
        measuredSin[pair] = static_cast<float>(std::sin(phaseDifference[pair]));
        PairRow &row = result.rows[pair];
        row.phaseDifferenceRad = phaseDifference[pair];
        const double length = m_geometry.baselineLengths()(static_cast<Eigen::Index>(pair));
        row.sinIncidence = std::clamp(phaseDifference[pair] / (k * length), -1.0, 1.0);
        row.state = RowState::Used;
    }
    result.mask = static_cast<std::uint8_t>((1u << kPairCount) - 1u);

    std::array<float, kGridSize> scores;
    scoreGrid(m_steering->cosines, m_steering->sines, measuredCos, measuredSin, scores);
    std::array<std::size_t, kMaxCandidates> candidates{};
    const std::size_t candidateCount = gridPeaks(scores, candidates);
    std::array<Peak, kMaxCandidates> peaks;
    const std::size_t distinctCount =
        distinctPeaks(candidates, candidateCount, phaseDifference, m_pairWavevectors, peaks);

    const Peak &best = peaks[0];
    const double sigma = m_options.phaseNoiseRad;
    const Rivals rivals = weighRivals(peaks, distinctCount, sigma, m_pairWavevectors);

    result.direction = best.direction;
    result.azEl = azElFromDirection(best.direction);
    result.confidence = 1.0 / (1.0 + rivals.odds);
    for (std::size_t pair = 0; pair < kPairCount; ++pair)
        result.rows[pair].residual = wrapAngle(phaseDifference[pair] - m_pairWavevectors[pair].dot(best.direction));

    result.covariance = azElCovariance(best, sigma, result.azEl.elevation);

    result.status = rivals.ambiguous ? BearingStatus::Ambiguous : BearingStatus::Ok;
    return result;
}

} // namespace reloki
