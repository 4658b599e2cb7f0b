#include "RadioPhysics.h"

#include "Angles.h"

#include <algorithm>
#include <cmath>

namespace reloki::sim {

namespace {

// Link budget (dBm): -79 at 1.5 m on a clear line of sight, path-loss
// exponent 2.2, 0.7 dB of shadowing per RPP and 0.3 dB per module.
constexpr double kRxAt1m5Dbm = -79.0;
constexpr double kPathLossExponent = 2.2;
constexpr double kShadowingDb = 0.7;
constexpr double kModuleSpreadDb = 0.3;
constexpr double kFirstPathBelowRxDb = 2.0; // a clear line of sight
// Thermal phase noise: 0.035 rad at the reference power, growing as the
// amplitude falls (sigma ~ 1 / sqrt(SNR)).
constexpr double kPhaseNoiseRefRad = 0.035;
constexpr double kPhaseNoiseRefDbm = -79.0;
constexpr double kMaxThermalNoiseRad = 1.5;
// Reception: certain to 7 m, half the RPPs at 8 m, none beyond 9 m (for
// the paper's radio settings), plus a small loss everywhere.
constexpr double kReceptionFullM = 7.0;
constexpr double kReceptionNoneM = 9.0;
constexpr double kBaseLoss = 0.003;
// TWR: about 10 cm of noise, growing a little with range, and 1% outliers
// that detect a late path (0.3 to 1.5 m long).
constexpr double kRangeNoiseM = 0.09;
constexpr double kRangeNoisePerM = 0.006;
constexpr double kOutlierChance = 0.01;
constexpr double kMetresPerDtu = 299'792'458.0 / (128.0 * 499.2e6); // 4.69 mm
constexpr int kNominalAntennaDelayDtu = 16436;
// CIR amplitude at the first path (accumulator units) at -81 dBm.
constexpr double kAmplitudeAt81Dbm = 9000.0;

double smoothstep(double edge0, double edge1, double x)
{
    const double t = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
}

} // namespace

RadioPhysics::RadioPhysics(std::uint64_t seed, std::uint16_t boardId, ArrayKind arrayKind)
    : m_kind(arrayKind), m_distortion(seed, boardId)
{
    const Carrier channel5 = *Carrier::forChannel(5);
    const double edge = kDefaultSpacingFactor * channel5.wavelength() / 2.0;
    m_positions = arrayKind == ArrayKind::Orthogonal ? ArrayGeometry::orthogonalPositions(edge)
                                                     : ArrayGeometry::rtaPositions(edge);

    Rng rng(Rng::mix({seed, boardId, 0x4857ull /* "HW" */}));
    // Cables and traces of slightly different length: +-8.5 ps is +-20 deg
    // of phase on channel 5.
    for (double &delay : m_cableDelayPs)
        delay = rng.uniform(-8.5, 8.5);
    // The ranging module (A4) is a few units off the nominal delay, which
    // gives the TWR its small positive bias; the others are less well tuned.
    for (std::size_t n = 0; n < kAntennaCount; ++n) {
        const bool ranging = n == kAntennaCount - 1;
        m_antennaDelayDtu[n] =
            kNominalAntennaDelayDtu + static_cast<int>(ranging ? rng.integer(5, 10) : rng.integer(-25, 25));
    }
}

std::array<double, kAntennaCount> RadioPhysics::antennaPhaseOffsetsRad(const Carrier &carrier) const
{
    std::array<double, kAntennaCount> offsets{};
    for (std::size_t n = 0; n < kAntennaCount; ++n)
        offsets[n] = wrapAngle(2.0 * kPi * carrier.frequencyHz * m_cableDelayPs[n] * 1e-12);
    return offsets;
}

std::array<double, kPairCount> RadioPhysics::pairOffsetsRad(const Carrier &carrier) const
{
    const std::array<double, kAntennaCount> o = antennaPhaseOffsetsRad(carrier);
    std::array<double, kPairCount> pairs{};
    for (std::size_t p = 0; p < kPairCount; ++p)
        pairs[p] = wrapAngle(o[kAntennaPairs[p].n] - o[kAntennaPairs[p].o]);
    return pairs;
}

double RadioPhysics::receptionProbability(double rangeM, const SwarmSettings &swarm)
{
    // More link margin moves the whole window out (same path-loss exponent).
    const double reach = std::pow(10.0, linkGainDb(swarm) / (10.0 * kPathLossExponent));
    const double loss =
        kBaseLoss + (1.0 - kBaseLoss) * smoothstep(kReceptionFullM * reach, kReceptionNoneM * reach, rangeM);
    return 1.0 - loss;
}

double RadioPhysics::antennaGainDb(const Eigen::Vector3d &u)
{
    // A vertical antenna: full gain at the horizon, -10 dB at the poles.
    const double horizontal = 1.0 - u.z() * u.z();
    return 10.0 * std::log10(0.1 + 0.9 * std::max(horizontal, 0.0));
}

double RadioPhysics::meanRxPowerDbm(double rangeM)
{
    return kRxAt1m5Dbm - 10.0 * kPathLossExponent * std::log10(std::max(rangeM, 0.05) / 1.5);
}

RppMeasurement RadioPhysics::measure(const RelativeGeometry &geometry, const ReceiverSettings &settings, Rng &rng) const
{
    RppMeasurement m;
    m.trueRangeM = geometry.rangeM;
    m.trueDirection = geometry.direction;
    const Eigen::Vector3d &u = geometry.direction;

    // Draw everything in a fixed order, whatever the outcome, so that the
    // numbers one RPP sees never depend on another's.
    const double receptionDraw = rng.uniform();
    const double phaseDraw = rng.uniform();
    if (receptionDraw >= receptionProbability(geometry.rangeM, settings.swarm)) {
        // Failure in any phase ends the transaction (the paper).
        m.outcome = phaseDraw < 0.40   ? RppOutcome::FailedInit
                    : phaseDraw < 0.60 ? RppOutcome::FailedData
                    : phaseDraw < 0.85 ? RppOutcome::FailedRanging
                                       : RppOutcome::FailedBearing;
    }

    const double k = settings.carrier.wavenumber();
    const DirectionalEffect effect = m_distortion.at(u, m_positions, k);
    const std::array<double, kAntennaCount> offsets = antennaPhaseOffsetsRad(settings.carrier);
    const double theta = rng.uniform(-kPi, kPi); // the shared clock's phase this frame
    const double rxCommon =
        meanRxPowerDbm(geometry.rangeM) + antennaGainDb(u) - effect.lossDb + rng.normal(0.0, kShadowingDb);
    // The accumulator window puts the first path near tap 745-749.
    const double firstPathCommon = rng.uniform(745.0, 749.0);
    const double gainDb = linkGainDb(settings.swarm);
    const std::size_t missedModule = static_cast<std::size_t>(rng.integer(0, kAntennaCount - 1));

    for (std::size_t n = 0; n < kAntennaCount; ++n) {
        AntennaMeasurement &a = m.antennas[n];
        a.rxPowerDbm = std::clamp(rxCommon + rng.normal(0.0, kModuleSpreadDb), -115.0, -55.0);
        a.firstPathPowerDbm =
            std::clamp(a.rxPowerDbm - kFirstPathBelowRxDb - effect.multipathDb + rng.normal(0.0, 0.4), -120.0, -55.0);
        // The preamble's processing gain lowers the phase noise for the same power.
        const double thermal =
            std::min(kMaxThermalNoiseRad,
                     kPhaseNoiseRefRad * std::pow(10.0, (kPhaseNoiseRefDbm - a.rxPowerDbm - gainDb) / 20.0));
        const double sigma = std::hypot(thermal, effect.extraNoiseRad);
        a.phaseRad = k * m_positions[n].dot(u) + theta + offsets[n] + effect.phaseRad[n] + rng.normal(0.0, sigma);
        a.sfdRad = rng.uniform(-kPi, kPi);
        a.amplitude =
            std::clamp(kAmplitudeAt81Dbm * std::pow(10.0, (a.firstPathPowerDbm + 81.0) / 20.0), 150.0, 30000.0);
        a.firstPathTap = firstPathCommon + rng.normal(0.0, 0.1);
    }
    if (m.outcome == RppOutcome::FailedBearing)
        m.antennas[missedModule].missed = true;

    // TWR from the ranging module's antenna.
    const std::size_t module = static_cast<std::size_t>(std::clamp(settings.txAntenna, 0, 3));
    const double antennaRange = (geometry.rangeM * u - m_positions[module]).norm();
    const double delayBias = (m_antennaDelayDtu[module] - settings.antennaDelayDtu) * kMetresPerDtu;
    const double noise = rng.normal(0.0, kRangeNoiseM + kRangeNoisePerM * geometry.rangeM);
    const double outlier = rng.chance(kOutlierChance) ? rng.uniform(0.3, 1.5) : 0.0;
    m.rangeM = std::max(0.0, antennaRange + delayBias + noise + outlier + settings.rangeOffsetM);
    return m;
}

} // namespace reloki::sim
