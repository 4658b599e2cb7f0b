#pragma once

#include "ArrayGeometry.h"
#include "Carrier.h"
#include "DistortionField.h"
#include "Rng.h"
#include "RppTiming.h"
#include "SimWorld.h"

#include <Eigen/Core>

#include <array>
#include <cstdint>

namespace reloki::sim {

/// The receiving board's settings that change what it measures.
struct ReceiverSettings {
    Carrier carrier = *Carrier::forChannel(5);
    SwarmSettings swarm;
    int txAntenna = 3; ///< module used for the message and ranging phases (0-based)
    int antennaDelayDtu = 16436;
    double rangeOffsetM = 0.0;
};

enum class RppOutcome : std::uint8_t { Ok, FailedInit, FailedData, FailedRanging, FailedBearing };

/// One module's view of the bearing frame.
struct AntennaMeasurement {
    double phaseRad = 0.0;     ///< Phi_n = k p_n.u + theta + offset + distortion + noise (no SFD, unwrapped)
    double sfdRad = 0.0;       ///< this frame's SFD angle of the module; the CIR phase is phase + sfd
    double amplitude = 0.0;    ///< CIR magnitude at the first path (accumulator units)
    double firstPathTap = 0.0; ///< first-path position in the accumulator, in taps
    double firstPathPowerDbm = 0.0;
    double rxPowerDbm = 0.0;
    bool missed = false; ///< the module did not detect the first path (bearing failure)
};

/// Everything one receiver measured of one RPP, with the truth beside it.
struct RppMeasurement {
    RppOutcome outcome = RppOutcome::Ok;
    double rangeM = 0.0;
    std::array<AntennaMeasurement, kAntennaCount> antennas{};
    double trueRangeM = 0.0;
    Eigen::Vector3d trueDirection = Eigen::Vector3d::UnitX();
};

/// The physical truth of one simulated board and how it measures: the
/// antenna positions it was built with, per-antenna cable delays (the
/// fixed per-pair offsets calibration must find), per-module antenna
/// delays, its direction-dependent distortion, the link budget, phase and
/// range noise and reception loss. Qt-free; all randomness comes from the
/// Rng passed in, so one event's measurement is a function of its seed.
class RadioPhysics {
public:
    RadioPhysics(std::uint64_t seed, std::uint16_t boardId, ArrayKind arrayKind);

    RppMeasurement measure(const RelativeGeometry &geometry, const ReceiverSettings &settings, Rng &rng) const;

    ArrayKind arrayKind() const { return m_kind; }
    /// Where the antennas physically are (board frame, metres): built for
    /// channel 5 with spacing 0.95, whatever the channel in use.
    const ArrayGeometry::Positions &antennaPositionsM() const { return m_positions; }
    /// Phase each antenna's cable and trace add on `carrier` (2 pi f tau_n).
    std::array<double, kAntennaCount> antennaPhaseOffsetsRad(const Carrier &carrier) const;
    /// wrap(o_n - o_o) in pair order: what Phi_n - Phi_o carries on top of
    /// the ideal difference. A calibrated bias is the negative of this.
    std::array<double, kPairCount> pairOffsetsRad(const Carrier &carrier) const;
    const std::array<int, kAntennaCount> &antennaDelaysDtu() const { return m_antennaDelayDtu; }
    const DistortionField &distortion() const { return m_distortion; }

    /// Probability that an RPP at this range completes (before any timeout).
    static double receptionProbability(double rangeM, const SwarmSettings &swarm);
    /// Antenna gain against the elevation (dB): the pattern's null at +-90.
    static double antennaGainDb(const Eigen::Vector3d &unit);
    /// Mean received power of a clear line of sight at `rangeM` (dBm).
    static double meanRxPowerDbm(double rangeM);

private:
    ArrayKind m_kind;
    ArrayGeometry::Positions m_positions;
    std::array<double, kAntennaCount> m_cableDelayPs{};
    std::array<int, kAntennaCount> m_antennaDelayDtu{};
    DistortionField m_distortion;
};

} // namespace reloki::sim
