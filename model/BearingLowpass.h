#pragma once

#include <Eigen/Core>

namespace reloki {

/// The board's per-neighbour low-pass filter (parameter
/// filter.lowpass_alpha): the new unit direction mixed into the filtered
/// one with weight alpha, then normalised; alpha 1 is no filtering. The
/// range is not filtered: the board reports r times the filtered
/// direction. Kept in the station for comparison with the tracker.
class BearingLowpass {
public:
    /// Mixes `unitDirection` in with weight `alpha` (the first direction,
    /// or any with alpha >= 1, is taken as it is); returns the filtered direction.
    const Eigen::Vector3d &update(const Eigen::Vector3d &unitDirection, double alpha);
    /// Forgets the filtered direction (the neighbour was lost).
    void reset() { m_hasDirection = false; }

    bool hasDirection() const { return m_hasDirection; }
    const Eigen::Vector3d &direction() const { return m_direction; }

private:
    bool m_hasDirection = false;
    Eigen::Vector3d m_direction = Eigen::Vector3d::UnitX();
};

} // namespace reloki
