#include "LinkCounters.h"

#include <QHBoxLayout>
#include <QLabel>

#include <algorithm>

namespace reloki {

LinkCounters::LinkCounters(QWidget *parent) : QWidget(parent)
{
    setObjectName(QStringLiteral("linkCounters"));
    auto *row = new QHBoxLayout(this);
    row->setContentsMargins(0, 0, 0, 0);
    row->setSpacing(12);
    m_framesPerS =
        addCounter("framesPerSecond", tr("Frames received per second from every board, over the last second"));
    m_kBPerS = addCounter("kilobytesPerSecond",
                          tr("Kilobytes received per second over every board's link, over the last second"));
    m_frames = addCounter("frameCount", tr("Frames received from every board since the station started"));
    m_badFrames = addCounter("badFrameCount", tr("Bad frames: frames that failed their CRC check or could not be "
                                                 "decoded (Board health counts them per board)"));
    m_gaps = addCounter("sequenceGapCount", tr("Sequence gaps: places where a board's frame sequence number "
                                               "skipped, so frames were lost on the link"));
    m_rateClock.start();
    setTotals(0, 0, 0, 0);
}

QLabel *LinkCounters::addCounter(const char *name, const QString &tip)
{
    auto *label = new QLabel(this);
    label->setObjectName(QLatin1String(name));
    label->setToolTip(tip);
    layout()->addWidget(label);
    return label;
}

void LinkCounters::setTotals(std::uint64_t frames, std::uint64_t bytes, std::uint64_t badFrames, std::uint64_t gaps)
{
    const qint64 elapsedMs = m_rateClock.elapsed();
    if (elapsedMs >= 1000) {
        m_framesPerSValue = double(frames - std::min(frames, m_rateFrames)) * 1000.0 / double(elapsedMs);
        m_bytesPerSValue = double(bytes - std::min(bytes, m_rateBytes)) * 1000.0 / double(elapsedMs);
        m_rateFrames = frames;
        m_rateBytes = bytes;
        m_rateClock.restart();
    }
    m_framesPerS->setText(tr("%1 frames/s").arg(m_framesPerSValue, 0, 'f', 0));
    m_kBPerS->setText(tr("%1 kB/s").arg(m_bytesPerSValue / 1000.0, 0, 'f', 1));
    m_frames->setText(tr("%1 frames").arg(frames));
    m_badFrames->setText(tr("%1 bad").arg(badFrames));
    m_gaps->setText(tr("%1 gaps").arg(gaps));
}

} // namespace reloki
