#include "CalibrationRun.h"

#include "BoardEstimator.h"

namespace reloki {

CalibrationRun::CalibrationRun(int slot, BoardSession &session, const BoardEstimator &estimator,
                               CalibrationCollectorOptions options, QObject *parent)
    : QObject(parent), m_slot(slot), m_session(session), m_estimator(&estimator), m_collector(options),
      m_remedies(defaultRemedies())
{
    qRegisterMetaType<CalibrationProgress>();
    qRegisterMetaType<CalibrationResult>();
    connect(&m_session, &BoardSession::frameReceived, this, &CalibrationRun::onFrame);
    connect(&m_session, &BoardSession::stateChanged, this, &CalibrationRun::onState);
    connect(&m_session, &BoardSession::errorOccurred, this, [this](const QString &message) { m_lastError = message; });
    m_progressTimer.setInterval(kProgressIntervalMs);
    connect(&m_progressTimer, &QTimer::timeout, this, [this] { emit progressed(progress()); });
    m_timeoutTimer.setSingleShot(true);
    connect(&m_timeoutTimer, &QTimer::timeout, this, &CalibrationRun::onTimeout);
}

CalibrationRun::CalibrationRun(BoardSession &session, CalibrationCollectorOptions options, CalibrationRemedies remedies,
                               QObject *parent)
    : QObject(parent), m_slot(0), m_session(session), m_ownEstimator(std::make_unique<BoardEstimator>()),
      m_estimator(m_ownEstimator.get()), m_collector(options), m_remedies(std::move(remedies))
{
    qRegisterMetaType<CalibrationProgress>();
    qRegisterMetaType<CalibrationResult>();
    connect(&m_session, &BoardSession::frameReceived, this, &CalibrationRun::onFrame);
    m_progressTimer.setInterval(kProgressIntervalMs);
    connect(&m_progressTimer, &QTimer::timeout, this, [this] { emit progressed(progress()); });
    m_timeoutTimer.setSingleShot(true);
    connect(&m_timeoutTimer, &QTimer::timeout, this, &CalibrationRun::onTimeout);
}

CalibrationRun::~CalibrationRun() = default;

CalibrationRemedies CalibrationRun::defaultRemedies()
{
    return CalibrationRemedies{
        tr("turn it on in the board configuration first"),
        tr(": choose the sweep's cell markers as the known direction"),
        tr("choose the one at the known pose"),
        tr("for a neighbour at a fixed pose, choose its direction"),
    };
}

void CalibrationRun::start(const ParameterValues &boardValues)
{
    if (m_ended)
        return;
    if (m_ownEstimator && !setUpOwnEstimator(boardValues))
        return;
    if (m_collector.calibratesBiases() && parameterOrDefault(boardValues, "report.raw_iq") == ParameterValue{false}) {
        fail(tr("report.raw_iq is off, so the board sends no phases to calibrate from; ") + m_remedies.rawIqOff);
        return;
    }
    if (!m_estimator->lastError().empty()) {
        fail(tr("the board's array cannot give bearings: %1").arg(QString::fromStdString(m_estimator->lastError())));
        return;
    }
    m_boardValues = boardValues;
    m_running = true;
    m_progressTimer.start();
    if (m_timeoutS)
        m_timeoutTimer.start(static_cast<int>(*m_timeoutS * 1000.0));
    emit progressed(progress());
}

bool CalibrationRun::setUpOwnEstimator(const ParameterValues &values)
{
    if (const std::optional<proto::BoardInfo> &info = m_session.boardInfo())
        m_ownEstimator->setBoardInfo(*info);
    for (const auto &[name, value] : values)
        m_ownEstimator->setParameter(name, value);
    // Without an array there are no bearings, whatever else the board sends.
    if (m_ownEstimator->lastError().empty())
        return true;
    fail(tr("the board's array cannot give bearings: %1").arg(QString::fromStdString(m_ownEstimator->lastError())));
    return false;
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
    m_timeoutTimer.stop();
    emit failed(reason);
}

void CalibrationRun::onFrame(const BoardFrame &frame)
{
    if (!m_running)
        return;
    if (const auto *marker = std::get_if<proto::CellMarker>(&frame.frame.message)) {
        if (!m_collector.cellMarker(marker->panRad, marker->tiltRad, marker->trueRangeM))
            fail(tr("the board is sweeping (it sends cell markers), which contradicts the fixed pose") +
                 m_remedies.sweepAgainstFixedPose);
        return;
    }
    if (!m_ownEstimator)
        return; // the pipeline estimates, and hands its samples to addSample()
    if (const auto *report = std::get_if<proto::RppReport>(&frame.frame.message))
        addReading(m_ownEstimator->estimate(*report, frame.hostTimeUs, frame.frame.deviceTimeUs));
}

void CalibrationRun::addSample(const NeighbourSample &sample)
{
    if (m_running && !m_ownEstimator && sample.slot == m_slot)
        addReading(sample);
}

void CalibrationRun::addReading(const NeighbourSample &sample)
{
    const auto outcome = m_collector.reading(sample.neighbourId, sample.phaseRad,
                                             sample.twrOk ? std::optional<double>(sample.rangeM) : std::nullopt);
    if (outcome == CalibrationCollector::Outcome::SecondNeighbour) {
        fail(tr("RPPs come from neighbours %1 and %2: ").arg(*m_collector.neighbour()).arg(sample.neighbourId) +
             m_remedies.secondNeighbour);
        return;
    }
    if (!m_collector.complete())
        return;
    m_running = false;
    m_ended = true;
    m_progressTimer.stop();
    m_timeoutTimer.stop();
    emit progressed(progress());
    emit finished(computeCalibration(m_collector, m_estimator->settings(), m_boardValues));
}

void CalibrationRun::onTimeout()
{
    if (!m_running)
        return;
    using Outcome = CalibrationCollector::Outcome;
    const bool fromSweep = !m_collector.options().fixedPose;
    QString reason = tr("only %1 of %2 readings after %3 s")
                         .arg(m_collector.kept())
                         .arg(m_collector.options().readings)
                         .arg(*m_timeoutS);
    reason += tr(" (%1 warm-up, %2 without a measurement, %3 from other neighbours")
                  .arg(m_collector.count(Outcome::WarmUp))
                  .arg(m_collector.count(Outcome::NoMeasurement))
                  .arg(m_collector.count(Outcome::OtherNeighbour));
    if (fromSweep)
        reason += tr(", %1 before the first cell marker").arg(m_collector.count(Outcome::NoPose));
    reason += QStringLiteral(")");
    if (fromSweep && m_collector.cellsSeen() == 0)
        reason += tr("; the board sent no sweep cell markers: ") + m_remedies.noCellMarkers;
    fail(reason);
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
