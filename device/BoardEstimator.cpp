#include "BoardEstimator.h"

#include "BoardInfo.h"
#include "Direction.h"

#include <cmath>
#include <limits>

namespace reloki {

namespace {

EstimationSettings defaultSettings() { return *estimationSettingsFromParameters({}); }

} // namespace

BoardEstimator::BoardEstimator() : m_settings(defaultSettings()), m_estimator(m_settings.geometry, m_settings.estimator)
{}

void BoardEstimator::setBoardInfo(const proto::BoardInfo &info)
{
    m_info = info;
    rebuild();
}

bool BoardEstimator::setParameter(const std::string &name, const ParameterValue &value)
{
    const ParameterValues before = m_parameters;
    m_parameters[name] = value;
    rebuild();
    if (!m_lastError.empty()) {
        m_parameters = before;
        return false;
    }
    return true;
}

bool BoardEstimator::setParameterOverrides(const ParameterValues &overrides)
{
    const ParameterValues before = m_overrides;
    m_overrides = overrides;
    rebuild();
    if (!m_lastError.empty()) {
        m_overrides = before; // rebuild() kept the previous settings
        return false;
    }
    return true;
}

void BoardEstimator::overrideSettings(const EstimationSettings &settings)
{
    m_settings = settings;
    m_estimator = BearingEstimator(m_settings.geometry, m_settings.estimator);
    checkCorrection();
}

void BoardEstimator::setCorrection(std::shared_ptr<const CorrectionTable> table)
{
    m_correction = std::move(table);
    checkCorrection();
}

void BoardEstimator::checkCorrection()
{
    m_correctionProblem = m_correction ? m_correction->target().mismatch(m_settings.geometry) : std::nullopt;
    // Another board's table fits the array but not the distortion.
    if (m_correction && !m_correctionProblem && m_correction->board() && m_info)
        m_correctionProblem = m_correction->board()->mismatch(m_info->boardId, m_info->usbSerial);
}

void BoardEstimator::rebuild()
{
    ParameterValues values = m_parameters;
    if (m_info) { // board_info is what the board is running now
        const Result<std::int32_t> channel = radioChannelIndex(*m_info);
        if (!channel) {
            m_lastError = "board_info: " + channel.error();
            return;
        }
        values["radio.channel"] = *channel;
    }
    // With overrides, the board's array still rules unless they change the
    // array its parameters describe.
    bool arrayOverridden = false;
    if (!m_overrides.empty()) {
        const Result<EstimationSettings> board = estimationSettingsFromParameters(values);
        for (const auto &[name, value] : m_overrides)
            values[name] = value;
        const Result<EstimationSettings> overridden = estimationSettingsFromParameters(values);
        arrayOverridden = !board || !overridden || board->geometry.positions() != overridden->geometry.positions() ||
                          board->geometry.carrier().frequencyHz != overridden->geometry.carrier().frequencyHz;
    }
    Result<EstimationSettings> settings = estimationSettingsFromParameters(values);
    if (!settings) {
        m_lastError = settings.error();
        return;
    }
    if (m_info && !arrayOverridden) {
        // The array the board reports is the one it uses, whatever the
        // parameters would derive.
        Result<ArrayGeometry> geometry = ArrayGeometry::fromPositions(
            boardPositions(*m_info), settings->geometry.carrier(), arrayKindOf(m_info->arrayKind));
        if (!geometry) {
            m_lastError = "board_info array: " + geometry.error();
            return;
        }
        settings.value().geometry = std::move(geometry).value();
    }
    m_lastError.clear();
    m_settings = std::move(settings).value();
    if (m_method == StationMethod::Exact)
        m_settings.estimator.incidence = IncidenceModel::Exact;
    else if (m_method == StationMethod::Paper)
        m_settings.estimator.incidence = IncidenceModel::Paper;
    m_estimator = BearingEstimator(m_settings.geometry, m_settings.estimator);
    if (m_method == StationMethod::Ml)
        m_ml.emplace(m_settings.geometry, m_settings.estimator);
    else
        m_ml.reset();
    checkCorrection();
}

void BoardEstimator::setMethod(StationMethod method)
{
    if (method == m_method)
        return;
    m_method = method;
    rebuild();
}

std::string_view stationMethodName(StationMethod method)
{
    switch (method) {
    case StationMethod::BoardSetting:
        return "board-setting";
    case StationMethod::Exact:
        return "exact";
    case StationMethod::Paper:
        return "paper";
    case StationMethod::Ml:
        return "ml";
    case StationMethod::Board:
        return "board";
    }
    return "board-setting";
}

std::optional<StationMethod> stationMethodFromName(std::string_view name)
{
    for (StationMethod method : {StationMethod::BoardSetting, StationMethod::Exact, StationMethod::Paper,
                                 StationMethod::Ml, StationMethod::Board})
        if (stationMethodName(method) == name)
            return method;
    return std::nullopt;
}

BearingEstimate BoardEstimator::stationEstimate(const proto::RppReport &report, const NeighbourSample &sample) const
{
    const std::array<double, kAntennaCount> &phases = sample.phaseRad;
    const bool corrected = m_correction && !m_correctionProblem;
    if (m_method == StationMethod::Board) {
        // The board's bearing and mask over the pair phases as the station
        // computes them, so the phase views stay the same.
        BearingEstimate board = m_estimator.estimate(phases);
        board.mask = report.boardMask;
        for (std::size_t pair = 0; pair < kPairCount; ++pair) {
            const bool used = (report.boardMask >> pair) & 1u;
            if (board.rows[pair].state == RowState::Used && !used)
                board.rows[pair].state = RowState::MaskedThreshold;
            else if (used)
                board.rows[pair].state = RowState::Used;
            board.rows[pair].residual = 0.0;
        }
        board.covariance.setZero();
        board.confidence = 0.0;
        if (report.boardStatus == proto::BoardBearingStatus::Ok && std::isfinite(report.boardAzimuthRad) &&
            std::isfinite(report.boardElevationRad)) {
            board.status = BearingStatus::Ok;
            board.direction = directionFromAzEl(report.boardAzimuthRad, report.boardElevationRad);
            board.azEl = {report.boardAzimuthRad, report.boardElevationRad};
        } else {
            board.status = report.boardStatus == proto::BoardBearingStatus::RankDeficient ? BearingStatus::RankDeficient
                                                                                          : BearingStatus::TooFewRows;
            board.direction.setZero();
            board.azEl = {};
        }
        return board;
    }
    if (!corrected)
        return m_ml ? m_ml->estimate(phases) : m_estimator.estimate(phases);
    const std::optional<double> gap = sample.firstPathGapDb();
    if (m_ml) {
        const MlBearingEstimator &ml = *m_ml;
        return estimateWithCorrection(
            *m_correction, [&ml](const std::array<double, kAntennaCount> &p) { return ml.estimate(p); },
            ml.config().biasRad, phases, gap);
    }
    return estimateWithCorrection(*m_correction, m_estimator, phases, gap);
}

void BoardEstimator::setWhatIf(const std::optional<EstimationSettings> &settings, std::uint64_t generation)
{
    m_whatIfGeneration = generation;
    if (settings)
        m_whatIf.emplace(settings->geometry, settings->estimator);
    else
        m_whatIf.reset();
}

void BoardEstimator::applyWhatIf(NeighbourSample &sample) const
{
    if (!m_whatIf)
        return;
    sample.whatIf = m_whatIf->estimate(sample.phaseRad);
    sample.whatIfGeneration = m_whatIfGeneration;
}

NeighbourSample BoardEstimator::estimate(const proto::RppReport &report, qint64 hostTimeUs,
                                         std::uint64_t deviceTimeUs) const
{
    NeighbourSample sample;
    sample.hostTimeUs = hostTimeUs;
    sample.deviceTimeUs = deviceTimeUs;
    sample.boardId = m_info ? m_info->boardId : 0;
    sample.neighbourId = report.sourceId;
    sample.rppSeq = report.rppSeq;
    sample.twrOk = report.twrOk && std::isfinite(report.rangeM);
    sample.rangeM = sample.twrOk ? report.rangeM : 0.0;
    for (std::size_t n = 0; n < kAntennaCount; ++n) {
        const proto::AntennaSample &a = report.antennas[n];
        // A board reporting no raw I/Q (report.raw_iq off) sends zeros: no
        // phase, so the station's estimate is bad_input rather than a guess.
        sample.phaseRad[n] =
            (a.i == 0 && a.q == 0) ? std::numeric_limits<double>::quiet_NaN() : phaseOfArrival(a.i, a.q, a.sfdAngleRad);
        sample.rxPowerDbm[n] = a.rxPowerDbm;
        sample.firstPathPowerDbm[n] = a.firstPathPowerDbm;
    }
    sample.station = stationEstimate(report, sample);
    applyWhatIf(sample);
    if (sample.twrOk)
        sample.position = relativePosition(sample.rangeM, sample.station);
    sample.boardStatus = report.boardStatus;
    sample.boardMask = report.boardMask;
    sample.boardAzimuthRad = report.boardAzimuthRad;
    sample.boardElevationRad = report.boardElevationRad;
    return sample;
}

} // namespace reloki
