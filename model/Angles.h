#pragma once

#include <cmath>
#include <numbers>

namespace reloki {

inline constexpr double kPi = std::numbers::pi;

constexpr double degToRad(double deg) { return deg * (kPi / 180.0); }
constexpr double radToDeg(double rad) { return rad * (180.0 / kPi); }

/// Wraps an angle to (-pi, pi], the interval pdoa-math.md fixes for phase
/// differences.
inline double wrapAngle(double rad)
{
    if (rad > -kPi && rad <= kPi)
        return rad; // the common case, and remainder() is slow
    // Within a turn more either way (a difference of two wrapped angles),
    // one turn off is exact (Sterbenz) and what remainder() gives.
    if (rad > kPi && rad <= 9.0)
        return rad - 2.0 * kPi;
    if (rad <= -kPi && rad >= -9.0)
        return rad + 2.0 * kPi;
    double wrapped = std::remainder(rad, 2.0 * kPi); // [-pi, pi]
    if (wrapped <= -kPi)
        wrapped += 2.0 * kPi;
    return wrapped;
}

} // namespace reloki
