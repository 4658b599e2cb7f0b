#include "PairPhaseChart.h"

#include "Angles.h"
#include "BoardNames.h"
#include "ElidedLabel.h"
#include "FlowLayout.h"
#include "MinMaxDecimator.h"
#include "ReadableAxis.h"
#include "TimeAxisItem.h"
#include "RollingWindow.h"
#include "TimeChartView.h"

#include <QChart>
#include <QCheckBox>
#include <QGraphicsLayout>
#include <QHBoxLayout>
#include <QLineSeries>
#include <QPen>
#include <QVBoxLayout>
#include <QValueAxis>

#include <algorithm>
#include <cmath>
#include <limits>

namespace reloki {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// Beside the bound by age (the longest window): a backstop for a stream
/// far faster than any board's.
constexpr std::size_t kMaxBuffered = 120'000;
constexpr double kDefaultWindowS = 10.0;
constexpr double kFullTurnDeg = 360.0;

QString signedDegrees(double value)
{
    return std::isfinite(value) ? QString::asprintf("%+7.1f\u00b0", value) : QStringLiteral("    \u2014  ");
}

} // namespace

QColor PairPhaseChart::pairColour(std::size_t pair)
{
    // Distinct under common colour-vision deficiencies (Tableau 10).
    static const std::array<QColor, kPairCount> colours{{
        QColor(31, 119, 180),
        QColor(255, 127, 14),
        QColor(44, 160, 44),
        QColor(214, 39, 40),
        QColor(148, 103, 189),
        QColor(140, 86, 75),
    }};
    return colours[pair % kPairCount];
}

PairPhaseChart::PairPhaseChart(const StationState &state, NeighbourSelection &selection, QWidget *parent)
    : QWidget(parent), m_state(state), m_selection(selection),
      m_window(new RollingWindow(QStringLiteral("pairPhase"), kDefaultWindowS, tr("Drop the buffered samples"), this)),
      m_thresholdDeg(radToDeg(kDefaultThresholdRad)), m_useOpenGl(TimeChartView::openGlSeriesPay()),
      m_chart(new QChart), m_timeAxis(new QValueAxis(m_chart)), m_phaseAxis(new QValueAxis(m_chart)),
      m_thresholdUpper(new QLineSeries(m_chart)), m_thresholdLower(new QLineSeries(m_chart))
{
    setObjectName(QStringLiteral("pairPhaseChart"));
    m_pairVisible.fill(true);

    m_chart->legend()->hide(); // the checkboxes below are the legend, with values
    m_chart->setMargins(QMargins(2, 2, 2, 2));
    m_chart->layout()->setContentsMargins(0, 0, 0, 0);
    m_chart->setBackgroundRoundness(0);
    m_timeAxis->setObjectName(QStringLiteral("pairPhaseTimeAxis"));
    m_phaseAxis->setObjectName(QStringLiteral("pairPhaseAxis"));
    m_phaseAxis->setRange(-180.0, 180.0);
    m_chart->addAxis(m_timeAxis, Qt::AlignBottom);
    m_chart->addAxis(m_phaseAxis, Qt::AlignLeft);
    new TimeAxisItem(m_chart, m_timeAxis, tr("s"));
    new ReadableAxis(m_chart, m_phaseAxis, QStringLiteral("\u00b0"), ReadableAxis::Steps::Degrees);
    for (QLineSeries *line : {m_thresholdUpper, m_thresholdLower}) {
        QPen pen(QColor(120, 120, 120));
        pen.setStyle(Qt::DashLine);
        pen.setWidthF(1.0);
        line->setPen(pen);
        m_chart->addSeries(line);
        line->attachAxis(m_timeAxis);
        line->attachAxis(m_phaseAxis);
    }
    m_thresholdUpper->setObjectName(QStringLiteral("pairPhaseThresholdUpper"));
    m_thresholdLower->setObjectName(QStringLiteral("pairPhaseThresholdLower"));
    buildSeries();

    m_view = new TimeChartView(m_chart, m_timeAxis, this);
    m_view->setObjectName(QStringLiteral("pairPhaseView"));
    // Low enough that the chart, its controls and a legend wrapped on two
    // rows fit the bottom of a 768-pixel screen.
    m_view->setMinimumSize(320, 140);
    m_view->setExportName(QStringLiteral("pair-phases"));
    m_view->setExportPicture([this] { return exportPicture(); });

    m_title = new ElidedLabel(this);
    m_title->setObjectName(QStringLiteral("pairPhaseTitle"));
    auto *controls = new QHBoxLayout;
    controls->addWidget(m_title, 1);
    m_window->addControls(controls);

    // The legend wraps in a narrow dock rather than widen it.
    auto *legend = new FlowLayout;
    legend->setContentsMargins(0, 0, 0, 0);
    m_legendRow = legend;
    QFont mono = font();
    mono.setFamily(QStringLiteral("monospace"));
    mono.setStyleHint(QFont::TypeWriter);
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        auto *box = new QCheckBox(this);
        box->setObjectName(QStringLiteral("pairPhaseLegend%1").arg(pair));
        box->setChecked(true);
        box->setFont(mono);
        box->setToolTip(tr("Show or hide pair %1").arg(QString::fromStdString(pairLabel(pair))));
        QPalette palette = box->palette();
        palette.setColor(QPalette::WindowText, pairColour(pair));
        box->setPalette(palette);
        connect(box, &QCheckBox::toggled, this, [this, pair](bool on) { setPairVisible(pair, on); });
        legend->addWidget(box);
        m_legend[pair] = box;
    }

    auto *layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    layout->setSpacing(2);
    layout->addLayout(controls);
    layout->addWidget(m_view, 1);
    layout->addLayout(legend);

    connect(m_window, &RollingWindow::redrawNeeded, this, &PairPhaseChart::redraw);
    connect(m_window, &RollingWindow::clearRequested, this, &PairPhaseChart::clear);
    connect(m_view, &TimeChartView::userZoomed, this, [this] {
        m_window->leaveLive();
        redraw(); // the new range, from the buffer (up to the freeze when frozen)
    });
    connect(m_view, &TimeChartView::cursorMoved, this, &PairPhaseChart::updateCursorText);
    connect(m_timeAxis, &QValueAxis::rangeChanged, this, &PairPhaseChart::updateThresholdLines);
    connect(&m_selection, &NeighbourSelection::selectionChanged, this, &PairPhaseChart::onSelectionChanged);

    applyTimeRange(-m_window->seconds(), 0.0);
    onSelectionChanged();
}

