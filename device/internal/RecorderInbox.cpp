#include "RecorderInbox.h"

#include "HostClock.h"

namespace reloki {

RecordedStationEstimate::RecordedStationEstimate(const NeighbourSample &sample)
    : boardId(sample.boardId), phaseRad(sample.phaseRad), status(sample.station.status), mask(sample.station.mask),
      azEl(sample.station.azEl), position(sample.position), hasPosition(sample.hasBearing())
{}

void RecorderInbox::push(RecorderItem item)
{
    if (!accepting.load(std::memory_order_relaxed))
        return;
    const std::lock_guard lock(itemsMutex);
    if (!accepting.load(std::memory_order_relaxed))
        return;
    if (items.size() >= Recorder::kMaxQueuedItems) {
        overflowed = true;
        accepting.store(false);
        return;
    }
    items.push_back(std::move(item));
    if (items.size() == Recorder::kWakeItems && wakeWorker)
        wakeWorker();
}

RecorderStats RecorderInbox::snapshot() const
{
    const std::lock_guard lock(statsMutex);
    RecorderStats copy = stats;
    if (startedUs != 0) {
        const qint64 end = copy.recording || stoppedUs == 0 ? hostTimeUs() : stoppedUs;
        copy.durationS = static_cast<double>(end - startedUs) / 1e6;
    }
    return copy;
}

} // namespace reloki
