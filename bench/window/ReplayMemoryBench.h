#pragma once

#include <QElapsedTimer>
#include <QObject>
#include <QString>
#include <QTimer>

#include <vector>

namespace reloki {

class BenchWindow;
class ReplayController;
class StationState;

/// What one `reloki-station --bench --replay FILE` run measured: the window
/// replaying a recording as fast as possible into its live views, and its
/// resident memory along the way.
struct ReplayMemoryReport {
    /// The growth the budget allows, from full histories to the end.
    static constexpr double kBudgetGrowthPercent = 10.0;

    QString path;
    bool scene3d = false;             ///< the OpenGL 3D view (not the placeholder)
    double sessionS = 0.0;            ///< the recording's span
    double replayWallS = 0.0;         ///< from each pass's start to its last frame, summed
    double filledAtS = 0.0;           ///< session time of the first sample with every history full
    int refreshes = 0;                ///< view refreshes during the replay
    double rssOpenMb = 0.0;           ///< resident memory when the replay starts
    double rssFilledMb = 0.0;         ///< ... once the histories are full
    double rssEndMb = 0.0;            ///< ... at the end of the last pass
    double peakRssMb = 0.0;           ///< VmHWM
    int passes = 1;                   ///< times the recording is replayed, end to end
    std::vector<double> rssPassEndMb; ///< resident memory at the end of each pass
    bool finished = false;            ///< every pass reached the recording's end

    /// Session seconds replayed per wall second, over every pass.
    double speedup() const { return replayWallS > 0.0 ? passes * sessionS / replayWallS : 0.0; }
    /// From full histories to the end of the first pass, in percent of the former.
    double growthPercent() const;
    bool meetsBudget() const { return growthPercent() < kBudgetGrowthPercent; }
    /// From the end of the first pass to the end of the last, in percent:
    /// what a longer run adds once the first pass has filled everything.
    double laterPassesGrowthPercent() const;
    QString table() const;
    /// One line of JSON.
    QString json() const;
};

/// Drives a replaying window for the memory bench: once the recording is
/// open it sets the speed to as fast as possible, samples the resident set
/// twenty times a second with the replay position, plays the recording
/// again from the start for each further pass, and finishes a little after
/// the last frame of the last pass so that the views show it.
class ReplayMemoryBench : public QObject {
    Q_OBJECT
public:
    ReplayMemoryBench(BenchWindow &window, ReplayController &replay, const StationState &state, int passes,
                      bool scene3d, QObject *parent = nullptr);

    void start();
    const ReplayMemoryReport &report() const { return m_report; }

signals:
    /// The replay ended (or failed: report().finished is false).
    void finished();

private:
    struct Sample {
        qint64 positionUs = 0;
        double rssMb = 0.0;
    };
    void onOpened();
    void onPassEnded();
    void sample();
    void finish();

    BenchWindow &m_window;
    ReplayController &m_replay;
    const StationState &m_state;
    ReplayMemoryReport m_report;
    QTimer m_sampler;
    QElapsedTimer m_clock;
    std::vector<Sample> m_samples;
    qint64 m_passStartMs = 0; ///< on m_clock
    qint64 m_replayMs = 0;    ///< time spent replaying, over the passes so far
    bool m_ending = false;
};

} // namespace reloki
