#include "CovarianceHeatmap.h"

#include <QMouseEvent>
#include <QPainter>
#include <QToolTip>

#include <algorithm>
#include <array>
#include <cmath>

namespace reloki {

namespace {

constexpr int kMargin = 8;
constexpr int kAxisLeft = 62;   // the elevation axis's name and labels
constexpr int kAxisBottom = 30; // azimuth labels and the axis name
constexpr int kTitleHeight = 18;
constexpr int kBarWidth = 16;
constexpr int kBarArea = 96; // bar, its labels and the metric's name
constexpr int kLegendHeight = 22;
constexpr double kSameValue = 1e-6; // pan/tilt values closer than this are one column/row

// A perceptually even scale that reads in grey too (viridis stops).
constexpr std::array<std::array<int, 3>, 5> kScaleStops{
    {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}}};

const QColor kGreen(46, 160, 67);
const QColor kYellow(230, 190, 40);
const QColor kRed(210, 50, 40);

QColor classColour(CellClass cellClass)
{
    switch (cellClass) {
    case CellClass::Green:
        return kGreen;
    case CellClass::Yellow:
        return kYellow;
    case CellClass::Red:
        return kRed;
    case CellClass::None:
        break;
    }
    return {};
}

QString className(CellClass cellClass)
{
    switch (cellClass) {
    case CellClass::Green:
        return CovarianceHeatmap::tr("A better (green)");
    case CellClass::Yellow:
        return CovarianceHeatmap::tr("comparable (yellow)");
    case CellClass::Red:
        return CovarianceHeatmap::tr("B better (red)");
    case CellClass::None:
        break;
    }
    return CovarianceHeatmap::tr("not comparable");
}

void insertDistinct(std::vector<double> &values, double value)
{
    const auto it = std::lower_bound(values.begin(), values.end(), value - kSameValue);
    if (it == values.end() || std::abs(*it - value) > kSameValue)
        values.insert(it, value);
}

int indexOf(const std::vector<double> &values, double value)
{
    const auto it = std::lower_bound(values.begin(), values.end(), value - kSameValue);
    if (it == values.end() || std::abs(*it - value) > kSameValue)
        return -1;
    return static_cast<int>(it - values.begin());
}

QString number(double value, int decimals = 1) { return QString::number(value, 'f', decimals); }

QString cellText(const SweepCellTruth &cell)
{
    return CovarianceHeatmap::tr("pan %1 deg, tilt %2 deg, range %3 m")
        .arg(number(cell.panDeg), number(cell.tiltDeg), number(cell.rangeM, 2));
}

QString countText(const CellFigures &figures)
{
    return CovarianceHeatmap::tr("%n reading(s)", nullptr, figures.readings) +
           CovarianceHeatmap::tr(", %n without a position", nullptr, figures.noBearing);
}

/// Few values are all labelled; many at multiples of `step`, always with both ends.
bool isTick(const std::vector<double> &values, std::size_t index, double step)
{
    constexpr std::size_t kLabelEveryValueUpTo = 9;
    if (values.size() <= kLabelEveryValueUpTo || index == 0 || index + 1 == values.size())
        return true;
    const double ratio = values[index] / step;
    return std::abs(ratio - std::round(ratio)) < 1e-6;
}

} // namespace

CovarianceHeatmap::CovarianceHeatmap(QWidget *parent) : QWidget(parent)
{
    setObjectName(QStringLiteral("covarianceHeatmap"));
    setMouseTracking(true);
    setAttribute(Qt::WA_OpaquePaintEvent);
}

void CovarianceHeatmap::setMap(std::vector<CellFigures> figures)
{
    m_figures = std::move(figures);
    m_comparison.reset();
    rebuildAxes();
}

void CovarianceHeatmap::setComparison(MapComparison comparison)
{
    m_figures.clear();
    m_comparison = std::move(comparison);
    rebuildAxes();
}

void CovarianceHeatmap::clear()
{
    m_figures.clear();
    m_comparison.reset();
    rebuildAxes();
}

