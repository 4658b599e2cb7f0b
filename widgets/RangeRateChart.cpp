#include "RangeRateChart.h"

#include "BoardNames.h"
#include "ElidedLabel.h"
#include "RangePlot.h"
#include "RollingWindow.h"
#include "StationColours.h"
#include "TimeChartView.h"

#include <QHBoxLayout>
#include <QImage>
#include <QLayout>
#include <QPixmap>
#include <QSplitter>
#include <QVBoxLayout>

#include <algorithm>
#include <array>

namespace reloki {

namespace {

constexpr double kDefaultWindowS = 30.0;

} // namespace

RangeRateChart::RangeRateChart(const StationState &state, NeighbourSelection &selection, QWidget *parent)
    : QWidget(parent), m_selection(selection),
      m_window(new RollingWindow(QStringLiteral("rangeRate"), kDefaultWindowS, tr("Drop the buffered ranges and rates"),
                                 this)),
      m_range(std::make_unique<RangePlot>(state, *m_window, this)), m_rate(std::make_unique<RatePlot>(*m_window, this)),
      m_useOpenGl(TimeChartView::openGlSeriesPay())
{
    setObjectName(QStringLiteral("rangeRateChart"));
    m_rate->view()->setExportPicture([this] { return ratePicture(); });
    rebuildSeries();

    // Elided in a narrow dock, the whole title in its tooltip: the controls
    // beside it keep their room.
    m_title = new ElidedLabel(this);
    m_title->setObjectName(QStringLiteral("rangeRateTitle"));
    auto *controls = new QHBoxLayout;
    controls->addWidget(m_title, 1);
    m_range->addControls(controls, this);
    controls->addSpacing(8);
    m_window->addControls(controls);

    auto *splitter = new QSplitter(Qt::Vertical, this);
    splitter->setObjectName(QStringLiteral("rangeRateSplitter"));
    splitter->setChildrenCollapsible(false);
    splitter->addWidget(m_range->view());
    splitter->addWidget(m_rate->view());
    splitter->setStretchFactor(0, 1);
    splitter->setStretchFactor(1, 1);

    auto *layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    layout->setSpacing(2);
    layout->addLayout(controls);
    layout->addWidget(splitter, 1);
    layout->addLayout(m_rate->createLegend());

    connect(m_window, &RollingWindow::redrawNeeded, this, &RangeRateChart::redraw);
    connect(m_window, &RollingWindow::clearRequested, this, &RangeRateChart::clear);
    connect(m_rate.get(), &RatePlot::visibilityChanged, this, &RangeRateChart::redraw);
    for (TimeChartView *view : {m_range->view(), m_rate->view()}) {
        TimeChartView *other = view == m_range->view() ? m_rate->view() : m_range->view();
        connect(view, &TimeChartView::userZoomed, this, [this, view] { followUserZoom(view); });
        // One cursor time across both plots.
        connect(view, &TimeChartView::cursorMoved, this, [this, other](double time) {
            other->setCursorTime(time);
            updateCursors();
        });
        connect(view, &TimeChartView::cursorLeft, this, [this, other] {
            other->setCursorTime(std::nullopt);
            updateCursors();
        });
    }
    connect(&m_selection, &NeighbourSelection::selectionChanged, this, &RangeRateChart::onSelectionChanged);

    applyTimeRange(-m_window->seconds(), 0.0);
    onSelectionChanged();
}

RangeRateChart::~RangeRateChart() = default;

void RangeRateChart::rebuildSeries()
{
    m_range->rebuildTrace(rangeColour());
    m_rate->rebuildTraces();
}

void RangeRateChart::setUseOpenGl(bool useOpenGl)
{
    if (useOpenGl == m_useOpenGl)
        return;
    m_useOpenGl = useOpenGl;
    m_range->setUseOpenGl(useOpenGl);
    m_rate->setUseOpenGl(useOpenGl);
    rebuildSeries();
    redraw();
}

std::optional<QColor> RangeRateChart::neighbourColour(const NeighbourKey &key) const { return m_rate->colourOf(key); }

QColor RangeRateChart::rangeColour() const
{
    // The selected neighbour's colour, as in its rate trace and the other views.
    return m_key ? StationColours::neighbour(*m_key) : QColor(31, 119, 180);
}

void RangeRateChart::onSelectionChanged()
{
    const auto &selected = m_selection.selected();
    if (selected == m_key && !m_title->text().isEmpty())
        return;
    m_key = selected;
    m_range->setNeighbour(m_key, rangeColour());
    m_window->restart(true); // both plots count from the oldest data either holds
    if (m_key) {
        // Which board hears it comes with the next refresh.
        m_title->setText(tr("Neighbour %1").arg(m_key->neighbourId));
    } else {
        m_title->setText(tr("No neighbour selected: pick one in the table or the 3D view"));
    }
    // The history the station still holds shows at once.
    m_range->pullRanges();
    redraw();
}

void RangeRateChart::refresh(const StationSnapshot &snapshot)
{
    m_window->setNow(snapshot.takenHostUs);
    if (snapshot.rewinds != m_rewinds) {
        // A replay went back: ranges come afresh from the station, and the
        // rates sampled from then on are dropped.
        m_rewinds = snapshot.rewinds;
        m_range->setNeighbour(m_key, rangeColour());
        m_window->restart(true);
        m_rate->dropFrom(snapshot.rewoundToUs);
    }
    bool changed = m_range->pullRanges() > 0;
    changed = m_rate->sampleRates(snapshot) || changed;
    if (m_key) {
        if (const QString title = neighbourTitle(*m_key, snapshot); title != m_title->text())
            m_title->setText(title);
    }
    if (m_window->isFrozen())
        return;
    if (m_key) {
        const qint64 originUs = m_window->toHostUs(0.0);
        m_window->noteOrigin(snapshot.takenHostUs);
        changed = changed || m_window->toHostUs(0.0) != originUs;
    }
    // No new point and the axes would move by less than a pixel: the plots
    // would look the same, so they are not drawn again (the legend's live
    // rates and the cursor's text still follow).
    const auto [min, max] = m_range->timeRange();
    const double widthPx = std::min(m_range->plotWidth(), m_rate->plotWidth());
    if (changed || (m_window->isLive() && m_window->movesByAPixel(min, max, widthPx))) {
        redraw();
    } else {
        m_rate->updateLegends();
        updateCursors();
    }
}

void RangeRateChart::redraw()
{
    const qint64 untilUs = m_window->drawnUntilUs();
    if (m_window->isLive()) {
        const auto [min, max] = m_window->liveRange();
        applyTimeRange(min, max);
    }
    const auto [xMin, xMax] = m_range->timeRange();
    m_range->draw(untilUs, xMin, xMax);
    m_rate->draw(untilUs, xMin, xMax);
    m_range->updateAxis();
    m_rate->updateAxis();
    m_range->updateValue();
    m_rate->updateLegends();
    updateCursors();
}

void RangeRateChart::updateCursors()
{
    m_range->updateCursor();
    m_rate->updateCursor();
}

void RangeRateChart::followUserZoom(TimeChartView *from)
{
    const auto [min, max] = from == m_range->view() ? m_range->timeRange() : m_rate->timeRange();
    m_window->leaveLive();
    applyTimeRange(min, max);
    redraw(); // the new range, from the buffers (up to the freeze when frozen)
}

void RangeRateChart::applyTimeRange(double min, double max)
{
    m_range->setTimeRange(min, max);
    m_rate->setTimeRange(min, max);
}

void RangeRateChart::setWindowSeconds(double seconds) { m_window->setSeconds(seconds); }

double RangeRateChart::windowSeconds() const { return m_window->seconds(); }

void RangeRateChart::setFrozen(bool frozen) { m_window->setFrozen(frozen); }

bool RangeRateChart::isFrozen() const { return m_window->isFrozen(); }

void RangeRateChart::jumpToLive() { m_window->jumpToLive(); }

bool RangeRateChart::isLive() const { return m_window->isLive(); }

void RangeRateChart::clear()
{
    m_range->clear();
    m_rate->clear();
    m_window->cleared();
    redraw();
}

void RangeRateChart::setRangeFixed(bool fixed) { m_range->setFixed(fixed); }

bool RangeRateChart::isRangeFixed() const { return m_range->isFixed(); }

void RangeRateChart::setRangeLimits(double minM, double maxM) { m_range->setLimits(minM, maxM); }

std::pair<double, double> RangeRateChart::rangeAxisRange() const { return m_range->axisRange(); }

std::pair<double, double> RangeRateChart::rateAxisRange() const { return m_rate->axisRange(); }

void RangeRateChart::setNeighbourVisible(const NeighbourKey &key, bool visible)
{
    m_rate->setNeighbourVisible(key, visible);
}

bool RangeRateChart::isNeighbourVisible(const NeighbourKey &key) const { return m_rate->isNeighbourVisible(key); }

QVariantMap RangeRateChart::saveSettings() const
{
    QStringList hidden;
    for (const NeighbourKey &key : m_rate->hiddenNeighbours())
        hidden.append(QStringLiteral("%1:%2").arg(key.slot).arg(key.neighbourId));
    return {{QStringLiteral("windowSeconds"), m_window->seconds()},
            {QStringLiteral("rangeFixed"), m_range->isFixed()},
            {QStringLiteral("rangeMinM"), m_range->minM()},
            {QStringLiteral("rangeMaxM"), m_range->maxM()},
            {QStringLiteral("hiddenNeighbours"), hidden}};
}

void RangeRateChart::restoreSettings(const QVariantMap &settings)
{
    bool ok = false;
    const double window = settings.value(QStringLiteral("windowSeconds")).toDouble(&ok);
    if (ok)
        setWindowSeconds(window);
    bool minOk = false;
    bool maxOk = false;
    const double min = settings.value(QStringLiteral("rangeMinM")).toDouble(&minOk);
    const double max = settings.value(QStringLiteral("rangeMaxM")).toDouble(&maxOk);
    if (minOk && maxOk)
        setRangeLimits(min, max);
    const QVariant fixed = settings.value(QStringLiteral("rangeFixed"));
    // A bool, or its text as an INI file gives it back.
    const QString fixedText = fixed.toString();
    if (fixed.typeId() == QMetaType::Bool || fixedText == QLatin1String("true") || fixedText == QLatin1String("false"))
        setRangeFixed(fixed.toBool());
    if (settings.contains(QStringLiteral("hiddenNeighbours"))) {
        std::vector<NeighbourKey> hide;
        for (const QString &entry : settings.value(QStringLiteral("hiddenNeighbours")).toStringList()) {
            const QStringList parts = entry.split(QLatin1Char(':'));
            bool slotOk = false;
            bool idOk = false;
            const int slot = parts.value(0).toInt(&slotOk);
            const uint id = parts.value(1).toUInt(&idOk);
            if (parts.size() == 2 && slotOk && idOk && id <= 0xffff)
                hide.push_back(NeighbourKey{slot, static_cast<std::uint16_t>(id)});
        }
        m_rate->setHiddenNeighbours(hide);
    }
}

std::size_t RangeRateChart::bufferedRangeCount() const { return m_range->bufferedCount(); }

std::size_t RangeRateChart::bufferedRateCount(const NeighbourKey &key) const { return m_rate->bufferedCount(key); }

std::vector<NeighbourKey> RangeRateChart::rateNeighbours() const { return m_rate->neighbours(); }

QList<QPointF> RangeRateChart::drawnRangePoints() const { return m_range->drawnPoints(); }

int RangeRateChart::drawnRangeRunCount() const { return m_range->drawnRunCount(); }

QList<QPointF> RangeRateChart::drawnRatePoints(const NeighbourKey &key) const { return m_rate->drawnPoints(key); }

int RangeRateChart::drawnRateRunCount(const NeighbourKey &key) const { return m_rate->drawnRunCount(key); }

std::pair<double, double> RangeRateChart::timeRange() const { return m_range->timeRange(); }

TimeChartView *RangeRateChart::rangeView() const { return m_range->view(); }

int RangeRateChart::headerWidth() const { return m_title->hostWidthShowing(*this, typicalNeighbourTitle()); }

TimeChartView *RangeRateChart::rateView() const { return m_rate->view(); }

QImage RangeRateChart::ratePicture()
{
    // The neighbour colours mean nothing without the legend.
    const QRect plot(m_rate->view()->mapTo(this, QPoint(0, 0)), m_rate->view()->size()); // it sits in a splitter
    return grab(plot.united(m_rate->legendGeometry())).toImage();
}

} // namespace reloki
