#pragma once

// The paper's findings on a covariance map (pdoa-math.md, "Numbers from the
// paper"), checked the same way on a map from `reloki covmap`'s CSV and on
// one the station's sweep wizard recorded: errors within 15 deg on average
// for elevations inside -60..60, large ones below -60 and near +90, and
// the RTA better than the orthogonal array at high elevations.

#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace reloki::test {

/// One cell of a map: where, and its mean absolute errors (absent without
/// a bearing).
struct FindingCell {
    double panDeg = 0.0;
    double tiltDeg = 0.0;
    std::optional<double> azAbsErrDeg, elAbsErrDeg, gcErrDeg;
};

/// Per tilt row, over every pan and range: the mean absolute errors.
struct TiltRowMeans {
    double az = 0, el = 0, gc = 0;
    int cells = 0;
};

/// The rows of a map. The paper leaves out the ground-plane spots of A4
/// (elevation -15..-45 near azimuth -30 and +60) when it says "in other
/// regions".
inline std::map<double, TiltRowMeans> tiltRowMeans(const std::vector<FindingCell> &cells)
{
    auto groundPlaneSpot = [](const FindingCell &cell) {
        return cell.tiltDeg >= -45.0 && cell.tiltDeg <= -15.0 &&
               (std::abs(cell.panDeg + 30.0) <= 15.0 || std::abs(cell.panDeg - 60.0) <= 15.0);
    };
    std::map<double, TiltRowMeans> byTilt;
    for (const FindingCell &cell : cells) {
        if (!cell.azAbsErrDeg || !cell.elAbsErrDeg || !cell.gcErrDeg || groundPlaneSpot(cell))
            continue;
        TiltRowMeans &means = byTilt[cell.tiltDeg];
        means.az += *cell.azAbsErrDeg;
        means.el += *cell.elAbsErrDeg;
        means.gc += *cell.gcErrDeg;
        ++means.cells;
    }
    for (auto &[tilt, means] : byTilt) {
        means.az /= means.cells;
        means.el /= means.cells;
        means.gc /= means.cells;
    }
    return byTilt;
}

/// Every finding the two maps (the paper's grid) miss, in words; empty when
/// they show all of them. `rtaAheadHigh`: also the RTA better than the
/// orthogonal array at +60..+90, which holds for some seeds and not all.
/// Prints the rows, so a run shows what it measured.
inline std::vector<std::string> papersFindingsMissed(const std::vector<FindingCell> &rtaCells,
                                                     const std::vector<FindingCell> &orthogonalCells, bool rtaAheadHigh)
{
    const std::map<double, TiltRowMeans> rta = tiltRowMeans(rtaCells);
    const std::map<double, TiltRowMeans> orthogonal = tiltRowMeans(orthogonalCells);
    std::vector<std::string> missed;
    auto row = [&](const std::map<double, TiltRowMeans> &rows, double tilt) -> const TiltRowMeans * {
        const auto it = rows.find(tilt);
        if (it == rows.end())
            missed.push_back("no tilt row " + std::to_string(tilt));
        return it == rows.end() ? nullptr : &it->second;
    };
    for (const auto &[tilt, means] : rta) {
        const auto other = orthogonal.find(tilt);
        std::printf("tilt %+5.0f: rta |az| %6.1f |el| %6.1f gc %6.1f   orthogonal |az| %6.1f |el| %6.1f gc %6.1f\n",
                    tilt, means.az, means.el, means.gc, other != orthogonal.end() ? other->second.az : NAN,
                    other != orthogonal.end() ? other->second.el : NAN,
                    other != orthogonal.end() ? other->second.gc : NAN);
    }
    for (const double tilt : {-45.0, -30.0, -15.0, 0.0, 15.0, 30.0, 45.0}) {
        if (const TiltRowMeans *means = row(rta, tilt); means && (means->az > 15.0 || means->el > 15.0))
            missed.push_back("rta at tilt " + std::to_string(tilt) + ": mean errors above 15 deg");
    }
    // Large errors below -60 (electronics in the path) and near +90 (the
    // antenna's null), for both arrays.
    for (const auto *rows : {&rta, &orthogonal}) {
        const TiltRowMeans *level = row(*rows, 0.0);
        for (const double tilt : {-90.0, -75.0, 75.0, 90.0}) {
            const TiltRowMeans *means = row(*rows, tilt);
            if (level && means && !(means->gc > 2.0 * level->gc))
                missed.push_back(std::string(rows == &rta ? "rta" : "orthogonal") + " at tilt " + std::to_string(tilt) +
                                 ": not twice the level error");
        }
    }
    if (rtaAheadHigh) {
        for (const double tilt : {60.0, 75.0, 90.0}) {
            const TiltRowMeans *a = row(rta, tilt);
            const TiltRowMeans *b = row(orthogonal, tilt);
            if (a && b && !(a->gc < b->gc))
                missed.push_back("at tilt " + std::to_string(tilt) + " the rta is not ahead");
        }
    }
    return missed;
}

} // namespace reloki::test
