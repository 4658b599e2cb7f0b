#include "ReadableAxis.h"

#include "NiceNumbers.h"

#include <QChart>
#include <QFontMetricsF>
#include <QLocale>
#include <QValueAxis>

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>

namespace reloki {

namespace {

/// Qt Charts gives each label its share of the axis less this on each side.
constexpr double kLabelPaddingPx = 4.0;
/// Space between two labels, so that they read as two.
constexpr double kLabelGapPx = 6.0;
/// Angle steps past 10 degrees: the ones a protractor has.
constexpr std::array<double, 6> kDegreeSteps{15.0, 30.0, 45.0, 90.0, 180.0, 360.0};

double ticksWithin(double min, double max, double step)
{
    return std::floor(max / step + 1e-9) - std::ceil(min / step - 1e-9) + 1.0;
}

/// The round step below `step`.
double smallerStep(double step, ReadableAxis::Steps steps)
{
    if (steps == ReadableAxis::Steps::Degrees && step > 10.0) {
        const auto it = std::find(kDegreeSteps.begin(), kDegreeSteps.end(), step);
        return it == kDegreeSteps.begin() || it == kDegreeSteps.end() ? 10.0 : *std::prev(it);
    }
    return niceNumberAtMost(step * (1.0 - 1e-6));
}

} // namespace

ReadableAxis::ReadableAxis(QChart *chart, QValueAxis *axis, const QString &unit, Steps steps)
    : QObject(chart), m_chart(chart), m_axis(axis), m_unit(unit), m_steps(steps)
{
    m_axis->setTickType(QValueAxis::TicksDynamic);
    m_axis->setTickAnchor(0.0);
    m_axis->setTitleVisible(false); // the unit is on every label
    // Qt Charts formats labels through Latin-1 unless it localises them:
    // localised in the C locale, the numbers read as printf writes them
    // and a unit such as the degree sign stays as written.
    m_chart->setLocalizeNumbers(true);
    m_chart->setLocale(QLocale::c());
    connect(m_axis, &QValueAxis::rangeChanged, this, &ReadableAxis::update);
    connect(m_axis, &QValueAxis::labelsFontChanged, this, &ReadableAxis::update);
    connect(m_chart, &QChart::plotAreaChanged, this, &ReadableAxis::update);
    update();
}

double ReadableAxis::stepFor(double span, int labels, Steps steps)
{
    const double raw = span / std::max(1, labels - 1);
    if (steps == Steps::Degrees && raw > 10.0) {
        const auto it = std::find_if(kDegreeSteps.begin(), kDegreeSteps.end(), [raw](double s) { return s >= raw; });
        if (it != kDegreeSteps.end())
            return *it;
    }
    return niceNumberAtLeast(raw);
}

ReadableAxis::Scale ReadableAxis::scaleFor(double min, double max, double lengthPx, Qt::Orientation orientation,
                                           const QFont &font, const QString &unit, Steps steps, const QString &previous)
{
    const double span = max - min;
    if (!(span > 0.0) || !std::isfinite(span) || !(lengthPx > 0.0))
        return {};
    const QFontMetricsF metrics(font);
    const auto labelRoom = [&](const QString &format) {
        if (orientation == Qt::Vertical)
            return metrics.height() + 2.0 * kLabelPaddingPx + kLabelGapPx;
        double widest = 0.0;
        for (const double value : {min, max, -std::max(std::abs(min), std::abs(max))})
            widest = std::max(widest, metrics.horizontalAdvance(QString::asprintf(qPrintable(format), value)));
        return widest + 2.0 * kLabelPaddingPx + kLabelGapPx;
    };
    const auto formatFor = [&](double step) {
        const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
        QString format = QStringLiteral("%.%1f").arg(decimals);
        if (!unit.isEmpty())
            format += (steps == Steps::Degrees ? QString() : QStringLiteral(" ")) + unit;
        return format;
    };
    Scale scale{0.0, previous.isEmpty() ? formatFor(1.0) : previous};
    for (int pass = 0; pass < 2; ++pass) {
        const int labels = static_cast<int>(lengthPx / labelRoom(scale.format));
        scale.step = stepFor(span, labels, steps);
        // Two ticks at least, or the labels give no scale: a step too long
        // for the range leaves one.
        while (ticksWithin(min, max, scale.step) < 2 && scale.step > span * 1e-3)
            scale.step = smallerStep(scale.step, steps);
        scale.format = formatFor(scale.step);
    }
    return scale;
}

void ReadableAxis::update()
{
    if (m_updating)
        return;
    const QRectF plot = m_chart->plotArea();
    const Qt::Orientation orientation = m_axis->orientation();
    const Scale scale =
        scaleFor(m_axis->min(), m_axis->max(), orientation == Qt::Vertical ? plot.height() : plot.width(), orientation,
                 m_axis->labelsFont(), m_unit, m_steps, m_axis->labelFormat());
    if (!(scale.step > 0.0))
        return;
    m_updating = true;
    m_step = scale.step;
    m_axis->setTickInterval(scale.step);
    // Qt Charts lays the whole chart out again on every label format it is
    // given, the same one included.
    if (scale.format != m_axis->labelFormat())
        m_axis->setLabelFormat(scale.format);
    m_updating = false;
}

} // namespace reloki
