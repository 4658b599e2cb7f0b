#pragma once

#include <QObject>
#include <QString>

class QChart;
class QFont;
class QValueAxis;

namespace reloki {

/// Keeps a chart's value axis readable on any screen: ticks at round steps
/// anchored at zero (1, 2 or 5 times a power of ten; for angles also 15,
/// 30, 45, 90 or 180 degrees), no more of them than the plot's length
/// leaves room for (Qt Charts elides labels that would touch to "..."),
/// each labelled with the decimals its step needs and the unit, so the
/// axis needs no title. It follows the axis's range and the plot's size by
/// itself. Every chart of the window uses it on every value axis.
class ReadableAxis : public QObject {
    Q_OBJECT
public:
    enum class Steps { Decimal, Degrees };

    /// `axis` is already added to `chart`, which owns this helper.
    ReadableAxis(QChart *chart, QValueAxis *axis, const QString &unit, Steps steps = Steps::Decimal);

    /// The round step of at most `labels` labels over `span`.
    static double stepFor(double span, int labels, Steps steps);

    /// A step and the printf format of its labels (decimals and unit).
    struct Scale {
        double step = 0.0;
        QString format;
    };
    /// The scale of an axis from `min` to `max` that is `lengthPx` long,
    /// labelled in `font`; `previous` is the format in use (a label's width
    /// depends on its decimals, which depend on the step). Empty when the
    /// range or the length is empty.
    static Scale scaleFor(double min, double max, double lengthPx, Qt::Orientation orientation, const QFont &font,
                          const QString &unit, Steps steps, const QString &previous);
    /// The step in use now (0 before the plot has a size).
    double step() const { return m_step; }

private:
    void update();

    QChart *m_chart;
    QValueAxis *m_axis;
    QString m_unit;
    Steps m_steps;
    double m_step = 0.0;
    bool m_updating = false;
};

} // namespace reloki
