#pragma once

#include <QChartView>

#include <optional>

class QGraphicsLineItem;
class QGraphicsTextItem;
class QValueAxis;

namespace reloki {

/// A QChartView for live time plots: horizontal rubber-band and wheel zoom
/// (the y limits stay as the chart fixed them) and a value cursor, a
/// vertical line that follows the mouse with a text beside it that the
/// owning chart fills in.
class TimeChartView : public QChartView {
    Q_OBJECT
public:
    /// `timeAxis` is the chart's x axis, already attached to `chart`.
    TimeChartView(QChart *chart, QValueAxis *timeAxis, QWidget *parent = nullptr);

    /// The cursor's time, while the mouse is over the plot area.
    std::optional<double> cursorTime() const { return m_cursorTime; }
    /// Places the cursor as if the mouse were at `time` (tests, keyboard).
    void setCursorTime(std::optional<double> time);
    /// Rich text shown beside the cursor line.
    void setCursorText(const QString &html);
    /// The cursor's text as plain text (empty when hidden).
    QString cursorText() const;

    /// Whether Qt Charts can draw series with OpenGL here: not on the
    /// offscreen or minimal platforms (QOpenGLWidget crashes there) and only
    /// when a context can be created.
    static bool openGlAvailable();

    /// A silence this long (the stale timeout) is a gap in a live trace, not
    /// a line.
    static constexpr qint64 kSilenceGapUs = 2'000'000;
    /// The longest rolling window: the station keeps 120 s per neighbour.
    static constexpr double kMaxWindowSeconds = 120.0;

signals:
    /// The user zoomed or panned the time axis (the chart leaves live mode).
    void userZoomed();
    void cursorMoved(double time);
    void cursorLeft();

protected:
    void wheelEvent(QWheelEvent *event) override;
    void mouseMoveEvent(QMouseEvent *event) override;
    void mouseReleaseEvent(QMouseEvent *event) override;
    void leaveEvent(QEvent *event) override;
    void resizeEvent(QResizeEvent *event) override;

private:
    void placeCursor();

    QValueAxis *m_timeAxis;
    QGraphicsLineItem *m_cursorLine;
    QGraphicsTextItem *m_cursorText;
    std::optional<double> m_cursorTime;
};

} // namespace reloki
