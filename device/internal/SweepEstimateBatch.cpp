#include "SweepEstimateBatch.h"

#include <algorithm>

namespace reloki {

namespace {

// Enough parts for the pool's threads to share a batch evenly, few enough
// that a part's hand-off costs little against its estimates.
constexpr std::size_t kReportsPerPart = 128;

} // namespace

SweepTaskPool::SweepTaskPool()
{
    const unsigned cores = std::thread::hardware_concurrency();
    const unsigned threads = cores > 1 ? cores - 1 : 1;
    for (unsigned i = 0; i < threads; ++i)
        m_threads.emplace_back([this] { work(); });
}

SweepTaskPool::~SweepTaskPool()
{
    {
        const std::lock_guard lock(m_mutex);
        m_stopping = true;
    }
    m_wake.notify_all();
    for (std::thread &thread : m_threads)
        thread.join();
}

void SweepTaskPool::run(std::function<void()> task)
{
    {
        const std::lock_guard lock(m_mutex);
        m_tasks.push_back(std::move(task));
    }
    m_wake.notify_one();
}

std::function<void()> SweepTaskPool::takeFirst()
{
    std::function<void()> task = std::move(m_tasks.front());
    m_tasks.pop_front();
    return task;
}

bool SweepTaskPool::runOne()
{
    std::function<void()> task;
    {
        const std::lock_guard lock(m_mutex);
        if (m_tasks.empty())
            return false;
        task = takeFirst();
    }
    task();
    return true;
}

void SweepTaskPool::work()
{
    for (;;) {
        std::function<void()> task;
        {
            std::unique_lock lock(m_mutex);
            m_wake.wait(lock, [this] { return m_stopping || !m_tasks.empty(); });
            if (m_tasks.empty())
                return; // stopping, and nothing left to run
            task = takeFirst();
        }
        task();
    }
}

SweepEstimateBatch::SweepEstimateBatch()
{
    m_reports.reserve(4096);
    m_samples.reserve(4096);
}

void SweepEstimateBatch::start(SweepTaskPool &pool)
{
    // Grown, never shrunk: a sample is overwritten, not built again.
    if (m_samples.size() < m_reports.size())
        m_samples.resize(m_reports.size());
    const int parts = static_cast<int>((m_reports.size() + kReportsPerPart - 1) / kReportsPerPart);
    {
        const std::lock_guard lock(m_mutex);
        m_partsLeft += parts;
    }
    for (std::size_t begin = 0; begin < m_reports.size(); begin += kReportsPerPart) {
        const std::size_t end = std::min(begin + kReportsPerPart, m_reports.size());
        pool.run([this, begin, end] {
            for (std::size_t i = begin; i < end; ++i) {
                const Report &r = m_reports[i];
                m_samples[i] = r.estimator->estimate(r.report, r.hostUs, r.deviceUs);
                m_samples[i].slot = r.slot;
            }
            const std::lock_guard lock(m_mutex);
            if (--m_partsLeft == 0)
                m_partDone.notify_all();
        });
    }
}

void SweepEstimateBatch::finish(SweepTaskPool &pool)
{
    for (;;) {
        {
            const std::lock_guard lock(m_mutex);
            if (m_partsLeft == 0)
                return;
        }
        // Queued first is this batch's, or a later one's: either helps.
        if (!pool.runOne())
            break;
    }
    std::unique_lock lock(m_mutex);
    m_partDone.wait(lock, [this] { return m_partsLeft == 0; });
}

} // namespace reloki
