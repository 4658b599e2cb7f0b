#include "WhatIfView.h"

#include "AwayText.h"
#include "BoardNames.h"
#include "ConfigDocument.h"
#include "TableStyle.h"

#include <QGridLayout>
#include <QHeaderView>
#include <QLabel>
#include <QTableWidget>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

namespace reloki {

namespace {

const QColor kChangedBackground(255, 226, 170);

QString degrees(double rad)
{
    return std::isfinite(rad) ? QString::number(radToDeg(rad), 'f', 1) : QStringLiteral("\u2014");
}

QString bearingOf(const BearingEstimate &estimate)
{
    if (!estimate.hasBearing())
        return WhatIfView::tr("none (%1)").arg(QString::fromUtf8(bearingStatusName(estimate.status).data()));
    return WhatIfView::tr("az %1\u00b0  el %2\u00b0")
        .arg(degrees(estimate.azEl.azimuth), degrees(estimate.azEl.elevation));
}

} // namespace

WhatIfView::WhatIfView(ConfigDocument &document, NeighbourSelection &selection, QWidget *parent)
    : QWidget(parent), m_document(document), m_selection(selection), m_title(new QLabel(this)),
      m_table(new QTableWidget(int(kPairCount), ColumnCount, this)), m_maskNow(new QLabel(this)),
      m_maskEdited(new QLabel(this)), m_bearingNow(new QLabel(this)), m_bearingEdited(new QLabel(this)),
      m_summary(new QLabel(this))
{
    setObjectName(QStringLiteral("whatIfView"));
    m_title->setObjectName(QStringLiteral("whatIfTitle"));
    m_table->setObjectName(QStringLiteral("whatIfTable"));
    m_maskNow->setObjectName(QStringLiteral("whatIfMaskNow"));
    m_maskEdited->setObjectName(QStringLiteral("whatIfMaskEdited"));
    m_bearingNow->setObjectName(QStringLiteral("whatIfBearingNow"));
    m_bearingEdited->setObjectName(QStringLiteral("whatIfBearingEdited"));
    m_summary->setObjectName(QStringLiteral("whatIfSummary"));

    m_table->setHorizontalHeaderLabels(
        {tr("Pair"), tr("\u0394\u03c6 now"), tr("Row now"), tr("\u0394\u03c6 edited"), tr("Row with edits")});
    setUpPairRowsTable(m_table);
    for (int row = 0; row < int(kPairCount); ++row) {
        for (int column = 0; column < ColumnCount; ++column) {
            auto *item = new QTableWidgetItem;
            const bool text = column == RowNowColumn || column == RowEditedColumn || column == PairColumn;
            item->setTextAlignment(text ? Qt::AlignLeft | Qt::AlignVCenter : Qt::AlignRight | Qt::AlignVCenter);
            m_table->setItem(row, column, item);
        }
        m_table->item(row, PairColumn)->setText(QString::fromStdString(pairLabel(std::size_t(row))));
    }
    m_table->resizeColumnsToContents();

    QFont mono = font();
    mono.setFamily(QStringLiteral("monospace"));
    mono.setStyleHint(QFont::TypeWriter);
    m_maskNow->setFont(mono);
    m_maskEdited->setFont(mono);
    m_summary->setWordWrap(true);
    m_title->setWordWrap(true);

    auto *compare = new QGridLayout;
    compare->addWidget(new QLabel(tr("Now"), this), 0, 1);
    compare->addWidget(new QLabel(tr("With the edits"), this), 0, 2);
    compare->addWidget(new QLabel(tr("Mask"), this), 1, 0);
    compare->addWidget(m_maskNow, 1, 1);
    compare->addWidget(m_maskEdited, 1, 2);
    compare->addWidget(new QLabel(tr("Bearing"), this), 2, 0);
    compare->addWidget(m_bearingNow, 2, 1);
    compare->addWidget(m_bearingEdited, 2, 2);
    compare->setColumnStretch(1, 1);
    compare->setColumnStretch(2, 1);

    auto *layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    layout->addWidget(m_title);
    layout->addWidget(m_table, 1);
    layout->addLayout(compare);
    layout->addWidget(m_summary);

    // An edit asks the pipeline for a preview with it (the view says it
    // waits); the sample that carries it shows on a later refresh.
    const auto editsChanged = [this] {
        m_dirty = true;
        requestPreview();
        if (m_sample)
            recompute();
    };
    connect(&m_document, &ConfigDocument::parameterChanged, this, editsChanged);
    connect(&m_document, &ConfigDocument::valuesReset, this, editsChanged);
    connect(&m_document, &ConfigDocument::boardChanged, this, [this] {
        m_sample.reset();
        m_dirty = true;
        requestPreview();
    });
    connect(&m_selection, &NeighbourSelection::selectionChanged, this, [this] {
        m_sample.reset();
        m_dirty = true;
    });
    showNothing(tr("Select a neighbour of the edited board to preview the edits on its latest RPP"));
}

void WhatIfView::requestPreview()
{
    const std::optional<int> &slot = m_document.boardSlot();
    std::optional<EstimationSettings> settings;
    m_settingsError.reset();
    if (slot && m_document.hasPendingWrites() && m_document.hasBoardValues()) {
        Result<EstimationSettings> edited = m_document.editedSettings();
        if (edited)
            settings = std::move(edited).value();
        else
            m_settingsError = edited.error();
    }
    // Nothing to preview and nothing asked before: no request.
    if (!settings && !m_previewSlot)
        return;
    ++m_generation;
    if (m_previewSlot && m_previewSlot != slot)
        emit previewRequested(*m_previewSlot, std::nullopt, m_generation);
    m_previewSlot = settings ? slot : std::nullopt;
    emit previewRequested(slot.value_or(-1), settings, m_generation);
}

void WhatIfView::refresh(const StationSnapshot &snapshot)
{
    const std::optional<int> &slot = m_document.boardSlot();
    const std::optional<NeighbourKey> &key = m_selection.selected();
    if (!slot) {
        showNothing(tr("Offline: the what-if needs the edited board's live data"));
        return;
    }
    if (!key || key->slot != *slot) {
        showNothing(tr("Select a neighbour of the edited board (%1) to preview the edits on its latest RPP")
                        .arg(boardName(snapshot, *slot)));
        return;
    }
    for (const NeighbourView &view : snapshot.neighbours) {
        if (view.slot != key->slot || view.neighbourId != key->neighbourId)
            continue;
        if (!m_sample || m_sample->hostTimeUs != view.latest.hostTimeUs) {
            m_sample = view.latest;
            m_dirty = true;
        }
        // A board that is not live: its last RPP, greyed as in every view.
        const BoardView *away = boardAway(snapshot, key->slot);
        const QString awayNow =
            away ? tr("%1, %2").arg(awayText(*away), lastSeenText(view.lastSeenHostUs, snapshot.takenHostUs))
                 : QString();
        if (awayNow != m_away) {
            m_away = awayNow;
            m_dirty = true;
        }
        if (m_dirty)
            recompute();
        return;
    }
    showNothing(tr("Waiting for an RPP from neighbour %1").arg(key->neighbourId));
}

void WhatIfView::showNothing(const QString &why)
{
    if (m_title->text() == why && !m_sample)
        return;
    m_sample.reset();
    m_live.reset();
    m_edited.reset();
    m_title->setText(why);
    for (int row = 0; row < int(kPairCount); ++row) {
        for (int column = PhaseNowColumn; column < ColumnCount; ++column) {
            m_table->item(row, column)->setText(QString());
            m_table->item(row, column)->setBackground(QBrush());
        }
    }
    for (QLabel *label : {m_maskNow, m_maskEdited, m_bearingNow, m_bearingEdited})
        label->setText(QStringLiteral("\u2014"));
    m_summary->clear();
}

void WhatIfView::recompute()
{
    m_dirty = false;
    const NeighbourSample &sample = *m_sample;
    m_live = sample.station;
    m_edited.reset();
    m_title->setText(
        tr("Neighbour %1 \u00b7 board %2 \u00b7 RPP %3: the station's rows now and with the unwritten edits")
            .arg(sample.neighbourId)
            .arg(sample.boardId)
            .arg(sample.rppSeq));
    QString problem;
    if (sample.station.status == BearingStatus::BadInput) {
        problem = tr("This RPP carries no raw I/Q: there is nothing to estimate again.");
    } else if (!m_document.hasPendingWrites()) {
        m_edited = m_live;
    } else if (!m_document.hasBoardValues()) {
        problem = tr("Read the board's parameters first: the edits sit on top of them.");
    } else if (m_settingsError) {
        problem = tr("The edited parameters make no estimator: %1").arg(QString::fromStdString(*m_settingsError));
    } else if (!sample.whatIf || sample.whatIfGeneration != m_generation) {
        problem = tr("Waiting for the next RPP estimated with the edits\u2026");
    } else {
        m_edited = sample.whatIf;
    }

    int changedRows = 0;
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        const int row = int(pair);
        const PairRow &now = m_live->rows[pair];
        m_table->item(row, PhaseNowColumn)->setText(degrees(now.phaseDifferenceRad));
        m_table->item(row, RowNowColumn)->setText(rowStateText(now.state));
        m_table->item(row, RowNowColumn)->setForeground(rowStateColour(now.state));
        const bool changed = m_edited && m_edited->rows[pair].state != now.state;
        changedRows += changed;
        if (m_edited) {
            const PairRow &edited = m_edited->rows[pair];
            m_table->item(row, PhaseEditedColumn)->setText(degrees(edited.phaseDifferenceRad));
            m_table->item(row, RowEditedColumn)->setText(rowStateText(edited.state));
            m_table->item(row, RowEditedColumn)->setForeground(rowStateColour(edited.state));
        } else {
            m_table->item(row, PhaseEditedColumn)->setText(QStringLiteral("\u2014"));
            m_table->item(row, RowEditedColumn)->setText(QStringLiteral("\u2014"));
            m_table->item(row, RowEditedColumn)->setForeground(QBrush());
        }
        for (int column = 0; column < ColumnCount; ++column) {
            QTableWidgetItem *item = m_table->item(row, column);
            item->setBackground(changed && m_away.isEmpty() ? QBrush(kChangedBackground) : QBrush());
            if (!m_away.isEmpty())
                item->setForeground(kStaleColour);
            else if (column != RowNowColumn && column != RowEditedColumn)
                item->setForeground(QBrush());
            item->setToolTip(m_away.isEmpty() ? QString() : tr("The board is not connected: its last RPP"));
        }
    }

