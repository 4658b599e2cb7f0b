#pragma once

// The direction-dependent correction (docs/correction.md): a per-pair
// phase-error table over the sphere, learned from readings with known
// truth, kept in a file, and applied around any estimator that takes
// per-antenna phases.

#include "Angles.h"
#include "AntennaPairs.h"
#include "ArrayGeometry.h"
#include "BearingEstimator.h"
#include "BiasCalibration.h"
#include "Direction.h"
#include "OutputFile.h"
#include "Result.h"

#include <Eigen/Core>

#include <array>
#include <complex>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace reloki {

/// What a table was learned for: the array (kind and positions) and the
/// carrier. A table corrects only the array and channel it was learned on.
struct CorrectionTarget {
    ArrayKind kind = ArrayKind::Rta;
    ArrayGeometry::Positions positionsM{};
    int channel = 5;
    double frequencyHz = 6489.6e6;

    static CorrectionTarget of(const ArrayGeometry &geometry);
    /// Nullopt when `geometry` is this array on this carrier (positions
    /// within 0.1 mm), else a sentence naming both.
    std::optional<std::string> mismatch(const ArrayGeometry &geometry) const;
};

/// Per pair, the circular mean over a cell's readings of the error of the
/// raw phase difference, wrap(Phi_n - Phi_o) - k b_no . u_true (radians,
/// pair order), their circular standard deviation (how repeatable the
/// error is), and how many readings it has. And the cell's first-path gap
/// (firstPathGapDb): its mean and standard deviation over the readings that
/// had one, and how many did.
struct CorrectionCell {
    /// A table file of format version 1 holds no spread: every cell gets this.
    static constexpr double kDefaultSpreadRad = degToRad(10.0);

    std::array<double, kPairCount> errorRad{};
    std::array<double, kPairCount> spreadRad{kDefaultSpreadRad, kDefaultSpreadRad, kDefaultSpreadRad,
                                             kDefaultSpreadRad, kDefaultSpreadRad, kDefaultSpreadRad};
    int readings = 0;
    double gapMeanDb = 0.0;
    double gapSdDb = 0.0;
    int gapReadings = 0;
};

/// The board a table was learned on, as its board_info named it. The
/// distortion is the board's own: a table corrects that board, not another
/// with the same array.
struct CorrectionBoard {
    int id = 0;
    std::string usbSerial; ///< empty when the board did not say
    bool operator==(const CorrectionBoard &) const = default;

    /// Nullopt when a board of this USB serial number may use the table
    /// (the same serial, or either unknown), else a sentence naming both.
    std::optional<std::string> mismatch(int boardId, std::string_view boardSerial) const;
};

/// The first-path gap of one reading: the mean over the antennas of the
/// total received power less the first path's (dB). A clear line of sight
/// keeps the first path within a few dB of the total; where the board's
/// own structure is in the path, the first path is weaker (the DW1000's
/// line-of-sight indicator). Two directions whose phases look alike can
/// differ here. Nullopt when no antenna reports both powers as numbers.
std::optional<double> firstPathGapDb(const std::array<double, kAntennaCount> &rxPowerDbm,
                                     const std::array<double, kAntennaCount> &firstPathPowerDbm);

/// The table: an azimuth/elevation grid of `stepDeg` (it divides 180):
/// rows at elevation -90, -90 + step, ..., +90, columns at azimuth -180,
/// -180 + step, ..., 180 - step (azimuth +180 is column -180). Each pole
/// is one cell, whatever the azimuth. The errors hold the board's whole
/// per-pair error, its fixed offsets (what the bias calibration finds)
/// included, so the table does not depend on the biases in force.
class CorrectionTable {
public:
    static constexpr double kDefaultStepDeg = 15.0;
    /// A cell with fewer readings is not used (its neighbours are).
    static constexpr int kDefaultMinReadings = 5;

    /// An empty table (no cell used: the correction is zero everywhere).
    static Result<CorrectionTable> empty(const CorrectionTarget &target, double stepDeg = kDefaultStepDeg,
                                         int minReadings = kDefaultMinReadings);
    /// Learns from readings with known directions (ranges pooled: the
    /// distortion is a function of the direction). Each reading goes to the
    /// grid node nearest its true direction. Readings with a phase that is
    /// not finite are skipped. Errors: a step that does not divide 180,
    /// a minimum below 1.
    static Result<CorrectionTable> learn(const ArrayGeometry &geometry, std::span<const CalibrationReading> readings,
                                         double stepDeg = kDefaultStepDeg, int minReadings = kDefaultMinReadings);

