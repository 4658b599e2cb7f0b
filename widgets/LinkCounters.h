#pragma once

#include <QElapsedTimer>
#include <QWidget>

#include <cstdint>

class QLabel;

namespace reloki {

/// The status bar's link counters over every board: frames/s and kB/s
/// (taken over a second or more), frames, bad frames and sequence gaps,
/// each a label of its own whose tooltip says what it counts.
class LinkCounters : public QWidget {
    Q_OBJECT
public:
    explicit LinkCounters(QWidget *parent = nullptr);

    /// The totals now, summed over the boards.
    void setTotals(std::uint64_t frames, std::uint64_t bytes, std::uint64_t badFrames, std::uint64_t gaps);

private:
    QLabel *addCounter(const char *name, const QString &tip);

    QLabel *m_framesPerS = nullptr;
    QLabel *m_kBPerS = nullptr;
    QLabel *m_frames = nullptr;
    QLabel *m_badFrames = nullptr;
    QLabel *m_gaps = nullptr;
    // Totals at the last rate update.
    QElapsedTimer m_rateClock;
    std::uint64_t m_rateFrames = 0;
    std::uint64_t m_rateBytes = 0;
    double m_framesPerSValue = 0.0;
    double m_bytesPerSValue = 0.0;
};

} // namespace reloki