PairPhaseChart::~PairPhaseChart() = default;

void PairPhaseChart::buildSeries()
{
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        m_traces[pair].reset(); // removes the old series first
        m_traces[pair] = std::make_unique<TraceSeries>(m_chart, m_timeAxis, m_phaseAxis, pairColour(pair),
                                                       QStringLiteral("pairPhase%1").arg(pair), m_useOpenGl);
        m_traces[pair]->setVisible(m_pairVisible[pair]);
    }
}

void PairPhaseChart::setUseOpenGl(bool useOpenGl)
{
    if (useOpenGl == m_useOpenGl)
        return;
    m_useOpenGl = useOpenGl;
    buildSeries();
    redraw();
}

void PairPhaseChart::onSelectionChanged()
{
    const auto &selected = m_selection.selected();
    if (selected == m_key && !m_title->text().isEmpty())
        return;
    m_key = selected;
    if (m_key) {
        // Which board hears it comes with the next refresh.
        m_title->setText(tr("Neighbour %1").arg(m_key->neighbourId));
    } else {
        m_title->setText(tr("No neighbour selected: pick one in the table or the 3D view"));
    }
    // The history the station still holds shows at once.
    reload();
    redraw();
}

void PairPhaseChart::reload()
{
    m_buffer.clear();
    m_window->restart(false);
    pull();
}

