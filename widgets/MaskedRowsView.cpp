#include "MaskedRowsView.h"

#include "Angles.h"
#include "AwayText.h"
#include "TableStyle.h"

#include <QFontMetrics>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QStyle>
#include <QTableWidget>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <utility>

namespace reloki {

namespace {

const QColor kDisagreeBackground(255, 205, 205);
const QColor kDisagreeText(170, 0, 0);

QString maskText(std::uint8_t mask)
{
    QString text;
    for (std::size_t pair = 0; pair < kPairCount; ++pair)
        text += (mask >> pair) & 1u ? QLatin1Char('1') : QLatin1Char('0');
    return text;
}

QString boardStatusText(proto::BoardBearingStatus status)
{
    switch (status) {
    case proto::BoardBearingStatus::Ok:
        return MaskedRowsView::tr("ok");
    case proto::BoardBearingStatus::TooFewRows:
        return MaskedRowsView::tr("too few rows");
    case proto::BoardBearingStatus::RankDeficient:
        return MaskedRowsView::tr("rank deficient");
    case proto::BoardBearingStatus::NoMeasurement:
        break;
    }
    return MaskedRowsView::tr("no measurement");
}

QString stationStatusText(BearingStatus status)
{
    switch (status) {
    case BearingStatus::Ok:
        return MaskedRowsView::tr("ok");
    case BearingStatus::TooFewRows:
        return MaskedRowsView::tr("too few rows");
    case BearingStatus::RankDeficient:
        return MaskedRowsView::tr("rank deficient");
    case BearingStatus::Ambiguous:
        return MaskedRowsView::tr("ambiguous");
    case BearingStatus::BadInput:
        break;
    }
    return MaskedRowsView::tr("no raw I/Q (bad_input)");
}

QString agreeText() { return MaskedRowsView::tr("\u2713 board and station agree"); }

QString disagreeText(const QStringList &what)
{
    return MaskedRowsView::tr("\u26a0 DISAGREE: %1").arg(what.join(MaskedRowsView::tr(" and ")));
}

QString bearingText(bool ok, double azRad, double elRad, const QString &status)
{
    if (!ok)
        return MaskedRowsView::tr("none (%1)").arg(status);
    return MaskedRowsView::tr("az %1\u00b0  el %2\u00b0")
        .arg(numberText(radToDeg(azRad), 1), numberText(radToDeg(elRad), 1));
}

// Keeps room in `label` for the widest of `texts`, drawn plain or in bold
// (a disagreement's marking): a width that changed with the text made the
// table beside it jump sideways and the window relay out.
void reserveWidth(QLabel *label, const QStringList &texts)
{
    QFont bold = label->font();
    bold.setBold(true);
    const QFontMetrics plainMetrics(label->font());
    const QFontMetrics boldMetrics(bold);
    int widest = 0;
    for (const QString &text : texts)
        widest = std::max({widest, plainMetrics.horizontalAdvance(text), boldMetrics.horizontalAdvance(text)});
    label->setMinimumWidth(widest + 2 * label->margin() + 4);
}

void setMarked(QLabel *label, bool marked)
{
    label->setStyleSheet(marked ? QStringLiteral("QLabel { background: %1; color: %2; font-weight: bold; }")
                                      .arg(kDisagreeBackground.name(), kDisagreeText.name())
                                : QString());
}

} // namespace

MaskedRowsView::MaskedRowsView(NeighbourSelection &selection, QWidget *parent)
    : QWidget(parent), m_selection(selection), m_table(new QTableWidget(int(kPairCount), ColumnCount, this)),
      m_title(new QLabel(this)), m_badge(new QLabel(this)), m_boardMask(new QLabel(this)),
      m_stationMask(new QLabel(this)), m_boardBearing(new QLabel(this)), m_stationBearing(new QLabel(this))
{
    setObjectName(QStringLiteral("maskedRowsView"));
    m_table->setObjectName(QStringLiteral("maskedRowsTable"));
    m_title->setObjectName(QStringLiteral("maskedRowsTitle"));
    m_badge->setObjectName(QStringLiteral("maskedRowsBadge"));
    m_boardMask->setObjectName(QStringLiteral("maskedRowsBoardMask"));
    m_stationMask->setObjectName(QStringLiteral("maskedRowsStationMask"));
    m_boardBearing->setObjectName(QStringLiteral("maskedRowsBoardBearing"));
    m_stationBearing->setObjectName(QStringLiteral("maskedRowsStationBearing"));

    m_table->setHorizontalHeaderLabels(
        {tr("Pair"), tr("Baseline (mm)"), tr("\u0394\u03c6 (deg)"), tr("Incidence (deg)"), tr("Row"), tr("Residual")});
    m_table->horizontalHeaderItem(PhaseColumn)->setToolTip(tr("Phase difference wrap(\u03a6n - \u03a6o + bias)"));
    m_table->horizontalHeaderItem(IncidenceColumn)->setToolTip(tr("asin of the row's sin(incidence)"));
    m_table->horizontalHeaderItem(ResidualColumn)->setToolTip(tr("sin(incidence) - a\u00b7v after the solve"));
    setUpPairRowsTable(m_table);
    for (int row = 0; row < int(kPairCount); ++row) {
        for (int column = 0; column < ColumnCount; ++column) {
            auto *item = new QTableWidgetItem;
            item->setTextAlignment(column == StateColumn ? Qt::AlignLeft | Qt::AlignVCenter
                                                         : Qt::AlignRight | Qt::AlignVCenter);
            m_table->setItem(row, column, item);
        }
        m_table->item(row, PairColumn)->setText(QString::fromStdString(pairLabel(std::size_t(row))));
    }
    // What users read first comes first, each column as wide as its header
    // and its values: the pair, whether it was used, its phase difference
    // and residual; the geometry behind them follows.
    QHeaderView *header = m_table->horizontalHeader();
    const std::pair<int, QStringList> columns[] = {
        {PairColumn, {QStringLiteral("(4,3)")}},
        {StateColumn,
         {rowStateText(RowState::Used), rowStateText(RowState::MaskedThreshold),
          rowStateText(RowState::MaskedAmbiguous), tr("no data")}},
        {PhaseColumn, {QStringLiteral("-180.0")}},
        {ResidualColumn, {QStringLiteral("-0.0000")}},
        {IncidenceColumn, {QStringLiteral("-90.0")}},
        {BaselineColumn, {QStringLiteral("000.0")}}};
    int visual = 0;
    for (const auto &[column, values] : columns) {
        header->moveSection(header->visualIndex(column), visual++);
        m_table->setColumnWidth(
            column, columnWidthFor(*m_table, values + QStringList{m_table->horizontalHeaderItem(column)->text()}));
    }

    m_badge->setAlignment(Qt::AlignCenter);
    m_badge->setMargin(4);
    QFont mono = font();
    mono.setFamily(QStringLiteral("monospace"));
    mono.setStyleHint(QFont::TypeWriter);
    m_boardMask->setFont(mono);
    m_stationMask->setFont(mono);
    // Room for the widest bearing and the agreeing badge, plain or bold;
    // the rarer, longer texts (a bearing's "none (why)", the disagreeing
    // badge) wrap inside it rather than widen the panel, which would take
    // the room of the table's columns in a narrow dock.
    for (QLabel *bearing : {m_boardBearing, m_stationBearing}) {
        reserveWidth(bearing, {bearingText(true, -kPi, -kPi / 2.0, QString())});
        bearing->setWordWrap(true);
    }
    for (QLabel *mask : {m_boardMask, m_stationMask})
        reserveWidth(mask, {maskText(0)});
    reserveWidth(m_badge, {agreeText()});
    m_badge->setWordWrap(true);

    // Each side's mask above its bearing: narrow enough to leave the
    // table's first columns their room in a laptop's dock.
    m_compare = new QGroupBox(tr("Board vs station"), this);
    m_compare->setObjectName(QStringLiteral("maskedRowsCompare"));
    auto *grid = new QGridLayout(m_compare);
    grid->setVerticalSpacing(2);
    grid->addWidget(m_badge, 0, 0, 1, 2);
    grid->addWidget(new QLabel(tr("Board"), m_compare), 1, 0);
    grid->addWidget(m_boardMask, 1, 1);
    grid->addWidget(m_boardBearing, 2, 1);
    grid->addWidget(new QLabel(tr("Station"), m_compare), 3, 0);
    grid->addWidget(m_stationMask, 3, 1);
    grid->addWidget(m_stationBearing, 4, 1);
    grid->setRowStretch(5, 1);
    m_boardMask->setToolTip(tr("The pairs the board used, in pair order (2,1) (3,2) (1,3) (4,1) (4,2) (4,3)"));
    m_stationMask->setToolTip(tr("The pairs the station's recomputation used, in pair order"));

    auto *body = new QHBoxLayout;
    body->addWidget(m_table, 3);
    body->addWidget(m_compare, 1);
    auto *layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    layout->addWidget(m_title);
    layout->addLayout(body, 1);

    connect(&m_selection, &NeighbourSelection::selectionChanged, this, [this] {
        m_shown.reset();
        showNothing(m_selection.selected() ? tr("Waiting for an RPP from the selected neighbour")
                                           : tr("No neighbour selected: pick one in the table or the 3D view"));
    });
    showNothing(tr("No neighbour selected: pick one in the table or the 3D view"));
}

void MaskedRowsView::refresh(const StationSnapshot &snapshot)
{
    const auto &key = m_selection.selected();
    if (!key)
        return;
    for (const NeighbourView &view : snapshot.neighbours) {
        if (view.slot != key->slot || view.neighbourId != key->neighbourId)
            continue;
        // A board that is not live: its last sample, greyed, and how old.
        const BoardView *away = boardAway(snapshot, key->slot);
        const QString awayNow =
            away ? tr("%1 \u00b7 %2").arg(awayText(*away), lastSeenText(view.lastSeenHostUs, snapshot.takenHostUs))
                 : QString();
        // Only a new RPP (or the age of a board away) changes anything: no
        // relayout 30 times a second.
        if (m_shown && m_shown->first == view.latest.hostTimeUs && m_shown->second == *key && awayNow == m_shownAway)
            return;
        showSample(view.latest, snapshot.board(key->slot));
        if (!awayNow.isEmpty())
            showAway(awayNow);
        m_shown = std::pair(view.latest.hostTimeUs, *key);
        m_shownAway = awayNow;
        return;
    }
}

void MaskedRowsView::showNothing(const QString &why)
{
    m_title->setText(why);
    for (int row = 0; row < int(kPairCount); ++row) {
        for (int column = BaselineColumn; column < ColumnCount; ++column) {
            QTableWidgetItem *item = m_table->item(row, column);
            item->setText(QString());
            item->setBackground(QBrush());
            item->setForeground(QBrush());
        }
    }
    for (QLabel *label : {m_badge, m_boardMask, m_stationMask, m_boardBearing, m_stationBearing}) {
        label->setText(QStringLiteral("\u2014"));
        setMarked(label, false);
    }
    m_badge->setStyleSheet(QString());
    m_disagrees = false;
}

void MaskedRowsView::showSample(const NeighbourSample &sample, const BoardView *board)
{
    const BearingEstimate &station = sample.station;
    const bool haveRows = station.status != BearingStatus::BadInput;
    m_title->setText(
        tr("Neighbour %1 \u00b7 board %2 \u00b7 RPP %3%4")
            .arg(sample.neighbourId)
            .arg(sample.boardId)
            .arg(sample.rppSeq)
            .arg(sample.twrOk ? tr(" \u00b7 %1 m").arg(numberText(sample.rangeM, 2)) : tr(" \u00b7 TWR failed")));

    // Baselines from the board's own antenna positions, as it reported them.
    const std::optional<proto::BoardInfo> info = board ? board->info : std::nullopt;
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        const int row = static_cast<int>(pair);
        const PairRow &r = station.rows[pair];
        double baselineMm = std::numeric_limits<double>::quiet_NaN();
        if (info) {
            const auto &pn = info->antennaPositionsMm[kAntennaPairs[pair].n];
            const auto &po = info->antennaPositionsMm[kAntennaPairs[pair].o];
            baselineMm = std::hypot(double(pn[0]) - po[0], double(pn[1]) - po[1], double(pn[2]) - po[2]);
        }
        m_table->item(row, BaselineColumn)->setText(numberText(baselineMm, 1));
        const double nan = std::numeric_limits<double>::quiet_NaN();
        m_table->item(row, PhaseColumn)->setText(numberText(haveRows ? radToDeg(r.phaseDifferenceRad) : nan, 1));
        m_table->item(row, IncidenceColumn)
            ->setText(numberText(haveRows ? radToDeg(std::asin(std::clamp(r.sinIncidence, -1.0, 1.0))) : nan, 1));
        m_table->item(row, ResidualColumn)->setText(numberText(haveRows && station.hasBearing() ? r.residual : nan, 4));

        QString state = haveRows ? rowStateText(r.state) : tr("no data");
        const QColor colour = haveRows ? rowStateColour(r.state) : kRowMaskedColour;
        const bool stationUses = (station.mask >> pair) & 1u;
        const bool boardUses = (sample.boardMask >> pair) & 1u;
        const bool differs = stationUses != boardUses;
        if (differs)
            state += boardUses ? tr("  \u2260 board: used") : tr("  \u2260 board: masked");
        for (int column = PairColumn; column < ColumnCount; ++column) {
            QTableWidgetItem *item = m_table->item(row, column);
            item->setBackground(differs ? QBrush(kDisagreeBackground) : QBrush());
            item->setData(Qt::ForegroundRole, QVariant());
            item->setToolTip(QString());
        }
        QTableWidgetItem *stateItem = m_table->item(row, StateColumn);
        stateItem->setText(state);
        stateItem->setForeground(differs ? kDisagreeText : colour);
        stateItem->setToolTip(differs ? tr("The board and the station disagree on this row") : QString());
    }

