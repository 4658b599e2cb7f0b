#include "CalibrationRun.h"

#include "BoardEstimator.h"

namespace reloki {

CalibrationRun::CalibrationRun(int slot, BoardSession &session, const BoardEstimator &estimator,
                               CalibrationCollectorOptions options, QObject *parent)
    : QObject(parent), m_slot(slot), m_session(session), m_estimator(estimator), m_collector(options)
{
    qRegisterMetaType<CalibrationProgress>();
    qRegisterMetaType<CalibrationResult>();
    connect(&m_session, &BoardSession::frameReceived, this, &CalibrationRun::onFrame);
    connect(&m_session, &BoardSession::stateChanged, this, &CalibrationRun::onState);
    connect(&m_session, &BoardSession::errorOccurred, this, [this](const QString &message) { m_lastError = message; });
    m_progressTimer.setInterval(kProgressIntervalMs);
    connect(&m_progressTimer, &QTimer::timeout, this, [this] { emit progressed(progress()); });
}

void CalibrationRun::start(const ParameterValues &boardValues)
{
    if (m_ended)
        return;
    if (m_collector.calibratesBiases() && parameterOrDefault(boardValues, "report.raw_iq") == ParameterValue{false}) {
        fail(tr("report.raw_iq is off, so the board sends no phases to calibrate from; turn it on in the board "
                "configuration first"));
        return;
    }
    if (!m_estimator.lastError().empty()) {
        fail(tr("the board's array cannot give bearings: %1").arg(QString::fromStdString(m_estimator.lastError())));
        return;
    }
    m_boardValues = boardValues;
    m_running = true;
    m_progressTimer.start();
    emit progressed(progress());
}

CalibrationProgress CalibrationRun::progress() const
{
    CalibrationProgress progress;
    progress.slot = m_slot;
    progress.kept = m_collector.kept();
    progress.readings = m_collector.options().readings;
    progress.warmUpTarget = m_collector.options().warmUp;
    progress.cellsSeen = m_collector.cellsSeen();
    progress.neighbour = m_collector.neighbour();
    for (std::size_t outcome = 0; outcome < CalibrationCollector::kOutcomeCount; ++outcome)
        progress.outcomes[outcome] = m_collector.count(static_cast<CalibrationCollector::Outcome>(outcome));
    return progress;
}

void CalibrationRun::fail(const QString &reason)
{
    if (m_ended)
        return;
    m_ended = true;
    m_running = false;
    m_progressTimer.stop();
    emit failed(reason);
}

void CalibrationRun::onFrame(const BoardFrame &frame)
{
    if (!m_running)
        return;
    const auto *marker = std::get_if<proto::CellMarker>(&frame.frame.message);
    if (marker && !m_collector.cellMarker(marker->panRad, marker->tiltRad, marker->trueRangeM))
        fail(tr("the board is sweeping (it sends cell markers), which contradicts the fixed pose: choose the sweep's "
                "cell markers as the known direction"));
}

void CalibrationRun::addSample(const NeighbourSample &sample)
{
    if (!m_running || sample.slot != m_slot)
        return;
    const auto outcome = m_collector.reading(sample.neighbourId, sample.phaseRad,
                                             sample.twrOk ? std::optional<double>(sample.rangeM) : std::nullopt);
    if (outcome == CalibrationCollector::Outcome::SecondNeighbour) {
        fail(tr("RPPs come from neighbours %1 and %2: choose the one at the known pose")
                 .arg(*m_collector.neighbour())
                 .arg(sample.neighbourId));
        return;
    }
    if (!m_collector.complete())
        return;
    m_running = false;
    m_ended = true;
    m_progressTimer.stop();
    emit progressed(progress());
    emit finished(computeCalibration(m_collector, m_estimator.settings(), m_boardValues));
}

void CalibrationRun::onState(BoardState state)
{
    if (m_ended || state == BoardState::Connected || state == BoardState::Stale || state == BoardState::Handshaking)
        return;
    // Reconnecting, closed or incompatible: the readings of a board that
    // may come back rebooted or moved are not one calibration.
    QString reason = tr("the board went away mid-capture (%1)").arg(boardStateName(state));
    if (!m_lastError.isEmpty())
        reason += QStringLiteral(": ") + m_lastError;
    fail(reason + tr("; nothing was written"));
}

} // namespace reloki