std::size_t PairPhaseChart::pull()
{
    if (!m_key)
        return 0;
    const std::vector<NeighbourSample> fresh =
        m_state.samples(m_key->slot, m_key->neighbourId, m_window->lastSampleUs());
    for (const NeighbourSample &sample : fresh) {
        Entry entry{sample.hostTimeUs, {}, false, sample.rppSeq};
        const bool haveRows = sample.station.status != BearingStatus::BadInput;
        for (std::size_t pair = 0; pair < kPairCount; ++pair) {
            const double value = sample.station.rows[pair].phaseDifferenceRad;
            entry.phaseDeg[pair] = haveRows && std::isfinite(value) ? radToDeg(value) : kNaN;
        }
        entry.breakBefore =
            !m_buffer.empty() && TimeChartView::startsGap(sample.newSegment, sample.hostTimeUs, sample.rppSeq,
                                                          m_buffer.back().hostTimeUs, m_buffer.back().rppSeq);
        if (m_buffer.empty() && !m_window->hasOrigin())
            m_window->noteOrigin(sample.hostTimeUs);
        m_buffer.push_back(entry);
        m_window->noteSample(sample.hostTimeUs);
    }
    m_window->dropUnshowable(m_buffer, kMaxBuffered);
    return fresh.size();
}

bool PairPhaseChart::liveAxisWouldMove() const
{
    if (!m_window->isLive())
        return false;
    return m_window->movesByAPixel(m_timeAxis->min(), m_timeAxis->max(), m_chart->plotArea().width());
}

void PairPhaseChart::refresh(const StationSnapshot &snapshot)
{
    m_window->setNow(snapshot.takenHostUs);
    if (m_key) {
        if (const QString title = neighbourTitle(*m_key, snapshot); title != m_title->text())
            m_title->setText(title);
    }
    bool changed = true;
    if (snapshot.rewinds != m_rewinds) {
        // A replay went back: what was buffered from then on is gone.
        m_rewinds = snapshot.rewinds;
        reload();
    } else {
        changed = pull() > 0;
    }
    if (m_window->isFrozen())
        return;
    if (m_key && !m_window->hasOrigin()) {
        m_window->noteOrigin(snapshot.takenHostUs);
        changed = true;
    }
    // No new sample and the axis would move by less than a pixel: what is
    // drawn would look the same, so it is not drawn again.
    if (changed || liveAxisWouldMove())
        redraw();
    else
        updateCursorText();
}

void PairPhaseChart::redraw()
{
    const qint64 untilUs = m_window->drawnUntilUs();
    if (m_window->isLive()) {
        const auto [min, max] = m_window->liveRange();
        applyTimeRange(min, max);
    }
    const int columns = std::max(1, static_cast<int>(m_chart->plotArea().width()));
    std::vector<MinMaxDecimator::Point> points;
    points.reserve(m_buffer.size());
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        points.clear();
        if (m_pairVisible[pair]) {
            for (const Entry &entry : m_buffer) {
                if (entry.hostTimeUs > untilUs)
                    break;
                points.push_back({m_window->toSeconds(entry.hostTimeUs), entry.phaseDeg[pair], entry.breakBefore});
            }
        }
        m_traces[pair]->setRuns(
            MinMaxDecimator::decimateWrapped(points, m_timeAxis->min(), m_timeAxis->max(), columns, kFullTurnDeg));
    }
    updateLegend();
    updateCursorText();
}

void PairPhaseChart::applyTimeRange(double min, double max)
{
    m_timeAxis->setRange(min, max);
    updateThresholdLines();
}

void PairPhaseChart::updateThresholdLines()
{
    const double min = m_timeAxis->min();
    const double max = m_timeAxis->max();
    m_thresholdUpper->replace({{min, m_thresholdDeg}, {max, m_thresholdDeg}});
    m_thresholdLower->replace({{min, -m_thresholdDeg}, {max, -m_thresholdDeg}});
}

void PairPhaseChart::updateLegend()
{
    // The values of the newest sample drawn (the freeze's when frozen).
    const qint64 untilUs = m_window->shownUntilUs();
    const Entry *shown = nullptr;
    for (auto it = m_buffer.rbegin(); it != m_buffer.rend(); ++it) {
        if (it->hostTimeUs <= untilUs) {
            shown = &*it;
            break;
        }
    }
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        m_legend[pair]->setText(QStringLiteral("%1 %2").arg(QString::fromStdString(pairLabel(pair)),
                                                            signedDegrees(shown ? shown->phaseDeg[pair] : kNaN)));
    }
}