    const bool boardOk = sample.boardStatus == proto::BoardBearingStatus::Ok;
    const bool maskDiffers = sample.boardMask != station.mask;
    const bool statusDiffers = boardOk != station.hasBearing();
    m_disagrees = sample.boardDisagrees();
    m_boardMask->setText(maskText(sample.boardMask));
    m_stationMask->setText(maskText(station.mask));
    m_boardBearing->setText(
        bearingText(boardOk, sample.boardAzimuthRad, sample.boardElevationRad, boardStatusText(sample.boardStatus)));
    m_stationBearing->setText(bearingText(station.hasBearing(), station.azEl.azimuth, station.azEl.elevation,
                                          stationStatusText(station.status)));
    setMarked(m_boardMask, maskDiffers);
    setMarked(m_stationMask, maskDiffers);
    setMarked(m_boardBearing, statusDiffers);
    setMarked(m_stationBearing, statusDiffers);

    if (m_disagrees) {
        QStringList what;
        if (maskDiffers)
            what << tr("mask");
        if (statusDiffers)
            what << tr("bearing status");
        m_badge->setText(disagreeText(what));
        m_badge->setStyleSheet(QStringLiteral("QLabel { background: %1; color: %2; font-weight: bold; }")
                                   .arg(kDisagreeBackground.name(), kDisagreeText.name()));
    } else {
        m_badge->setText(agreeText());
        m_badge->setStyleSheet(QStringLiteral("QLabel { background: #d8f0d8; color: #1e6e32; }"));
    }
}

