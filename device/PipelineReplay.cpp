#include "PipelineReplay.h"

namespace reloki {

PipelineReplay::PipelineReplay(std::unique_ptr<ReplayClock> clock, const std::atomic<bool> &stopRequested,
                               QObject *parent)
    : QObject(parent), m_clock(std::move(clock)), m_stopLimit(
                                                      stopRequested, 0.0, [this](const QString &) { finish(); }, 100)
{
    connect(&m_pipeline, &Pipeline::sampleAdded, this, [this](const NeighbourSample &sample) { onSample(sample); });
    connect(&m_pipeline, &Pipeline::swarmUpdated, this, &PipelineReplay::swarmUpdated);
    connect(m_clock.get(), &ReplayClock::finished, this, [this] { finish(); });
    connect(m_clock.get(), &ReplayClock::errorOccurred, this, [this](const QString &message) {
        if (end())
            emit failed(message);
    });
}

std::optional<BoardRefusal> PipelineReplay::addBoards(const PipelineReplayOptions &options)
{
    for (const SessionBoard &board : m_clock->boards()) {
        const int slot = m_pipeline.addBoard(m_clock->createLink(board.slot));
        m_recordedBoards[slot] = board;
        connect(&m_pipeline.session(slot), &BoardSession::errorOccurred, this, &PipelineReplay::boardProblem);
        if (!options.overrides.empty() && !m_pipeline.setParameterOverrides(slot, options.overrides))
            return BoardRefusal{slot, QString::fromStdString(recordedBoardName(board.boardId, board.slot)),
                                QString::fromStdString(m_pipeline.estimator(slot).lastError())};
        m_pipeline.setCorrection(slot, options.correction);
    }
    m_pipeline.setSwarm(options.swarm);
    if (options.speed)
        m_clock->setSpeed(*options.speed);
    else
        m_clock->setAsFastAsPossible(true);
    return std::nullopt;
}

void PipelineReplay::play()
{
    m_wall.start();
    m_stopLimit.start();
    m_clock->play();
}

double PipelineReplay::replayedS() const
{
    return (static_cast<double>(m_clock->positionUs()) - static_cast<double>(m_clock->startUs())) / 1e6;
}

void PipelineReplay::onSample(const NeighbourSample &sample)
{
    if (m_ended)
        return;
    if (const std::optional<std::string> &problem = m_pipeline.estimator(sample.slot).correctionProblem()) {
        const QString text = QString::fromStdString(*problem);
        if (end()) {
            // The id the board has sent by now, else the recording's.
            const std::optional<proto::BoardInfo> &info = m_pipeline.session(sample.slot).boardInfo();
            const SessionBoard &recorded = m_recordedBoards[sample.slot];
            const std::optional<int> boardId = info ? std::optional<int>(info->boardId) : recorded.boardId;
            emit correctionDoesNotFit(QString::fromStdString(recordedBoardName(boardId, recorded.slot)), text);
        }
        return;
    }
    const std::optional<proto::BoardInfo> &info = m_pipeline.session(sample.slot).boardInfo();
    emit estimate(sample, info ? info->boardId : 0);
}

void PipelineReplay::finish()
{
    if (!end())
        return;
    m_pipeline.finishSwarm();
    emit finished();
}

bool PipelineReplay::end()
{
    if (m_ended)
        return false;
    m_ended = true;
    m_stopLimit.stop();
    m_clock->pause();
    m_pipeline.closeAll();
    return true;
}

} // namespace reloki