void CovarianceHeatmap::rebuildAxes()
{
    const double shownRange =
        m_rangeIndex >= 0 && m_rangeIndex < int(m_ranges.size()) ? m_ranges[std::size_t(m_rangeIndex)] : -1.0;
    m_ranges.clear();
    m_pans.clear();
    m_tilts.clear();
    m_index.clear();
    for (std::size_t i = 0; i < m_figures.size(); ++i)
        m_index.emplace(m_figures[i].cell, i);
    if (m_comparison)
        for (std::size_t i = 0; i < m_comparison->cells.size(); ++i)
            m_index.emplace(m_comparison->cells[i].cell, i);
    const auto add = [this](const SweepCellTruth &cell) {
        insertDistinct(m_ranges, cell.rangeM);
        insertDistinct(m_pans, cell.panDeg);
        insertDistinct(m_tilts, cell.tiltDeg);
    };
    for (const CellFigures &figures : m_figures)
        add(figures.cell);
    if (m_comparison)
        for (const CellComparison &cell : m_comparison->cells)
            add(cell.cell);
    if (m_rangeIndex != kAllRanges) {
        const int kept = indexOf(m_ranges, shownRange);
        m_rangeIndex = kept >= 0 ? kept : 0;
    }
    layoutPanels();
    update();
    emit changed();
}

std::optional<double> CovarianceHeatmap::shownRange() const
{
    if (m_ranges.empty())
        return std::nullopt;
    return m_ranges[std::size_t(std::clamp(m_rangeIndex, 0, int(m_ranges.size()) - 1))];
}

void CovarianceHeatmap::setRangeIndex(int index)
{
    if (index != kAllRanges)
        index = std::clamp(index, 0, std::max(0, int(m_ranges.size()) - 1));
    if (index == m_rangeIndex)
        return;
    m_rangeIndex = index;
    layoutPanels();
    update();
    emit changed();
}

void CovarianceHeatmap::setMetric(Metric metric)
{
    m_metric = metric;
    update();
    emit changed();
}

void CovarianceHeatmap::setScale(Scale scale)
{
    m_scale = scale;
    update();
    emit changed();
}

void CovarianceHeatmap::setFixedLimits(double low, double high)
{
    if (!std::isfinite(low) || !std::isfinite(high) || low == high)
        return;
    m_fixedLow = std::min(low, high);
    m_fixedHigh = std::max(low, high);
    update();
    emit changed();
}

QString CovarianceHeatmap::metricName(Metric metric)
{
    switch (metric) {
    case Metric::GreatCircleError:
        return tr("Great-circle error");
    case Metric::AzimuthError:
        return tr("Azimuth error");
    case Metric::ElevationError:
        return tr("Elevation error");
    case Metric::AzimuthAbsError:
        return tr("|Azimuth error|");
    case Metric::ElevationAbsError:
        return tr("|Elevation error|");
    case Metric::Log10DetCov:
        return tr("log10 det(Cov)");
    case Metric::NoBearingRate:
        return tr("No-position rate");
    case Metric::Readings:
        return tr("Readings");
    }
    return {};
}

QString CovarianceHeatmap::metricUnit(Metric metric)
{
    switch (metric) {
    case Metric::GreatCircleError:
    case Metric::AzimuthError:
    case Metric::ElevationError:
    case Metric::AzimuthAbsError:
    case Metric::ElevationAbsError:
        return tr("deg");
    case Metric::Log10DetCov:
        return tr("log10 m^6");
    case Metric::NoBearingRate:
    case Metric::Readings:
        break;
    }
    return {};
}

std::optional<double> CovarianceHeatmap::metricValue(const CellFigures &figures) const
{
    switch (m_metric) {
    case Metric::GreatCircleError:
        return figures.gcErrDeg;
    case Metric::AzimuthError:
        return figures.azErrDeg;
    case Metric::ElevationError:
        return figures.elErrDeg;
    case Metric::AzimuthAbsError:
        return figures.azAbsErrDeg;
    case Metric::ElevationAbsError:
        return figures.elAbsErrDeg;
    case Metric::Log10DetCov:
        return figures.log10DetCov;
    case Metric::NoBearingRate:
        if (figures.readings > 0)
            return double(figures.noBearing) / double(figures.readings);
        return std::nullopt;
    case Metric::Readings:
        if (figures.readings > 0)
            return double(figures.readings);
        return std::nullopt;
    }
    return std::nullopt;
}

