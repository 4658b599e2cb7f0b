#include "SweepRun.h"

#include "Angles.h"
#include "HostClock.h"
#include "Recorder.h"
#include "SessionSweep.h"

#include <algorithm>

namespace reloki {

SweepRun::SweepRun(const SweepRunOptions &options, BoardSession &session, Recorder &recorder,
                   std::map<std::uint32_t, std::size_t> recorded, QObject *parent)
    : QObject(parent), m_options(options), m_session(session), m_recorder(&recorder), m_readings(std::move(recorded))
{
    qRegisterMetaType<SweepProgress>();
    connect(&m_session, &BoardSession::frameReceived, this, &SweepRun::onFrame);
    m_progressTimer.setInterval(kProgressIntervalMs);
    connect(&m_progressTimer, &QTimer::timeout, this, &SweepRun::report);
}

void SweepRun::start()
{
    if (m_ended || !m_recorder)
        return;
    const SweepPlan plan{m_options.grid, m_options.source};
    m_recorder->addSweepPlan(m_options.slot, QString::fromStdString(plan.toJson()), hostTimeUs());
    m_progressTimer.start();
    report();
}

SweepProgress SweepRun::progress() const
{
    SweepProgress progress;
    progress.slot = m_options.slot;
    progress.grid = m_options.grid;
    progress.source = m_options.source;
    progress.followBoard = m_options.followBoard;
    progress.path = m_options.path;
    progress.capturing = m_capturing;
    progress.paused = m_paused;
    progress.readingsByCell = m_readings;
    if (m_ratedIntervals > 0 && m_ratedUs > 0)
        progress.readingsPerSecond = static_cast<double>(m_ratedIntervals) * 1e6 / static_cast<double>(m_ratedUs);
    return progress;
}

void SweepRun::report()
{
    if (!m_ended)
        emit progressed(progress());
}

void SweepRun::startVisit(std::uint32_t cell)
{
    m_closed.reset();
    m_capturing = cell;
    m_readings[cell] = 0; // a later visit replaces the earlier (the file's rule too)
    m_paused = false;
    m_firstRatedUs = 0;
}

void SweepRun::endVisit()
{
    if (!m_capturing)
        return;
    // The readings before this host time are the visit's last; any still to
    // come with the last one's host time (read in the same batch) are the
    // file's too, so they are counted as well.
    const qint64 endUs = m_lastReadingUs > m_visitAfterUs ? m_lastReadingUs + 1 : hostTimeUs();
    if (m_recorder)
        m_recorder->endSweepCell(m_options.slot, *m_capturing, endUs);
    m_closed = ClosedVisit{*m_capturing, endUs};
    m_capturing.reset();
}

void SweepRun::captureCell(std::uint32_t cell)
{
    if (m_ended || m_options.followBoard || cell >= m_options.grid.cellCount() || !m_recorder)
        return;
    endVisit();
    const SweepCell where = m_options.grid.cell(cell);
    m_visitAfterUs = hostTimeUs();
    m_lastReadingUs = m_visitAfterUs;
    m_recorder->addRigCell(m_options.slot, cell, where.rangeM, radToDeg(where.panRad), radToDeg(where.tiltRad),
                           m_visitAfterUs);
    startVisit(cell);
    report();
}

void SweepRun::pause()
{
    // The board moves its rig on its own: only stopping the sweep ends it.
    if (m_ended || m_options.followBoard)
        return;
    endVisit();
    m_paused = true;
    report();
}

void SweepRun::finish()
{
    if (m_ended)
        return;
    endVisit();
    m_ended = true;
    m_progressTimer.stop();
}

void SweepRun::fail(const QString &reason)
{
    if (m_ended)
        return;
    m_ended = true;
    m_progressTimer.stop();
    emit failed(reason);
}

void SweepRun::onFrame(const BoardFrame &frame)
{
    const auto *marker = std::get_if<proto::CellMarker>(&frame.frame.message);
    if (m_ended || !marker)
        return;
    if (!m_options.followBoard) {
        fail(tr("the board sends its own cell markers (a motorised or simulated rig): choose \"the board's cell "
                "markers\" for this sweep, or stop the board's sweep"));
        return;
    }
    // The board's marker is the boundary in the file; its visit needs no
    // marker of the station's.
    if (marker->cellIndex >= m_options.grid.cellCount() || sweepCellTruth(*marker) != [&] {
            const SweepCell cell = m_options.grid.cell(marker->cellIndex);
            return sweepCellTruth(cell.rangeM, radToDeg(cell.panRad), radToDeg(cell.tiltRad));
        }()) {
        fail(tr("the board's cell %1 is not the plan's: the board sweeps another grid than the one chosen")
                 .arg(marker->cellIndex));
        return;
    }
    m_capturing.reset(); // the board moved on: no end marker, its marker ends the visit
    // Every reading after the marker frame is the visit's, those read in
    // the same batch (the same host time) too.
    m_visitAfterUs = frame.hostTimeUs - 1;
    m_lastReadingUs = m_visitAfterUs;
    startVisit(marker->cellIndex);
    // No report of its own: a fast rig announces cells by the hundred a
    // second, and the timer's reports are what a person reads.
}

void SweepRun::addSample(const NeighbourSample &sample)
{
    if (m_ended || sample.slot != m_options.slot ||
        (m_options.source && sample.neighbourId != m_options.source->neighbourId))
        return;
    if (!m_capturing) {
        if (m_closed && sample.hostTimeUs < m_closed->beforeUs && sample.hostTimeUs > m_visitAfterUs)
            ++m_readings[m_closed->cell];
        return;
    }
    if (!m_options.followBoard && sample.hostTimeUs <= m_visitAfterUs)
        return; // read before the rig was set: the file leaves it out too
    std::size_t &readings = m_readings[*m_capturing];
    ++readings;
    m_lastReadingUs = sample.hostTimeUs;
    // The rate over the captures only, not the time spent setting the rig.
    if (m_firstRatedUs == 0) {
        m_firstRatedUs = sample.hostTimeUs;
    } else {
        m_ratedUs += std::max<qint64>(0, sample.hostTimeUs - m_firstRatedUs);
        m_firstRatedUs = sample.hostTimeUs;
        ++m_ratedIntervals;
    }
    // A manual rig may move once the cell is done; the board's own visit
    // lasts until its next marker, and its readings count until then.
    if (!m_options.followBoard && readings >= static_cast<std::size_t>(m_options.grid.readingsPerCell)) {
        endVisit();
        report();
    }
}

} // namespace reloki