    const CorrectionTarget &target() const { return m_target; }
    /// The board the table was learned on; nullopt when the sweep did not
    /// say (or a file of format version 1 or 2).
    const std::optional<CorrectionBoard> &board() const { return m_board; }
    /// The USB serial of that board; empty when the table names none.
    std::string_view boardSerial() const { return m_board ? std::string_view(m_board->usbSerial) : std::string_view(); }
    void setBoard(std::optional<CorrectionBoard> board) { m_board = std::move(board); }
    double stepDeg() const { return m_stepDeg; }
    int minReadings() const { return m_minReadings; }
    int rows() const { return m_rows; }       ///< elevation rows, poles included
    int columns() const { return m_columns; } ///< azimuth columns
    /// The node's elevation and azimuth in degrees (poles: azimuth 0).
    double elevationDeg(int row) const;
    double azimuthDeg(int column) const;
    bool isPole(int row) const { return row == 0 || row == m_rows - 1; }
    /// The cell at a node (at a pole every column is the same cell).
    const CorrectionCell &cell(int row, int column) const;
    void setCell(int row, int column, const CorrectionCell &cell);
    /// Where a node's cell is in the row-major list of rows() * columns()
    /// cells (at a pole every column is column 0's).
    std::size_t nodeIndex(int row, int column) const;
    /// Readings in all cells.
    long long readingCount() const;
    /// Cells with at least one reading, and those with minReadings (used).
    struct CellCounts {
        int withReadings = 0;
        int used = 0;
    };
    CellCounts cellCounts() const;

    /// The per-pair error at a direction: bilinear on the grid between the
    /// four surrounding nodes, as unit phasors (so it wraps), azimuth wrapping
    /// across +-180, the poles one node each. Nodes with fewer than
    /// minReadings readings drop out and the others are reweighted; with
    /// none of the four, zero.
    std::array<double, kPairCount> pairErrorAt(const Eigen::Vector3d &unit) const;
    /// The same at a direction's azimuth and elevation (an estimate has
    /// them at hand: they cost an atan2 and an asin to make again).
    std::array<double, kPairCount> pairErrorAt(const AzEl &direction) const;

    /// What the table says at a direction, interpolated as pairErrorAt
    /// interpolates: the errors, their spreads (grown where the four nodes
    /// disagree), and the gap's mean and standard deviation when the nodes
    /// have one.
    struct Description {
        std::array<double, kPairCount> errorRad{};
        std::array<double, kPairCount> spreadRad{};
        bool hasGap = false;
        double gapMeanDb = 0.0;
        double gapSdDb = 0.0;
    };
    Description describeAt(const Eigen::Vector3d &unit) const;
    Description describeAt(const AzEl &direction) const;

    /// How unlikely measured phases (and their first-path gap, when both
    /// the reading and the table have one) are for a source in direction
    /// `unit`, as the table describes that direction: the negative log
    /// likelihood, up to a constant, of von Mises pair errors about the
    /// table's errors with the table's spreads (half weight: six pairs carry
    /// three independent differences) and of a Gaussian gap about the
    /// table's mean. Lower is likelier; a repeatable direction must match
    /// closely, a noisy one may match loosely but pays for its spread.
    double negativeLogLikelihood(const std::array<double, kAntennaCount> &phases, std::optional<double> firstPathGapDb,
                                 const Eigen::Vector3d &unit) const;
    /// The same with `here` = describeAt(unit) already at hand.
    double negativeLogLikelihood(const std::array<double, kAntennaCount> &phases, std::optional<double> firstPathGapDb,
                                 const Eigen::Vector3d &unit, const Description &here) const;
    /// A grid node: its direction, as a vector and as azimuth and
    /// elevation, and its cell's errors (what describeAt gives there).
    struct Node {
        Eigen::Vector3d direction;
        AzEl azEl;
        std::array<double, kPairCount> errorRad{};
    };
    /// The used node that makes the reading likeliest (negativeLogLikelihood;
    /// nullopt for a table without a used node, or phases that are not
    /// finite): a start that does not depend on the uncorrected estimate,
    /// which a strong distortion can put far from the truth.
    std::optional<Node> bestMatchingNode(const std::array<double, kAntennaCount> &phases,
                                         std::optional<double> firstPathGapDb) const;

private:
    /// Node index and weight of the up to four nodes around a direction
    /// (bilinear weights; nodes below minReadings dropped, the rest
    /// renormalised). Returns how many were used.
    using Corners = std::array<std::pair<std::size_t, double>, 4>;
    int cornersAt(const AzEl &direction, Corners &corners) const;
    /// The corners' errors, weighted as unit phasors: their sum per pair
    /// (its length tells how far the corners agree) and its angle.
    struct WeightedErrors {
        std::array<double, kPairCount> errorRad{};
        std::array<double, kPairCount> length{};
    };
    WeightedErrors weightedErrors(const Corners &corners, int count) const;
    /// What a reading's likelihood at each node needs, one array per term
    /// over the nodes (indexed as m_cells): the search of every node
    /// (bestMatchingNode) runs down them a block at a time, so that the
    /// compiler takes several nodes per instruction. The phase part of a
    /// node's cost, half of sum kappa (1 - cos(raw - predicted)) plus the
    /// normalisers, is `constant` less the weighted phasors' dot products
    /// with the measured phasors: twelve products a node.
    struct NodeTerms {
        std::vector<unsigned char> used; ///< the cell has minReadings readings
        /// Half of the normalisers' sum and of the concentrations' sum; +inf
        /// where the cell is not used, so that it never wins.
        std::vector<double> constant;
        std::vector<double> gapWeight; ///< 1 where the cell has a gap, else 0
        std::vector<double> gapMeanDb;
        std::vector<double> gapInverseSd; ///< 1 / its deviation (at least correction::kMinGapSdDb)
        std::vector<double> gapFloor;     ///< its log: the least the gap's term adds
        /// Half the concentration times k b_no . u + error_no as a unit
        /// phasor (what a reading there is expected to measure), per pair.
        std::array<std::vector<double>, kPairCount> weightedRe;
        std::array<std::vector<double>, kPairCount> weightedIm;
        void resize(std::size_t nodes);
    };
    /// The node nearest a unit direction (rounded to the grid), whether used or not.
    std::size_t nearestNode(const Eigen::Vector3d &unit) const;