std::optional<double> CovarianceHeatmap::scaled(std::optional<double> value) const
{
    if (!value || !std::isfinite(*value))
        return std::nullopt;
    if (m_scale == Scale::Log) {
        if (*value <= 0.0)
            return std::nullopt;
        return std::log10(*value);
    }
    return value;
}

std::optional<std::pair<double, double>> CovarianceHeatmap::colourLimits() const
{
    if (m_comparison)
        return std::nullopt;
    if (m_scale == Scale::Fixed)
        return std::pair{m_fixedLow, m_fixedHigh};
    // Over the whole map, so the colours mean the same on every range.
    std::optional<std::pair<double, double>> limits;
    for (const CellFigures &figures : m_figures) {
        const std::optional<double> value = scaled(metricValue(figures));
        if (!value)
            continue;
        if (!limits)
            limits = std::pair{*value, *value};
        limits->first = std::min(limits->first, *value);
        limits->second = std::max(limits->second, *value);
    }
    if (limits && limits->second - limits->first < 1e-12) {
        limits->first -= 0.5;
        limits->second += 0.5;
    }
    return limits;
}

QColor CovarianceHeatmap::colourOf(double value, double low, double high) const
{
    const double t = std::clamp((value - low) / (high - low), 0.0, 1.0) * double(kScaleStops.size() - 1);
    const std::size_t i = std::min(static_cast<std::size_t>(t), kScaleStops.size() - 2);
    const double f = t - double(i);
    const auto mix = [f](int a, int b) { return int(std::lround(a + (b - a) * f)); };
    return QColor(mix(kScaleStops[i][0], kScaleStops[i + 1][0]), mix(kScaleStops[i][1], kScaleStops[i + 1][1]),
                  mix(kScaleStops[i][2], kScaleStops[i + 1][2]));
}

void CovarianceHeatmap::resizeEvent(QResizeEvent *event)
{
    QWidget::resizeEvent(event);
    layoutPanels();
}

void CovarianceHeatmap::layoutPanels()
{
    m_panels.clear();
    const QRect area = rect().adjusted(kMargin, kMargin, -kMargin - kBarArea, -kMargin - kLegendHeight);
    m_legend = QRect(kMargin, height() - kMargin - kLegendHeight, width() - 2 * kMargin, kLegendHeight);
    if (m_ranges.empty() || area.width() < 40 || area.height() < 40)
        return;
    std::vector<double> shown;
    if (m_rangeIndex == kAllRanges)
        shown = m_ranges;
    else
        shown.push_back(m_ranges[std::size_t(std::clamp(m_rangeIndex, 0, int(m_ranges.size()) - 1))]);
    const int count = int(shown.size());
    const int columns = std::min(count, int(std::ceil(std::sqrt(2.0 * count))));
    const int rows = (count + columns - 1) / columns;
    const int panelWidth = area.width() / columns;
    const int panelHeight = area.height() / rows;
    for (int n = 0; n < count; ++n) {
        const QRect box(area.left() + (n % columns) * panelWidth, area.top() + (n / columns) * panelHeight, panelWidth,
                        panelHeight);
        Panel panel;
        panel.rangeM = shown[std::size_t(n)];
        panel.title = QRect(box.left() + kAxisLeft, box.top(), box.width() - kAxisLeft, kTitleHeight);
        panel.plot = box.adjusted(kAxisLeft, kTitleHeight, -6, -kAxisBottom);
        if (panel.plot.width() > 4 && panel.plot.height() > 4)
            m_panels.push_back(panel);
    }
}

QRect CovarianceHeatmap::rectIn(const Panel &panel, double panDeg, double tiltDeg) const
{
    const int column = indexOf(m_pans, panDeg);
    const int row = indexOf(m_tilts, tiltDeg);
    if (column < 0 || row < 0)
        return {};
    const double w = double(panel.plot.width()) / double(m_pans.size());
    const double h = double(panel.plot.height()) / double(m_tilts.size());
    const int left = panel.plot.left() + int(std::lround(column * w));
    const int right = panel.plot.left() + int(std::lround((column + 1) * w));
    // Elevation up: the lowest tilt is the bottom row.
    const int bottom = panel.plot.bottom() + 1 - int(std::lround(row * h));
    const int top = panel.plot.bottom() + 1 - int(std::lround((row + 1) * h));
    return QRect(QPoint(left, top), QPoint(right - 1, bottom - 1));
}

