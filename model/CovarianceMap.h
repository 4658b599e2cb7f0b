#pragma once

// The covariance map of a pan/tilt sweep (pdoa-math.md, "Covariance map";
// the paper's eq. 7) and the comparison of two maps cell by cell.

#include <Eigen/Core>

#include <cstddef>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace reloki {

/// A sweep cell as the rig set it: the true range and the direction of the
/// source in the receiver's board frame (pdoa-math.md: pan is the azimuth,
/// tilt the elevation).
struct SweepCellTruth {
    double rangeM = 0.0;
    double panDeg = 0.0;
    double tiltDeg = 0.0;

    /// range * u(az = pan, el = tilt): where the source truly is.
    Eigen::Vector3d position() const;
    bool operator==(const SweepCellTruth &) const = default;
};

/// Cells in the order a sweep visits them: range, then tilt, then pan.
struct SweepCellOrder {
    bool operator()(const SweepCellTruth &a, const SweepCellTruth &b) const;
};

/// The figures of one cell. Every reading counts in `readings`; those
/// without a position (no bearing, failed ranging) also in `noBearing`.
/// The errors are over the readings with a position and absent without
/// any. Angles in degrees, errors wrapped to (-180, 180].
struct CellFigures {
    SweepCellTruth cell;
    int readings = 0;
    int noBearing = 0;
    /// Mean of the signed azimuth and elevation errors (estimate - truth).
    std::optional<double> azErrDeg;
    std::optional<double> elErrDeg;
    /// Mean great-circle angle between the estimated and the true direction.
    std::optional<double> gcErrDeg;
    /// Means of the absolute azimuth and elevation errors (these do not
    /// cancel where the errors scatter both ways).
    std::optional<double> azAbsErrDeg;
    std::optional<double> elAbsErrDeg;
    /// det(Cov_e + Cov_s) in m^6. The sample covariance needs two readings
    /// with a position: with fewer it is undefined, and so is this.
    std::optional<double> detCov;
    /// log10 of detCov; absent also when detCov is 0.
    std::optional<double> log10DetCov;

    int withPosition() const { return readings - noBearing; }
};

/// The figures of one cell from the positions of its readings (metres, in
/// the receiver's frame) and the count of readings without one.
CellFigures computeCellFigures(const SweepCellTruth &cell, std::span<const Eigen::Vector3d> positions, int noBearing);

/// The readings of a map's cells: those with a position and those without a bearing.
struct MapReadingCounts {
    int withPosition = 0;
    int noBearing = 0;
};
MapReadingCounts countMapReadings(std::span<const CellFigures> cells);

/// The readings of a sweep grouped per cell, and their figures. A cell the
/// sweep visited without a single reading is added with addCell() and
/// shows as empty (readings 0, every figure absent).
class CovarianceMap {
public:
    void addCell(const SweepCellTruth &cell);
    /// One reading of `cell`: its estimated position, or nullopt without a
    /// bearing. A position that is not finite, or at the origin (no
    /// direction), counts as no bearing.
    void addReading(const SweepCellTruth &cell, const std::optional<Eigen::Vector3d> &position);

    std::size_t cellCount() const { return m_cells.size(); }
    std::size_t readingCount() const { return m_readings; }
    /// Every cell's figures in sweep order (SweepCellOrder).
    std::vector<CellFigures> figures() const;

private:
    struct Readings {
        std::vector<Eigen::Vector3d> positions;
        int noBearing = 0;
    };
    Readings &cellReadings(const SweepCellTruth &cell);

    std::map<SweepCellTruth, Readings, SweepCellOrder> m_cells;
    std::size_t m_readings = 0;
};

/// The paper's comparison of two arrays per cell (pdoa-math.md):
/// E = |az err| + |el err|, D = E_A - E_B; A better (green) when
/// D < -10 deg, B better (red) when D > 10 deg, comparable (yellow)
/// otherwise. A cell that either map lacks, or where either has no
/// reading with a position, cannot be compared (none).
enum class CellClass { Green, Yellow, Red, None };

std::string_view cellClassName(CellClass cellClass);

inline constexpr double kComparableWithinDeg = 10.0;

struct CellComparison {
    SweepCellTruth cell;
    std::optional<CellFigures> a;
    std::optional<CellFigures> b;
    std::optional<double> errorADeg;     ///< E_A
    std::optional<double> errorBDeg;     ///< E_B
    std::optional<double> differenceDeg; ///< D = E_A - E_B
    CellClass cellClass = CellClass::None;
};

struct MapComparison {
    /// The cells of both maps (their union) in sweep order.
    std::vector<CellComparison> cells;
    int green = 0;
    int yellow = 0;
    int red = 0;
    int none = 0;
};

MapComparison compareMaps(std::span<const CellFigures> a, std::span<const CellFigures> b);

/// The CSV contract of `reloki covmap` (docs/cli.md): these columns in
/// this order, one row per cell in sweep order.
inline constexpr std::string_view kCovarianceMapHeader =
    "range_m,pan_deg,tilt_deg,n,n_no_bearing,az_err_deg,el_err_deg,gc_err_deg,det_cov,log10_det_cov,"
    "az_abs_err_deg,el_abs_err_deg";
/// A row without the newline; absent figures are empty fields, numbers the
/// shortest text that reads back as the same double.
std::string formatCellFiguresCsv(const CellFigures &figures);

/// The CSV of `reloki covmap-compare`: the cell, both maps' counts and
/// errors, E_A, E_B, D and the class.
inline constexpr std::string_view kMapComparisonHeader =
    "range_m,pan_deg,tilt_deg,a_n,a_n_no_bearing,a_az_err_deg,a_el_err_deg,b_n,b_n_no_bearing,b_az_err_deg,"
    "b_el_err_deg,e_a_deg,e_b_deg,d_deg,class";
std::string formatCellComparisonCsv(const CellComparison &comparison);

} // namespace reloki
