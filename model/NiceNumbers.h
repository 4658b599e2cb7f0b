#pragma once

#include <cmath>

namespace reloki {

// Round numbers for scales a reader takes in at a glance: 1, 2 or 5 times
// a power of ten (0.2, 0.5, 1, 2, 5, 10, ...), for chart ticks and the 3D
// view's enlargement.
namespace nice_numbers {

constexpr double kTolerance = 1e-9;

/// Whether `value` has round numbers about it: positive and finite.
inline bool hasRoundNeighbours(double value) { return value > 0.0 && std::isfinite(value); }

/// `value` (> 0) as a mantissa in [1, 10) times a power of ten, robust to
/// log10's rounding at exact powers.
struct Split {
    double mantissa;
    double decade;
};
inline Split split(double value)
{
    Split parts{0.0, std::pow(10.0, std::floor(std::log10(value)))};
    parts.mantissa = value / parts.decade;
    if (parts.mantissa >= 10.0 - kTolerance) {
        parts.mantissa /= 10.0;
        parts.decade *= 10.0;
    } else if (parts.mantissa < 1.0 - kTolerance) {
        parts.mantissa *= 10.0;
        parts.decade /= 10.0;
    }
    return parts;
}

} // namespace nice_numbers

/// The largest round number not above `value`; `value` itself when it is
/// not a positive finite number.
inline double niceNumberAtMost(double value)
{
    using namespace nice_numbers;
    if (!hasRoundNeighbours(value))
        return value;
    const auto [mantissa, decade] = split(value);
    return (mantissa >= 5.0 - kTolerance ? 5.0 : mantissa >= 2.0 - kTolerance ? 2.0 : 1.0) * decade;
}

/// The smallest round number not below `value`; `value` itself when it is
/// not a positive finite number.
inline double niceNumberAtLeast(double value)
{
    using namespace nice_numbers;
    if (!hasRoundNeighbours(value))
        return value;
    const auto [mantissa, decade] = split(value);
    const double round = mantissa <= 1.0 + kTolerance   ? 1.0
                         : mantissa <= 2.0 + kTolerance ? 2.0
                         : mantissa <= 5.0 + kTolerance ? 5.0
                                                        : 10.0;
    return round * decade;
}

} // namespace reloki