CovarianceHeatmap::Hit CovarianceHeatmap::entryOf(const SweepCellTruth &cell) const
{
    Hit hit;
    const auto it = m_index.find(cell);
    if (it == m_index.end())
        return hit;
    if (m_comparison)
        hit.comparison = &m_comparison->cells[it->second];
    else
        hit.figures = &m_figures[it->second];
    return hit;
}

std::optional<CovarianceHeatmap::Hit> CovarianceHeatmap::hitOf(const SweepCellTruth &cell) const
{
    for (const Panel &panel : m_panels) {
        if (std::abs(panel.rangeM - cell.rangeM) > kSameValue)
            continue;
        Hit hit = entryOf(cell);
        hit.rect = rectIn(panel, cell.panDeg, cell.tiltDeg);
        if (hit.rect.isNull() || (!hit.figures && !hit.comparison))
            return std::nullopt;
        return hit;
    }
    return std::nullopt;
}

std::optional<CovarianceHeatmap::Hit> CovarianceHeatmap::hitAt(const QPoint &point) const
{
    for (const Panel &panel : m_panels) {
        if (!panel.plot.contains(point))
            continue;
        const double w = double(panel.plot.width()) / double(m_pans.size());
        const double h = double(panel.plot.height()) / double(m_tilts.size());
        const auto column =
            std::size_t(std::clamp(int((point.x() - panel.plot.left()) / w), 0, int(m_pans.size()) - 1));
        const auto row =
            std::size_t(std::clamp(int((panel.plot.bottom() + 1 - point.y()) / h), 0, int(m_tilts.size()) - 1));
        return hitOf(SweepCellTruth{panel.rangeM, m_pans[column], m_tilts[row]});
    }
    return std::nullopt;
}

std::optional<QRect> CovarianceHeatmap::cellRect(const SweepCellTruth &cell) const
{
    if (const std::optional<Hit> hit = hitOf(cell))
        return hit->rect;
    return std::nullopt;
}

std::optional<QColor> CovarianceHeatmap::colourOfHit(const Hit &hit,
                                                     const std::optional<std::pair<double, double>> &limits) const
{
    if (hit.comparison) {
        if (hit.comparison->cellClass == CellClass::None)
            return std::nullopt;
        return classColour(hit.comparison->cellClass);
    }
    if (!hit.figures || !limits)
        return std::nullopt;
    const std::optional<double> value = scaled(metricValue(*hit.figures));
    if (!value)
        return std::nullopt;
    return colourOf(*value, limits->first, limits->second);
}

std::optional<QColor> CovarianceHeatmap::cellColour(const SweepCellTruth &cell) const
{
    // From the data alone: the 3D sphere asks while the heatmap is hidden.
    return colourOfHit(entryOf(cell), colourLimits());
}

QString CovarianceHeatmap::describeAt(const QPoint &point) const
{
    const std::optional<Hit> hit = hitAt(point);
    if (!hit)
        return {};
    if (hit->comparison) {
        const CellComparison &c = *hit->comparison;
        QStringList lines{cellText(c.cell)};
        const auto side = [](const QString &name, const std::optional<CellFigures> &figures,
                             const std::optional<double> &error) {
            if (!figures)
                return tr("%1: not in this sweep").arg(name);
            QString line = tr("%1: %2").arg(name, countText(*figures));
            if (error)
                line += tr(", |az err| + |el err| = %1 deg").arg(number(*error));
            return line;
        };
        lines << side(QStringLiteral("A"), c.a, c.errorADeg) << side(QStringLiteral("B"), c.b, c.errorBDeg);
        if (c.differenceDeg)
            lines << tr("D = %1 deg: %2").arg(number(*c.differenceDeg), className(c.cellClass));
        else
            lines << className(c.cellClass);
        return lines.join(QLatin1Char('\n'));
    }
    const CellFigures &figures = *hit->figures;
    QStringList lines{cellText(figures.cell)};
    const std::optional<double> value = metricValue(figures);
    const QString unit = metricUnit(m_metric);
    if (value)
        lines << tr("%1: %2%3")
                     .arg(metricName(m_metric), number(*value, m_metric == Metric::Readings ? 0 : 2),
                          unit.isEmpty() ? QString() : QStringLiteral(" ") + unit);
    else
        lines << tr("%1: none").arg(metricName(m_metric));
    lines << countText(figures);
    return lines.join(QLatin1Char('\n'));
}