void PairPhaseChart::updateCursorText()
{
    const auto time = m_view->cursorTime();
    if (!time || m_buffer.empty()) {
        m_view->setCursorText({});
        return;
    }
    // The sample nearest the cursor's time.
    const qint64 targetUs = m_window->toHostUs(*time);
    auto it = std::lower_bound(m_buffer.begin(), m_buffer.end(), targetUs,
                               [](const Entry &e, qint64 t) { return e.hostTimeUs < t; });
    if (it == m_buffer.end() ||
        (it != m_buffer.begin() && targetUs - std::prev(it)->hostTimeUs < it->hostTimeUs - targetUs))
        it = it == m_buffer.begin() ? it : std::prev(it);
    QString html = QStringLiteral("<table style='background-color:rgba(255,255,255,220)' cellspacing=0 cellpadding=1>"
                                  "<tr><td colspan=2><b>t = %1 s</b></td></tr>")
                       .arg(m_window->toSeconds(it->hostTimeUs), 0, 'f', 2);
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        if (!m_pairVisible[pair])
            continue;
        html += QStringLiteral("<tr><td style='color:%1'>%2</td><td align=right>%3</td></tr>")
                    .arg(pairColour(pair).name(), QString::fromStdString(pairLabel(pair)),
                         signedDegrees(it->phaseDeg[pair]).trimmed());
    }
    html += QStringLiteral("</table>");
    m_view->setCursorText(html);
}

void PairPhaseChart::setThresholdDeg(double degrees)
{
    if (!std::isfinite(degrees))
        return;
    m_thresholdDeg = std::clamp(std::abs(degrees), 0.0, 180.0);
    updateThresholdLines();
}

void PairPhaseChart::setWindowSeconds(double seconds) { m_window->setSeconds(seconds); }

double PairPhaseChart::windowSeconds() const { return m_window->seconds(); }

void PairPhaseChart::setFrozen(bool frozen) { m_window->setFrozen(frozen); }

bool PairPhaseChart::isFrozen() const { return m_window->isFrozen(); }

void PairPhaseChart::jumpToLive() { m_window->jumpToLive(); }

bool PairPhaseChart::isLive() const { return m_window->isLive(); }

void PairPhaseChart::clear()
{
    m_buffer.clear();
    m_window->cleared();
    redraw();
}

void PairPhaseChart::setPairVisible(std::size_t pair, bool visible)
{
    if (pair >= kPairCount)
        return;
    m_pairVisible[pair] = visible;
    m_traces[pair]->setVisible(visible);
    if (m_legend[pair]->isChecked() != visible)
        m_legend[pair]->setChecked(visible);
    redraw();
}

bool PairPhaseChart::isPairVisible(std::size_t pair) const { return pair < kPairCount && m_pairVisible[pair]; }

QVariantMap PairPhaseChart::saveSettings() const
{
    QVariantList visible;
    for (const bool on : m_pairVisible)
        visible.append(on);
    return {{QStringLiteral("windowSeconds"), m_window->seconds()}, {QStringLiteral("pairsVisible"), visible}};
}

void PairPhaseChart::restoreSettings(const QVariantMap &settings)
{
    bool ok = false;
    const double window = settings.value(QStringLiteral("windowSeconds")).toDouble(&ok);
    if (ok)
        setWindowSeconds(window);
    const QVariantList visible = settings.value(QStringLiteral("pairsVisible")).toList();
    for (std::size_t pair = 0; pair < kPairCount && pair < static_cast<std::size_t>(visible.size()); ++pair)
        setPairVisible(pair, visible[static_cast<qsizetype>(pair)].toBool());
}

QList<QPointF> PairPhaseChart::drawnPoints(std::size_t pair) const
{
    return pair < kPairCount ? m_traces[pair]->drawnPoints() : QList<QPointF>();
}

int PairPhaseChart::drawnRunCount(std::size_t pair) const
{
    return pair < kPairCount ? m_traces[pair]->drawnRunCount() : 0;
}

std::pair<double, double> PairPhaseChart::timeRange() const { return {m_timeAxis->min(), m_timeAxis->max()}; }

int PairPhaseChart::headerWidth() const { return m_title->hostWidthShowing(*this, typicalNeighbourTitle()); }

QImage PairPhaseChart::exportPicture()
{
    // The pair colours mean nothing without the legend.
    return grab(m_view->geometry().united(m_legendRow->geometry())).toImage();
}

} // namespace reloki
