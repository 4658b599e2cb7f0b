#pragma once

#include "BoardSession.h"
#include "NeighbourSample.h"
#include "SweepGrid.h"

#include <QMetaType>
#include <QObject>
#include <QPointer>
#include <QString>
#include <QTimer>

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>

namespace reloki {

class Recorder;

/// What the sweep wizard starts (PipelineHost::startSweep).
struct SweepRunOptions {
    int slot = 0;   ///< the board on the rig
    SweepGrid grid; ///< ignored when resuming: the file's plan holds
    /// Whose readings the cells take (the board on `slot` and the neighbour
    /// on the rig); nullopt: every neighbour's, as a file resumed from a
    /// plan without a source had. Ignored when resuming: the file's holds.
    std::optional<SweepSource> source;
    /// Follow the board's own cell markers (a motorised or the simulated
    /// rig) instead of the user saying which cell the rig is set to.
    bool followBoard = false;
    QString path;        ///< the session file the sweep lives in
    bool resume = false; ///< continue `path` (its plan and its cells)
};

/// How far a sweep is: a value type for the GUI thread.
struct SweepProgress : SweepTally {
    int slot = 0;
    /// Whose readings are counted and timed (nullopt: every neighbour's).
    std::optional<SweepSource> source;
    bool followBoard = false;
    QString path;
    /// The cell being captured now (nullopt: waiting for the rig, paused).
    std::optional<std::uint32_t> capturing;
    bool paused = false;
    /// Readings per second over the captures so far (0 until measured).
    double readingsPerSecond = 0.0;
};

/// One pan/tilt sweep on a board of the pipeline (pipeline thread), living
/// in the running recording: a sweep_plan marker at the start, then per
/// cell a visit: the readings (RPP reports of the board from the source
/// neighbour) after a rig_cell
/// marker (a manual rig: captureCell) or after the board's own cell marker
/// (followBoard), until the cell has its readings (a manual rig's visit
/// then ends with a sweep_cell_end marker; the board's lasts until its next
/// marker), the user pauses or the sweep stops. The file
/// alone says which readings belong to which cell (SweepCellIndex), so a
/// resumed or recomputed sweep reads exactly what was counted here.
class SweepRun : public QObject {
    Q_OBJECT
public:
    static constexpr int kProgressIntervalMs = 200;

    /// `recorded` is what the file held already (resuming), by cell.
    SweepRun(const SweepRunOptions &options, BoardSession &session, Recorder &recorder,
             std::map<std::uint32_t, std::size_t> recorded, QObject *parent = nullptr);

    /// Writes the plan and starts (following the board: its next cell marker).
    void start();
    /// A manual rig: the rig is set to `cell`; its readings start now (a
    /// visit of it before is replaced: Redo). Ends a running visit first.
    void captureCell(std::uint32_t cell);
    /// A manual rig: ends the running visit (its readings so far stay
    /// recorded, the cell stays incomplete) until the next captureCell. A
    /// board that moves its rig itself cannot be paused: stop the sweep
    /// (finish) and resume it later instead.
    void pause();
    /// Feed: every sample the pipeline makes (other slots and neighbours
    /// than the source's are ignored).
    void addSample(const NeighbourSample &sample);
    /// Ends the run with failed(reason) unless it has ended already.
    void fail(const QString &reason);
    /// Ends a running visit; nothing follows.
    void finish();

    SweepProgress progress() const;

signals:
    void progressed(const reloki::SweepProgress &progress);
    void failed(const QString &reason);

private:
    void onFrame(const BoardFrame &frame);
    void startVisit(std::uint32_t cell);
    void endVisit();
    void report();

    SweepRunOptions m_options;
    BoardSession &m_session;
    QPointer<Recorder> m_recorder;
    std::map<std::uint32_t, std::size_t> m_readings;
    std::optional<std::uint32_t> m_capturing;
    /// Counted readings are those after this host time (a rig_cell marker).
    qint64 m_visitAfterUs = 0;
    qint64 m_lastReadingUs = 0;
    /// The visit ended last, and the host time its readings end before.
    struct ClosedVisit {
        std::uint32_t cell = 0;
        qint64 beforeUs = 0;
    };
    std::optional<ClosedVisit> m_closed;
    bool m_paused = false;
    bool m_ended = false;
    // The capture rate: gaps between a visit's readings, and their time.
    std::size_t m_ratedIntervals = 0;
    qint64 m_ratedUs = 0;
    qint64 m_firstRatedUs = 0;
    QTimer m_progressTimer;
};

} // namespace reloki

Q_DECLARE_METATYPE(reloki::SweepProgress)
Q_DECLARE_METATYPE(reloki::SweepRunOptions)