void CovarianceHeatmap::mouseMoveEvent(QMouseEvent *event)
{
    const QString text = describeAt(event->position().toPoint());
    if (text.isEmpty())
        QToolTip::hideText();
    else
        QToolTip::showText(event->globalPosition().toPoint(), text, this);
    QWidget::mouseMoveEvent(event);
}

void CovarianceHeatmap::paintEvent(QPaintEvent *)
{
    QPainter painter(this);
    painter.fillRect(rect(), palette().window());
    if (m_panels.empty()) {
        painter.setPen(palette().color(QPalette::PlaceholderText));
        painter.drawText(rect(), Qt::AlignCenter, m_ranges.empty() ? tr("No map: open a sweep recording") : QString());
        return;
    }
    for (const Panel &panel : m_panels)
        drawPanel(painter, panel);
    if (m_comparison)
        drawComparisonLegend(painter);
    else
        drawColourBar(painter);
}

void CovarianceHeatmap::drawPanel(QPainter &painter, const Panel &panel) const
{
    const bool small = m_panels.size() > 1;
    painter.fillRect(panel.plot, palette().base());
    const QColor grid = palette().color(QPalette::Mid);
    const std::optional<std::pair<double, double>> limits = colourLimits();
    for (const double pan : m_pans) {
        for (const double tilt : m_tilts) {
            const std::optional<Hit> hit = hitOf(SweepCellTruth{panel.rangeM, pan, tilt});
            if (!hit)
                continue;
            if (const std::optional<QColor> colour = colourOfHit(*hit, limits))
                painter.fillRect(hit->rect, *colour);
        }
    }
    painter.setPen(QPen(grid, 0));
    painter.drawRect(panel.plot.adjusted(0, 0, -1, -1));

    painter.save(); // the smaller labels stay in this panel
    painter.setPen(palette().color(QPalette::WindowText));
    QFont font = painter.font();
    font.setPointSizeF(font.pointSizeF() * (small ? 0.8 : 0.9));
    painter.setFont(font);
    painter.drawText(
        panel.title, Qt::AlignLeft | Qt::AlignVCenter,
        small ? tr("%1 m").arg(number(panel.rangeM, 1))
              : tr("Range %1 m: %2")
                    .arg(number(panel.rangeM, 1), m_comparison ? tr("comparison A against B") : metricName(m_metric)));
    // Azimuth labels under the columns, elevation beside the rows.
    const double panStep = small ? 90.0 : 45.0;
    const double tiltStep = small ? 45.0 : 30.0;
    for (std::size_t c = 0; c < m_pans.size(); ++c) {
        if (!isTick(m_pans, c, panStep))
            continue;
        const QRect cell = rectIn(panel, m_pans[c], m_tilts.front());
        painter.drawText(QRect(cell.center().x() - 30, panel.plot.bottom() + 2, 60, 14),
                         Qt::AlignHCenter | Qt::AlignTop, number(m_pans[c], 0));
    }
    for (std::size_t r = 0; r < m_tilts.size(); ++r) {
        if (!isTick(m_tilts, r, tiltStep))
            continue;
        const QRect cell = rectIn(panel, m_pans.front(), m_tilts[r]);
        painter.drawText(QRect(panel.plot.left() - kAxisLeft, cell.center().y() - 7, kAxisLeft - 4, 14),
                         Qt::AlignRight | Qt::AlignVCenter, number(m_tilts[r], 0));
    }
    if (!small || &panel == &m_panels.back()) {
        painter.drawText(QRect(panel.plot.left(), panel.plot.bottom() + 15, panel.plot.width(), 14), Qt::AlignHCenter,
                         tr("azimuth (pan), deg"));
    }
    if (!small || &panel == &m_panels.front())
        drawElevationName(painter, panel);
    painter.restore();
}

