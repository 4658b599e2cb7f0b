#pragma once

#include "ScenarioConfig.h"
#include "StationBenchLoad.h"

#include <QObject>
#include <QString>
#include <QTimer>

#include <cstdint>
#include <vector>

class QEvent;

namespace reloki {

class BenchWindow;
class PipelineHost;
class StationState;

/// What one `reloki-station --bench` run measured. Times are the GUI
/// thread's; latencies run from a sample's host timestamp (its bytes read
/// off the link) to the end of the first repaint after the refresh that
/// took it in.
struct StationBenchReport {
    StationBenchLoad load;
    bool scene3d = false; ///< the OpenGL 3D view (not the placeholder)
    double warmUpS =
        0.0; ///< start to the measurement: every neighbour on screen, then the trails' time to fill (at least a second)
    double measuredS = 0.0;
    int neighboursSeen = 0; ///< of load.neighbours * load.boards
    std::uint64_t samplesShown = 0;
    double sampleRateHz = 0.0; ///< samples reaching the station per second, all neighbours together
    int refreshes = 0;
    int repaints = 0;
    int refreshTicksDue = 0;
    double frameTimeMedianMs = 0.0; ///< one refresh and the repaints it caused
    double frameTimeP99Ms = 0.0;
    double frameTimeMaxMs = 0.0;
    double refreshMedianMs = 0.0; ///< the refresh part of a frame: snapshot and every view's update
    double repaintMedianMs = 0.0; ///< the repaint part: painting and flushing the window
    double latencyP50Ms = 0.0;
    double latencyP99Ms = 0.0;
    /// Refresh ticks due that got no repaint of their own: ticks the timer
    /// merged because the thread was busy, and refreshes whose picture was
    /// first shown together with the next one's.
    int framesCoalesced = 0;
    /// How late the station read the boards' frames (median over the first
    /// and the last second, against the run's best): a pipeline that falls
    /// behind reads ever later.
    double latenessStartMs = 0.0;
    double latenessEndMs = 0.0;
    /// Frames the station falls further behind by over the run: the
    /// lateness growth times the sample rate (0: no backlog building up).
    double backlogGrowth = 0.0;
    std::uint64_t retainedSamplesStart = 0; ///< in the StationState, bounded by its retention
    std::uint64_t retainedSamplesEnd = 0;
    std::uint64_t linkFramesLost = 0; ///< sequence gaps and bad frames on the links
    double cpuShare = 0.0;            ///< process CPU time over wall time (2.0: both cores busy)
    double guiCpuShare = 0.0;         ///< the GUI thread's CPU time over wall time
    double peakRssMb = 0.0;           ///< VmHWM
    /// CPU time per frame (process and GUI thread): what a frame costs,
    /// whatever else the machine runs.
    double cpuMsPerFrame = 0.0;
    double guiCpuMsPerFrame = 0.0;

    /// Something was shown and timed (else the figures mean nothing).
    bool measuredAnything() const { return refreshes > 0 && samplesShown > 0; }
    /// The figures with their budgets, one per line.
    QString table() const;
    /// The figures as one line of JSON.
    QString json() const;
};

/// `reloki-station --bench`: runs the real window on the bench-load
/// simulated boards and times it through one probe, the window's refresh
/// (BenchWindow::connectRefreshed), and an event filter around its repaints. While it measures it
/// only stores timestamps; the statistics are computed once at the end.
class StationBench : public QObject {
    Q_OBJECT
public:
    /// Time after every neighbour first shows, so that first-frame costs
    /// (GL buffers, chart series) stay out of the figures; longer when the
    /// trails need longer to fill (the load's trail seconds), so that the
    /// figures are those of full trails.
    static constexpr int kSettleMs = 1000;
    /// Measuring starts after this even when some neighbour never showed
    /// (the time the trails then take to fill comes on top).
    static constexpr int kMaxWarmUpMs = 30000;
    /// After the measured time the bench waits for one more refresh and
    /// repaint, so that the last samples are timed too, but not longer.
    static constexpr int kMaxDrainMs = 30000;

    /// The simulated world of a bench run.
    static sim::ScenarioConfig scenario(const StationBenchLoad &load);
    /// Connects the pipeline to every listening board of the scenario, the
    /// first one in slot 0 (the frame the 3D view opens on).
    static void addBoards(PipelineHost &pipeline, const StationBenchLoad &load);

    StationBench(BenchWindow &window, const StationState &state, const StationBenchLoad &load,
                 QObject *parent = nullptr);
    ~StationBench() override;

    /// Sets the window up for the run (trails, title) and starts the
    /// warm-up; finished() follows after the warm-up, `durationS` and the
    /// repaint that shows the last of its samples.
    void start();
    const StationBenchReport &report() const { return m_report; }

signals:
    void finished();

protected:
    bool eventFilter(QObject *watched, QEvent *event) override;

private:
    struct Refresh {
        qint64 takenHostUs;
        qint64 endHostUs;
        qint64 newestSampleHostUs; ///< the newest in this or any earlier snapshot
    };
    struct Repaint {
        qint64 startHostUs;
        qint64 endHostUs;
    };
    struct CpuTimes {
        double processS;
        double threadS;
    };

    enum class Phase { WarmingUp, Settling, Measuring, Draining, Done };
    /// Every neighbour shows (or the warm-up's limit passed): wait for the
    /// trails to fill, then measure.
    void settle();
    /// How long the trails take to fill once every neighbour shows.
    int settleMs() const;

    void onRefreshed(qint64 takenHostUs, qint64 newestSampleHostUs);
    void beginMeasuring();
    void endMeasuring();
    void finish();
    bool recording() const { return m_phase == Phase::Measuring || m_phase == Phase::Draining; }
    int neighboursOnScreen() const;
    std::uint64_t retainedSamples() const;
    void computeFrames();
    void computeSamples();
    static CpuTimes cpuTimes();

    BenchWindow &m_window;
    const StationState &m_state;
    StationBenchReport m_report;
    QTimer m_warmUpLimit;
    QTimer m_duration;
    QTimer m_drainLimit;
    Phase m_phase = Phase::WarmingUp;
    int m_repaintDepth = 0;
    qint64 m_startHostUs = 0;
    qint64 m_settleStartHostUs = 0; ///< when the neighbours were all on screen
    qint64 m_measureStartHostUs = 0;
    qint64 m_measureEndHostUs = 0;
    qint64 m_newestSampleHostUs = 0;
    CpuTimes m_cpuAtStart{};
    std::vector<Refresh> m_refreshes;
    std::vector<Repaint> m_repaints;
};

} // namespace reloki