    m_maskNow->setText(QString::fromStdString(m_live->maskString()));
    m_bearingNow->setText(bearingOf(*m_live));
    m_maskEdited->setText(m_edited ? QString::fromStdString(m_edited->maskString()) : QStringLiteral("\u2014"));
    m_bearingEdited->setText(m_edited ? bearingOf(*m_edited) : QStringLiteral("\u2014"));

    if (!m_away.isEmpty()) {
        m_summary->setText(tr("%1: the last RPP it reported.").arg(m_away.left(1).toUpper() + m_away.mid(1)));
    } else if (!problem.isEmpty()) {
        m_summary->setText(problem);
    } else if (!m_document.hasPendingWrites()) {
        m_summary->setText(tr("No unwritten edits: the preview is the live estimate."));
    } else {
        QString moved;
        if (m_live->hasBearing() && m_edited->hasBearing()) {
            const double angle = std::acos(std::clamp(m_live->direction.dot(m_edited->direction), -1.0, 1.0));
            moved = tr("the bearing moves by %1\u00b0").arg(degrees(angle));
        } else if (m_live->hasBearing() != m_edited->hasBearing()) {
            moved = m_edited->hasBearing() ? tr("a bearing appears") : tr("the bearing is lost");
        } else {
            moved = tr("there is no bearing either way");
        }
        m_summary->setText(
            tr("With the %n unwritten edit(s): %1 row(s) change, %2.", nullptr, m_document.pendingCount())
                .arg(changedRows)
                .arg(moved));
    }
}

QString WhatIfView::summaryText() const { return m_summary->text(); }

QVariantMap WhatIfView::saveSettings() const { return headerSettings(m_table->horizontalHeader()); }

void WhatIfView::restoreSettings(const QVariantMap &settings)
{
    restoreHeaderSettings(m_table->horizontalHeader(), settings);
}

} // namespace reloki
