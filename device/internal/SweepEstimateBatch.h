#pragma once

// A sweep's RPP reports estimated on every core (forEachSweepSample).

#include "BoardEstimator.h"
#include "Messages.h"
#include "NeighbourSample.h"

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace reloki {

/// Threads that run tasks in the order they were queued, and the thread
/// that waits for them running them too (runOne). Plain std threads and
/// locks, so that ThreadSanitizer sees every hand-off.
class SweepTaskPool {
public:
    /// One thread per core but the caller's, which reads the recording and
    /// runs tasks while it would wait: no more threads than cores.
    SweepTaskPool();
    /// Runs what is queued, then joins the threads.
    ~SweepTaskPool();
    SweepTaskPool(const SweepTaskPool &) = delete;
    SweepTaskPool &operator=(const SweepTaskPool &) = delete;

    void run(std::function<void()> task);
    /// Runs the task queued first on the calling thread; false when none is.
    bool runOne();

private:
    void work();
    /// The task queued first, taken off the queue; m_mutex held, queue not empty.
    std::function<void()> takeFirst();

    std::mutex m_mutex;
    std::condition_variable m_wake;
    std::deque<std::function<void()>> m_tasks;
    bool m_stopping = false;
    std::vector<std::thread> m_threads;
};

/// The RPP reports of a sweep waiting for their estimates. Each estimate
/// depends only on its report and its board's estimator, so a batch is
/// estimated in parts on the pool while the caller reads on; the samples
/// come back in the order the reports were added. The caller keeps every
/// estimator unchanged from start() to finish(), and finishes a started
/// batch before it is destroyed.
class SweepEstimateBatch {
public:
    struct Report {
        const BoardEstimator *estimator = nullptr;
        proto::RppReport report;
        qint64 hostUs = 0;
        std::uint64_t deviceUs = 0;
        int slot = 0;
        std::size_t cell = 0;
    };

    SweepEstimateBatch();
    SweepEstimateBatch(const SweepEstimateBatch &) = delete;
    SweepEstimateBatch &operator=(const SweepEstimateBatch &) = delete;

    void add(Report report) { m_reports.push_back(std::move(report)); }
    bool empty() const { return m_reports.empty(); }
    /// Estimates every report added since the last clear(), on the pool.
    void start(SweepTaskPool &pool);
    /// Waits for start()'s estimates, estimating queued parts meanwhile.
    void finish(SweepTaskPool &pool);
    const std::vector<Report> &reports() const { return m_reports; }
    /// After finish(): [i] is the estimate of reports()[i], its slot set
    /// (the list may run on past reports() with earlier batches' samples).
    const std::vector<NeighbourSample> &samples() const { return m_samples; }
    void clear() { m_reports.clear(); }

private:
    std::mutex m_mutex;
    std::condition_variable m_partDone;
    int m_partsLeft = 0; ///< started and not yet done
    std::vector<Report> m_reports;
    std::vector<NeighbourSample> m_samples;
};

} // namespace reloki
