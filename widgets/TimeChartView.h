#pragma once

#include <QChartView>
#include <QImage>

#include <cstdint>
#include <functional>
#include <optional>

class QGraphicsLineItem;
class QGraphicsTextItem;
class QMenu;
class QValueAxis;

namespace reloki {

/// A QChartView for live time plots: horizontal rubber-band and wheel zoom
/// (the y limits stay as the chart fixed them) and a value cursor, a
/// vertical line that follows the mouse with a text beside it that the
/// owning chart fills in. Its context menu saves the plot as a PNG
/// (ViewExport) and zooms out.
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

    /// Doubles the time span about its middle (the chart leaves live mode).
    void zoomOut();

    /// The start of the file name "Save as PNG…" suggests, e.g. "range".
    void setExportName(const QString &name) { m_exportName = name; }
    QString exportName() const { return m_exportName; }
    /// What "Save as PNG…" saves: by default the view as shown; a chart can
    /// hand in more (the plot with its legend).
    void setExportPicture(std::function<QImage()> picture) { m_exportPicture = std::move(picture); }
    QImage exportPicture();
    /// The context menu: "Save as PNG…" (objectName "savePngAction") and
    /// "Zoom out" ("zoomOutAction").
    QMenu *createContextMenu(QWidget *parent);

    /// Whether Qt Charts' OpenGL series pay here: only when a context can
    /// be created on a GPU. Not on the offscreen or minimal platforms
    /// (QOpenGLWidget crashes there), and not on a software rasteriser: the
    /// QOpenGLWidget those series draw in makes every repaint compose the
    /// whole window through OpenGL, which in software costs far more than
    /// the decimated traces drawn without it (docs/performance.md). Probed
    /// once.
    static bool openGlSeriesPay();

    /// A silence this long (the stale timeout) is a gap in a live trace, not
    /// a line.
    static constexpr qint64 kSilenceGapUs = 2'000'000;
    /// Whether a neighbour's sample starts a new line after the one it
    /// follows (time and RPP sequence number): a reboot, a silence, or RPPs
    /// of that neighbour missing in between (lost on the link or in the
    /// air). Missing data is a gap, never a line drawn across it.
    static bool startsGap(bool newSegment, qint64 hostTimeUs, std::uint16_t rppSeq, qint64 previousHostUs,
                          std::uint16_t previousRppSeq)
    {
        // The sequence wraps at 65536; only a step forward of 2 or more is
        // a loss (a repeat or a step back is a board's restart, or no sequence).
        const auto step = static_cast<std::uint16_t>(rppSeq - previousRppSeq);
        return newSegment || hostTimeUs - previousHostUs > kSilenceGapUs || (step > 1 && step < 0x8000);
    }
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
    void contextMenuEvent(QContextMenuEvent *event) override;

private:
    void placeCursor();

    QValueAxis *m_timeAxis;
    QGraphicsLineItem *m_cursorLine;
    QGraphicsTextItem *m_cursorText;
    std::optional<double> m_cursorTime;
    QString m_cursorHtml;
    QString m_exportName = QStringLiteral("chart");
    std::function<QImage()> m_exportPicture;
};

} // namespace reloki
