#pragma once

// An independent, deliberately plain restatement of pdoa-math.md for tests:
// it shares no code with model/, so agreeing with it means the product
// follows the reference, not just itself.

#include <Eigen/Dense>

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace reference {

constexpr double kPi = 3.14159265358979323846;
constexpr double kC = 299792458.0;

inline double wavelength(int channel) { return kC / (channel == 9 ? 7987.2e6 : 6489.6e6); }

using Positions = std::array<Eigen::Vector3d, 4>;

inline Positions rta(double d)
{
    const double h = d * std::sqrt(2.0 / 3.0);
    const double r = d / std::sqrt(3.0);
    return {{{r, 0, -h / 4},
             {r * std::cos(2 * kPi / 3), r * std::sin(2 * kPi / 3), -h / 4},
             {r * std::cos(4 * kPi / 3), r * std::sin(4 * kPi / 3), -h / 4},
             {0, 0, 3 * h / 4}}};
}

inline Positions orthogonal(double d) { return {{{d, 0, 0}, {0, d, 0}, {0, 0, d}, {0, 0, 0}}}; }

struct Config {
    Positions positions;
    int channel = 5;
    bool paper = false;
    double thresholdDeg = 165;
    std::array<double, 6> biasDeg{};
};

struct Estimate {
    std::string mask;
    std::string status; // ok, too_few_rows, rank_deficient
    Eigen::Vector3d u = Eigen::Vector3d::Zero();
};

inline Estimate estimate(const Config &config, const std::array<double, 4> &phiDeg)
{
    const int pairs[6][2] = {{2, 1}, {3, 2}, {1, 3}, {4, 1}, {4, 2}, {4, 3}};
    const double lambda = wavelength(config.channel);
    const double k = 2 * kPi / lambda;
    Estimate result;
    std::vector<Eigen::RowVector3d> rows;
    std::vector<double> rhs;
    for (int p = 0; p < 6; ++p) {
        const int n = pairs[p][0] - 1;
        const int o = pairs[p][1] - 1;
        const Eigen::Vector3d b = config.positions[n] - config.positions[o];
        double dPhi = (phiDeg[n] - phiDeg[o] + config.biasDeg[p]) * kPi / 180.0;
        dPhi = std::fmod(dPhi, 2 * kPi);
        if (dPhi > kPi)
            dPhi -= 2 * kPi;
        if (dPhi <= -kPi)
            dPhi += 2 * kPi;
        const bool ambiguous = b.norm() > lambda / 2 * (1 + 1e-9);
        const bool used = !ambiguous && std::abs(dPhi) <= config.thresholdDeg * kPi / 180.0 + 1e-12;
        result.mask += used ? '1' : '0';
        if (!used)
            continue;
        const double s = config.paper ? std::sin(std::asin(dPhi / kPi) / 0.95)
                                      : std::max(-1.0, std::min(1.0, dPhi / (k * b.norm())));
        rows.push_back(b.normalized().transpose());
        rhs.push_back(s);
    }
    if (rows.size() < 3) {
        result.status = "too_few_rows";
        return result;
    }
    Eigen::MatrixXd a(static_cast<Eigen::Index>(rows.size()), 3);
    Eigen::VectorXd s(static_cast<Eigen::Index>(rows.size()));
    for (std::size_t i = 0; i < rows.size(); ++i) {
        a.row(static_cast<Eigen::Index>(i)) = rows[i];
        s(static_cast<Eigen::Index>(i)) = rhs[i];
    }
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(a);
    const Eigen::Vector3d v = a.completeOrthogonalDecomposition().pseudoInverse() * s;
    if (svd.singularValues()(2) <= 1e-6 * svd.singularValues()(0) || v.norm() == 0.0) {
        result.status = "rank_deficient";
        return result;
    }
    result.status = "ok";
    result.u = v.normalized();
    return result;
}

} // namespace reference
