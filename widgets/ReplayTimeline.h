#pragma once

#include <QColor>
#include <QSlider>
#include <QString>

#include <utility>
#include <vector>

namespace reloki {

/// The replay bar's time slider with the recording's markers on it: each
/// a coloured tick at its time; hovering one tells its name and time, and
/// clicking one (anywhere but on the handle) asks to seek there.
class ReplayTimeline : public QSlider {
    Q_OBJECT
public:
    struct Marker {
        int value = 0; ///< its place on the slider's range
        QString toolTip;
        QColor colour;
    };
    /// How near the pointer must be to a tick to hover or click it.
    static constexpr int kHitPixels = 4;

    explicit ReplayTimeline(QWidget *parent = nullptr);

    void setMarkers(std::vector<Marker> markers);
    const std::vector<Marker> &markers() const { return m_markers; }
    /// The x a value's tick is drawn at: where the handle's centre is for it.
    int xOfValue(int value) const;
    /// The marker nearest `x` within kHitPixels, or -1.
    int markerNear(int x) const;

signals:
    void markerClicked(int index);

protected:
    void paintEvent(QPaintEvent *event) override;
    bool event(QEvent *event) override;
    void mousePressEvent(QMouseEvent *event) override;

private:
    /// The handle's centre at the minimum and at the maximum.
    std::pair<int, int> ends() const;
    int xOf(int value, std::pair<int, int> ends) const;

    std::vector<Marker> m_markers;
};

} // namespace reloki
