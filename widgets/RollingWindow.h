#pragma once

#include <QObject>
#include <QString>

#include <cstddef>
#include <utility>

class QBoxLayout;
class QDoubleSpinBox;
class QToolButton;
class QWidget;

namespace reloki {

/// The time axis of a live chart: a rolling window of the last N seconds,
/// freeze (samples keep buffering while the drawing stays at the freeze
/// instant), live or left by a zoom, the time origin in host time; and its
/// controls (window spin box, Freeze, Live, Clear). The chart owns its
/// buffers and draws; this decides which span of time it draws.
class RollingWindow : public QObject {
    Q_OBJECT
public:
    static constexpr double kMinSeconds = 1.0;

    /// The controls are children of `parent`, named "<prefix>Window",
    /// "<prefix>Freeze", "<prefix>Live" and "<prefix>Clear"; `clearTip` is
    /// the Clear button's tooltip.
    RollingWindow(const QString &namePrefix, double seconds, const QString &clearTip, QWidget *parent);

    /// Adds "Window", the spin box and the three buttons to `layout`.
    void addControls(QBoxLayout *layout);

    /// The snapshot time of the latest refresh.
    void setNow(qint64 hostUs) { m_nowUs = hostUs; }
    /// A sample arrived: the newest host time known.
    void noteSample(qint64 hostUs) { m_lastSampleUs = hostUs; }
    qint64 lastSampleUs() const { return m_lastSampleUs; }
    /// x = 0 is the oldest time noted (host us, > 0).
    void noteOrigin(qint64 hostUs);
    bool hasOrigin() const { return m_originUs != 0; }
    /// Another source (a new selection): no sample seen yet, live again.
    void restart(bool keepOrigin);

    double toSeconds(qint64 hostUs) const { return static_cast<double>(hostUs - m_originUs) / 1e6; }
    qint64 toHostUs(double seconds) const;
    /// The newest time drawn: the freeze instant when frozen, else now.
    qint64 drawnUntilUs() const;
    /// The newest sample time the legends show: the freeze instant when
    /// frozen, else the newest of all.
    qint64 shownUntilUs() const;
    /// The live time range [end - window, end] in seconds, end at drawnUntilUs().
    std::pair<double, double> liveRange() const;
    /// Whether liveRange() lies a pixel or more from [shownMin, shownMax]
    /// drawn `widthPx` wide: less would look the same.
    bool movesByAPixel(double shownMin, double shownMax, double widthPx) const;
    /// What a chart keeps: the longest window's span, in us.
    static qint64 maxWindowUs();
    /// Drops from the front of a chart's buffer (oldest first, by
    /// hostTimeUs) what no window can show, older than the longest window
    /// before the newest time drawn (the freeze's when frozen), and past
    /// `maxKept` entries the oldest.
    template <typename Buffer>
    void dropUnshowable(Buffer &buffer, std::size_t maxKept) const
    {
        const qint64 oldestShownUs = drawnUntilUs() - maxWindowUs();
        while (!buffer.empty() && (buffer.size() > maxKept || buffer.front().hostTimeUs < oldestShownUs))
            buffer.pop_front();
    }

    double seconds() const { return m_seconds; }
    /// Clamped to [kMinSeconds, TimeChartView::kMaxWindowSeconds]; a new
    /// window means "show me the last N seconds", so it goes live again.
    void setSeconds(double seconds);
    bool isFrozen() const { return m_frozen; }
    void setFrozen(bool frozen);
    bool isLive() const { return m_live; }
    /// Follows the newest data again (and unfreezes).
    void jumpToLive();
    /// The user zoomed or panned: the range is theirs until jumpToLive().
    void leaveLive();
    /// The owner dropped its buffers: while frozen, what arrives next waits
    /// for the unfreeze.
    void cleared();

signals:
    /// Draw again: the window, the freeze or live mode changed.
    void redrawNeeded();
    /// The user pressed Clear.
    void clearRequested();

private:
    void updateControls();

    qint64 m_lastSampleUs = 0;
    qint64 m_originUs = 0;
    qint64 m_nowUs = 0;
    qint64 m_frozenAtUs = 0;
    double m_seconds;
    bool m_frozen = false;
    bool m_live = true;

    QWidget *m_parent;
    QDoubleSpinBox *m_spin;
    QToolButton *m_freezeButton;
    QToolButton *m_liveButton;
    QToolButton *m_clearButton;
};

} // namespace reloki