void MaskedRowsView::showAway(const QString &why)
{
    for (int row = 0; row < int(kPairCount); ++row) {
        for (int column = PairColumn; column < ColumnCount; ++column) {
            QTableWidgetItem *item = m_table->item(row, column);
            item->setForeground(kStaleColour);
            item->setBackground(QBrush());
            item->setToolTip(tr("The board is not connected: the last values it reported"));
        }
    }
    for (QLabel *label : {m_boardMask, m_stationMask, m_boardBearing, m_stationBearing})
        label->setStyleSheet(QStringLiteral("QLabel { color: %1; }").arg(kStaleColour.name()));
    m_badge->setText(why);
    m_badge->setStyleSheet(QStringLiteral("QLabel { background: #e4e4e4; color: #505050; }"));
}

int MaskedRowsView::keyColumnsWidth() const
{
    // With room for a vertical scroll bar: a replay's bar leaves the rows
    // less height, and the residual must not go under it.
    int width = 2 * m_table->frameWidth() + m_compare->sizeHint().width() + 2 * 2 + 8 +
                m_table->style()->pixelMetric(QStyle::PM_ScrollBarExtent, nullptr, m_table);
    for (int column : {PairColumn, StateColumn, PhaseColumn, ResidualColumn})
        width += m_table->columnWidth(column);
    return width;
}

QVariantMap MaskedRowsView::saveSettings() const { return headerSettings(m_table->horizontalHeader()); }

void MaskedRowsView::restoreSettings(const QVariantMap &settings)
{
    restoreHeaderSettings(m_table->horizontalHeader(), settings);
}

} // namespace reloki
