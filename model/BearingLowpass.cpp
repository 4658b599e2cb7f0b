#include "BearingLowpass.h"

namespace reloki {

namespace {

// Two nearly opposite directions mixed half and half cancel: keep the old one.
constexpr double kShortestMixedNorm = 1e-9;

} // namespace

const Eigen::Vector3d &BearingLowpass::update(const Eigen::Vector3d &unitDirection, double alpha)
{
    if (!m_hasDirection || alpha >= 1.0) {
        m_direction = unitDirection;
    } else {
        const Eigen::Vector3d mixed = (1.0 - alpha) * m_direction + alpha * unitDirection;
        if (mixed.norm() > kShortestMixedNorm)
            m_direction = mixed.normalized();
    }
    m_hasDirection = true;
    return m_direction;
}

} // namespace reloki
