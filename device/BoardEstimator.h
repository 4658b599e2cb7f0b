#pragma once

#include "CorrectionTable.h"
#include "EstimationSettings.h"
#include "MlBearingEstimator.h"
#include "Messages.h"
#include "NeighbourSample.h"

#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace reloki {

/// Which estimate the station shows for every RPP (the window's Estimator
/// selector); the raw phases are the same for all.
enum class StationMethod : std::uint8_t {
    BoardSetting, ///< the linear solve with the board's own incidence model (pdoa.incidence_model)
    Exact,        ///< the linear solve, exact incidence
    Paper,        ///< the linear solve, the paper's incidence
    Ml,           ///< maximum likelihood over the sphere (docs/accuracy.md)
    Board,        ///< the board's own estimate, as it reported it
};
/// "board-setting", "exact", "paper", "ml", "board".
std::string_view stationMethodName(StationMethod method);
std::optional<StationMethod> stationMethodFromName(std::string_view name);

/// The station's recomputation for one board: follows the board's
/// board_info (array and channel) and parameter echoes (threshold, biases,
/// incidence model) and estimates each RPP from its raw I/Q and SFD angles.
/// Plain C++; used by the pipeline thread and by re-estimation.
class BoardEstimator {
public:
    BoardEstimator();

    void setBoardInfo(const proto::BoardInfo &info);
    /// A parameter value the board reported; returns false (and keeps the
    /// previous settings) when the result is not a usable geometry.
    bool setParameter(const std::string &name, const ParameterValue &value);
    /// Replaces the board-derived settings (what-if and re-estimation).
    void overrideSettings(const EstimationSettings &settings);
    /// Re-estimation with another config: values that win over the board's
    /// own parameters, now and after every board_info and parameter echo.
    /// The array the board reports stays in use unless the overrides make
    /// the parameters describe another array. Returns false (and keeps the
    /// previous overrides) when the result is not a usable geometry.
    bool setParameterOverrides(const ParameterValues &overrides);
    /// The direction-dependent correction (docs/correction.md) around every
    /// station estimate from now on; nullptr ends it. It applies only while
    /// the board's array and channel are those the table was learned for:
    /// otherwise the estimates go uncorrected and correctionProblem() says why.
    void setCorrection(std::shared_ptr<const CorrectionTable> table);
    const std::shared_ptr<const CorrectionTable> &correction() const { return m_correction; }
    /// How every estimate from now on is made (BoardSetting unless set).
    void setMethod(StationMethod method);
    StationMethod method() const { return m_method; }
    /// Why the table set is not applied to this board; nullopt when it is
    /// (or when there is none).
    const std::optional<std::string> &correctionProblem() const { return m_correctionProblem; }

    /// The what-if preview: from now on every sample also carries its
    /// phases estimated with `settings`, tagged with `generation` (so the
    /// editor knows which version of its edits a sample shows); nullopt
    /// ends the preview.
    void setWhatIf(const std::optional<EstimationSettings> &settings, std::uint64_t generation);
    /// Fills `sample.whatIf` from its phases while a preview is set.
    void applyWhatIf(NeighbourSample &sample) const;

    NeighbourSample estimate(const proto::RppReport &report, qint64 hostTimeUs, std::uint64_t deviceTimeUs) const;

    const EstimationSettings &settings() const { return m_settings; }
    const BearingEstimator &estimator() const { return m_estimator; }
    /// Why the last board_info or parameter could not be applied.
    const std::string &lastError() const { return m_lastError; }

private:
    void rebuild();
    void checkCorrection();
    /// The station's estimate of `sample`'s phases (and, with a correction,
    /// its first-path gap); the board's own from `report`.
    BearingEstimate stationEstimate(const proto::RppReport &report, const NeighbourSample &sample) const;

    ParameterValues m_parameters;
    ParameterValues m_overrides;
    std::optional<proto::BoardInfo> m_info;
    EstimationSettings m_settings;
    BearingEstimator m_estimator;
    std::optional<BearingEstimator> m_whatIf;
    std::uint64_t m_whatIfGeneration = 0;
    std::string m_lastError;
    StationMethod m_method = StationMethod::BoardSetting;
    std::optional<MlBearingEstimator> m_ml; ///< with StationMethod::Ml
    std::shared_ptr<const CorrectionTable> m_correction;
    std::optional<std::string> m_correctionProblem;
};

} // namespace reloki
