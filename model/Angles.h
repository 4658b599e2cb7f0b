#pragma once

#include <array>
#include <cmath>
#include <cstddef>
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

/// The polynomial sum c[k] z^k, its even and odd terms each by Horner's
/// rule in z^2: two chains of half the length, which run side by side.
template <std::size_t N>
constexpr double evenOddHorner(const double (&c)[N], double z)
{
    const double z2 = z * z;
    std::size_t k = (N - 1) % 2 == 0 ? N - 1 : N - 2; // the highest even power
    double even = c[k];
    while (k >= 2) {
        k -= 2;
        even = even * z2 + c[k];
    }
    k = (N - 1) % 2 == 1 ? N - 1 : N - 2; // the highest odd power
    double odd = c[k];
    while (k >= 3) {
        k -= 2;
        odd = odd * z2 + c[k];
    }
    return even + z * odd;
}

/// atan2(y, x) of finite arguments, within two units in the last place of
/// std::atan2, with no branch and no library call, so that a loop of them
/// vectorises (the correction's look-up takes six at a time, where
/// std::atan2 was a sixth of its time). atan2(+-0, +-0) is +-0 or +-pi as
/// std::atan2 gives. The loops vectorise where a choice's both sides may
/// be evaluated and sqrt need not set errno (model/CMakeLists.txt).
inline double vectorisableAtan2(double y, double x)
{
    // The smaller of |x|, |y| over the larger is in [0, 1]; above
    // tan(pi/8) it is turned by -pi/4, so the polynomial's argument u is
    // within +-tan(pi/8), where atan(u) = u + u z R(z), z = u^2, and R is
    // the near-minimax polynomial of degree 10 below (Chebyshev nodes on
    // [0, tan^2(pi/8)]; 0.07 units in the last place).
    constexpr double kTanEighthTurn = 0.41421356237309504880;
    constexpr double kR[] = {-0.3333333333333333,  0.1999999999999552,  -0.14285714284666542, 0.11111111015256361,
                             -0.09090904578123903, 0.07692183190826087, -0.06664511447381948, 0.0585814891280221,
                             -0.0508544973794026,  0.03923165829558719, -0.01917688711906226};
    const double ax = std::fabs(x);
    const double ay = std::fabs(y);
    const double larger = ax < ay ? ay : ax;
    const double smaller = ax < ay ? ax : ay;
    const bool turned = smaller > kTanEighthTurn * larger;
    const double numerator = turned ? smaller - larger : smaller;
    const double denominator = turned ? smaller + larger : larger;
    // The divisor is chosen, not the quotient: a choice between quotients
    // is a branch to the compiler, since a division may trap.
    const double u = numerator / (denominator > 0.0 ? denominator : 1.0);
    const double z = u * u;
    const double r = evenOddHorner(kR, z);
    double angle = u + u * z * r;
    angle = turned ? angle + 0.25 * kPi : angle;
    angle = ax < ay ? 0.5 * kPi - angle : angle;
    angle = std::copysign(1.0, x) < 0.0 ? kPi - angle : angle; // signbit(x), which does not vectorise
    return std::copysign(angle, y);
}

/// vectorisableAtan2 of each (y[i], x[i]). Kept out of line: inlined into
/// a caller that has just summed the arrays, the compiler takes them
/// apart into scalars and the loop no longer vectorises.
template <std::size_t N>
[[gnu::noinline]] std::array<double, N> vectorisableAtan2(const std::array<double, N> &y,
                                                          const std::array<double, N> &x)
{
    std::array<double, N> angle{};
    for (std::size_t i = 0; i < N; ++i)
        angle[i] = vectorisableAtan2(y[i], x[i]);
    return angle;
}

/// cos(x) within 1e-15 of std::cos for |x| up to 1e5 (a value in [-1, 1]
/// beyond; NaN for NaN), with no branch and no library call, so that a
/// loop of them vectorises (the correction's likelihood takes six at a
/// time). It assumes round-to-nearest and no -ffast-math, which would fold
/// its rounding to whole turns away.
inline double vectorisableCos(double x)
{
    // x less the nearest whole turn (2 pi in two parts, the first with
    // the low bits clear so that its product with the count is exact),
    // then folded into [0, pi/2], where the Taylor series to x^22 is
    // within 2e-17.
    constexpr double kTurnHigh = 6.2831853069365025; // 33 significant bits
    constexpr double kTurnLow = 2.430840202602477e-10;
    constexpr double kHalfTurnHigh = 0.5 * kTurnHigh;
    constexpr double kHalfTurnLow = 0.5 * kTurnLow;
    constexpr double kRoundingShift = 6755399441055744.0; // 1.5 * 2^52: adding it rounds to a whole number
    constexpr double kInverseFactorials[] = {1.0,
                                             -1.0 / 2.0,
                                             1.0 / 24.0,
                                             -1.0 / 720.0,
                                             1.0 / 40320.0,
                                             -1.0 / 3628800.0,
                                             1.0 / 479001600.0,
                                             -1.0 / 87178291200.0,
                                             1.0 / 20922789888000.0,
                                             -1.0 / 6402373705728000.0,
                                             1.0 / 2432902008176640000.0,
                                             -1.0 / 1124000727777607680000.0};
    const double turns = (x * (1.0 / (2.0 * kPi)) + kRoundingShift) - kRoundingShift;
    const double reduced = std::fabs((x - turns * kTurnHigh) - turns * kTurnLow); // [0, pi] below 1e5
    const double within = reduced > kPi ? kPi : reduced;                          // so that a NaN stays NaN
    const bool far = within > 0.5 * kPi;
    const double folded = far ? (kHalfTurnHigh - within) + kHalfTurnLow : within; // cos(pi - a) = -cos(a)
    const double z = folded * folded;
    const double cosine = evenOddHorner(kInverseFactorials, z);
    return far ? -cosine : cosine;
}

/// vectorisableCos of each x[i], out of line as vectorisableAtan2's is.
template <std::size_t N>
[[gnu::noinline]] std::array<double, N> vectorisableCos(const std::array<double, N> &x)
{
    std::array<double, N> cosine{};
    for (std::size_t i = 0; i < N; ++i)
        cosine[i] = vectorisableCos(x[i]);
    return cosine;
}

} // namespace reloki