void CovarianceHeatmap::drawElevationName(QPainter &painter, const Panel &panel) const
{
    const int height = painter.fontMetrics().height();
    QString name = tr("elevation (tilt), deg");
    if (painter.fontMetrics().horizontalAdvance(name) > panel.plot.height())
        name = tr("tilt, deg");
    painter.save();
    painter.translate(panel.plot.left() - kAxisLeft + 2 + height, panel.plot.center().y());
    painter.rotate(-90.0);
    painter.drawText(QRect(-panel.plot.height() / 2, -height, panel.plot.height(), height), Qt::AlignCenter, name);
    painter.restore();
}

void CovarianceHeatmap::drawColourBar(QPainter &painter) const
{
    const std::optional<std::pair<double, double>> limits = colourLimits();
    const int left = width() - kMargin - kBarArea + 8;
    const int top = kMargin + kTitleHeight + 26; // below a two-line title
    const int bottom = height() - kMargin - kLegendHeight - kAxisBottom;
    if (bottom - top < 20)
        return;
    painter.setPen(palette().color(QPalette::WindowText));
    QString title = metricName(m_metric);
    const QString unit = metricUnit(m_metric);
    if (!unit.isEmpty())
        title += QStringLiteral(" (%1)").arg(unit);
    painter.drawText(QRect(left - 8, kMargin, kBarArea, kTitleHeight + 12), Qt::AlignLeft | Qt::TextWordWrap, title);
    if (!limits) {
        painter.drawText(QRect(left, top, kBarArea - 8, 40), Qt::AlignLeft | Qt::TextWordWrap, tr("no values"));
        return;
    }
    for (int y = top; y <= bottom; ++y) {
        const double t = double(bottom - y) / double(bottom - top);
        painter.setPen(colourOf(limits->first + t * (limits->second - limits->first), limits->first, limits->second));
        painter.drawLine(left, y, left + kBarWidth, y);
    }
    painter.setPen(palette().color(QPalette::WindowText));
    painter.drawRect(left, top, kBarWidth, bottom - top);
    const auto label = [this](double value) {
        return m_scale == Scale::Log ? QStringLiteral("1e%1").arg(number(value, 1)) : number(value, 2);
    };
    const int textLeft = left + kBarWidth + 4;
    painter.drawText(QRect(textLeft, top - 7, kBarArea - kBarWidth - 8, 14), Qt::AlignLeft | Qt::AlignVCenter,
                     label(limits->second));
    painter.drawText(QRect(textLeft, (top + bottom) / 2 - 7, kBarArea - kBarWidth - 8, 14),
                     Qt::AlignLeft | Qt::AlignVCenter, label((limits->first + limits->second) / 2.0));
    painter.drawText(QRect(textLeft, bottom - 7, kBarArea - kBarWidth - 8, 14), Qt::AlignLeft | Qt::AlignVCenter,
                     label(limits->first));
    const QString scaleName = m_scale == Scale::Auto ? tr("auto") : m_scale == Scale::Fixed ? tr("fixed") : tr("log");
    painter.drawText(QRect(left - 8, bottom + 6, kBarArea, 14), Qt::AlignLeft, tr("scale: %1").arg(scaleName));
    painter.drawText(m_legend, Qt::AlignLeft | Qt::AlignVCenter,
                     tr("Empty cells: no reading with a position. Hover a cell for its value and count."));
}

void CovarianceHeatmap::drawComparisonLegend(QPainter &painter) const
{
    int x = m_legend.left();
    painter.setPen(palette().color(QPalette::WindowText));
    const std::array<std::pair<CellClass, int>, 4> counts{{{CellClass::Green, m_comparison->green},
                                                           {CellClass::Yellow, m_comparison->yellow},
                                                           {CellClass::Red, m_comparison->red},
                                                           {CellClass::None, m_comparison->none}}};
    for (const auto &[cellClass, count] : counts) {
        const QRect swatch(x, m_legend.center().y() - 6, 12, 12);
        if (cellClass == CellClass::None)
            painter.fillRect(swatch, palette().base());
        else
            painter.fillRect(swatch, classColour(cellClass));
        painter.drawRect(swatch);
        const QString text = tr("%1: %2").arg(className(cellClass)).arg(count);
        const int textWidth = painter.fontMetrics().horizontalAdvance(text);
        painter.drawText(QRect(x + 16, m_legend.top(), textWidth + 4, m_legend.height()), Qt::AlignVCenter, text);
        x += 16 + textWidth + 18;
    }
}

} // namespace reloki