    CorrectionTable() = default;
    /// A node's azimuth and elevation (a pole's azimuth is 0), and its direction.
    AzEl nodeAzEl(int row, int column) const;
    Eigen::Vector3d nodeDirection(int row, int column) const;
    std::array<double, kPairCount> rawDifferences(const std::array<double, kAntennaCount> &phases) const;

    CorrectionTarget m_target;
    std::optional<CorrectionBoard> m_board;
    double m_stepDeg = kDefaultStepDeg;
    double m_inverseStepDeg = 1.0 / kDefaultStepDeg; ///< a look-up multiplies where it divided
    int m_minReadings = kDefaultMinReadings;
    int m_rows = 0;
    int m_columns = 0;
    std::vector<CorrectionCell> m_cells; ///< row-major; a pole's cell is its column 0
    NodeTerms m_nodeTerms;
    /// Each node's error per pair as a unit phasor: the interpolation
    /// weighs these, so a look-up takes no sine or cosine.
    std::vector<std::array<std::complex<double>, kPairCount>> m_errorPhasor;
    double m_wavenumber = 0.0;
    std::array<Eigen::Vector3d, kPairCount> m_baselines{};
};

/// Per-antenna phase terms d_n (sum zero) whose differences d_n - d_o come
/// closest to the given per-pair phases in the wrapped least-squares sense
/// (exact when the pair phases are differences of antenna phases, as the
/// errors of four measured phases are).
std::array<double, kAntennaCount> antennaTermsFromPairs(const std::array<double, kPairCount> &pairRad);

/// Look up the correction at a direction, estimate from the corrected
/// phases, look up again at the new estimate: this many rounds from each
/// start. The table is smooth on the scale of its cells, so two rounds
/// settle it within a fraction of a degree where it is gentle; a fixed
/// count keeps the cost bounded (docs/correction.md).
inline constexpr int kCorrectionIterations = 3;

/// The corrected estimate of `phases`. Two starts: the uncorrected
/// estimate, and the table's node that makes the reading likeliest
/// (bestMatchingNode: where a strong distortion turned the apparent
/// direction far from the truth, the uncorrected estimate looks up the
/// wrong cell). From each, kCorrectionIterations rounds; of every round's
/// estimate, the one whose direction makes the reading likeliest
/// (negativeLogLikelihood) wins. The table is looked up at each
/// estimate's azEl, which must be its direction's. `estimatorBiasRad` is
/// the per-pair bias the estimator adds itself (zeros for one that adds
/// none): the table holds the error of the raw difference, so that bias
/// is taken back out with it. The correction goes in as per-antenna terms
/// (antennaTermsFromPairs), so the estimator is called as it is. With no
/// corrected bearing from either start, the uncorrected estimate.
BearingEstimate estimateWithCorrection(const CorrectionTable &table, const PhaseEstimator &estimate,
                                       const std::array<double, kPairCount> &estimatorBiasRad,
                                       const std::array<double, kAntennaCount> &phases,
                                       std::optional<double> firstPathGapDb = std::nullopt);
/// The same around a BearingEstimator (its own biases).
BearingEstimate estimateWithCorrection(const CorrectionTable &table, const BearingEstimator &estimator,
                                       const std::array<double, kAntennaCount> &phases,
                                       std::optional<double> firstPathGapDb = std::nullopt);

/// The file (docs/file-formats.md, "Correction table"): JSON, format
/// version kCorrectionFormatVersion. Versions 1 (no spreads, no gaps) and
/// 2 (no board) are still read: version 1 cells get the default spread and
/// no gap, and neither names a board.
inline constexpr int kCorrectionFormatVersion = 3;
std::string formatCorrectionJson(const CorrectionTable &table);
/// Parses and checks a table's text; the error names what is wrong (the
/// key, the cell, the value), or the position of malformed JSON.
Result<CorrectionTable> parseCorrectionJson(std::string_view text);
/// A table of the finest grid (1 deg: 65,000 cells of about 340 bytes) fits.
inline constexpr std::size_t kMaxCorrectionFileBytes = std::size_t{32} << 20;
/// Reads (at most kMaxCorrectionFileBytes) and parses; errors name the path.
Result<CorrectionTable> loadCorrectionFile(const std::string &path);
/// Writes as an OutputFile under `rules` (a temporary file renamed into
/// place); nullopt on success.
std::optional<Error> saveCorrectionFile(const CorrectionTable &table, const std::string &path,
                                        const OutputRules &rules = {});

} // namespace reloki
