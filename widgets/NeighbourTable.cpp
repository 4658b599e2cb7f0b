#include "NeighbourTable.h"

#include "ColourChipDelegate.h"
#include "NeighbourTableModel.h"
#include "TableStyle.h"

#include <QHeaderView>
#include <QItemSelectionModel>
#include <QStyle>
#include <QTableView>
#include <QVBoxLayout>

#include <utility>

namespace reloki {

NeighbourTable::NeighbourTable(NeighbourSelection &selection, QWidget *parent)
    : QWidget(parent), m_selection(selection), m_model(new NeighbourTableModel(this)), m_view(new QTableView(this))
{
    setObjectName(QStringLiteral("neighbourTable"));
    m_model->setObjectName(QStringLiteral("neighbourTableModel"));
    m_view->setObjectName(QStringLiteral("neighbourTableView"));
    m_view->setModel(m_model);
    m_view->setItemDelegate(new ColourChipDelegate(m_view));
    m_view->setSelectionBehavior(QAbstractItemView::SelectRows);
    m_view->setSelectionMode(QAbstractItemView::SingleSelection);
    m_view->setAlternatingRowColors(true);
    m_view->verticalHeader()->hide();
    m_view->verticalHeader()->setDefaultSectionSize(m_view->fontMetrics().height() + 6);
    m_view->horizontalHeader()->setStretchLastSection(true);
    m_view->horizontalHeader()->setSectionsMovable(true);
    m_view->horizontalHeader()->setHighlightSections(false);
    // What users read first comes first, each column as wide as its header
    // and its values: the range and bearing, the rate and how live the
    // neighbour is; the position they give follows.
    QHeaderView *header = m_view->horizontalHeader();
    for (int column : {NeighbourTableModel::XColumn, NeighbourTableModel::YColumn, NeighbourTableModel::ZColumn})
        header->moveSection(header->visualIndex(column), NeighbourTableModel::ColumnCount - 1);
    const std::pair<int, QString> widestValues[] = {{NeighbourTableModel::IdColumn, QStringLiteral("000")},
                                                    {NeighbourTableModel::BoardColumn, QStringLiteral("000")},
                                                    {NeighbourTableModel::RangeColumn, QStringLiteral("00.00")},
                                                    {NeighbourTableModel::AzimuthColumn, QStringLiteral("-000.0")},
                                                    {NeighbourTableModel::ElevationColumn, QStringLiteral("-00.0")},
                                                    {NeighbourTableModel::RateColumn, QStringLiteral("00.0")},
                                                    {NeighbourTableModel::LastSeenColumn, QStringLiteral("000.0")},
                                                    {NeighbourTableModel::StatusColumn, QStringLiteral("stale")},
                                                    {NeighbourTableModel::XColumn, QStringLiteral("-00.00")},
                                                    {NeighbourTableModel::YColumn, QStringLiteral("-00.00")},
                                                    {NeighbourTableModel::ZColumn, QStringLiteral("-00.00")},
                                                    {NeighbourTableModel::SwarmXColumn, QStringLiteral("-00.00")},
                                                    {NeighbourTableModel::SwarmYColumn, QStringLiteral("-00.00")},
                                                    {NeighbourTableModel::SwarmZColumn, QStringLiteral("-00.00")}};
    for (const auto &[column, value] : widestValues)
        m_view->setColumnWidth(
            column, columnWidthFor(*m_view, {m_model->headerData(column, Qt::Horizontal).toString(), value}));

    showSwarmColumns(false);

    auto *layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(m_view);

    connect(m_view->selectionModel(), &QItemSelectionModel::selectionChanged, this,
            &NeighbourTable::onViewSelectionChanged);
    connect(&m_selection, &NeighbourSelection::selectionChanged, this, &NeighbourTable::followSelection);
}

void NeighbourTable::refresh(const StationSnapshot &snapshot)
{
    const int before = m_model->rowCount();
    m_model->refresh(snapshot);
    showSwarmColumns(m_model->swarmShown());
    fitStatusColumn();
    // A neighbour selected elsewhere before its row existed gets it now.
    if (m_model->rowCount() != before)
        followSelection();
}

void NeighbourTable::showSwarmColumns(bool shown)
{
    // Only while the swarm frame is on: they would be blank otherwise.
    for (int column :
         {NeighbourTableModel::SwarmXColumn, NeighbourTableModel::SwarmYColumn, NeighbourTableModel::SwarmZColumn})
        if (m_view->isColumnHidden(column) == shown)
            m_view->setColumnHidden(column, !shown);
}

void NeighbourTable::fitStatusColumn()
{
    // Grows for a longer status ("no bearing: too few rows"), never shrinks:
    // a column that followed every refresh would make the table jump.
    QStringList texts{m_model->headerData(NeighbourTableModel::StatusColumn, Qt::Horizontal).toString()};
    for (int row = 0; row < m_model->rowCount(); ++row)
        texts << m_model->index(row, NeighbourTableModel::StatusColumn).data().toString();
    const int needed = columnWidthFor(*m_view, texts);
    if (needed > m_view->columnWidth(NeighbourTableModel::StatusColumn))
        m_view->setColumnWidth(NeighbourTableModel::StatusColumn, needed);
}

int NeighbourTable::keyColumnsWidth() const
{
    int width = 2 * m_view->frameWidth() + m_view->style()->pixelMetric(QStyle::PM_ScrollBarExtent, nullptr, m_view);
    for (int column = 0; column <= NeighbourTableModel::StatusColumn; ++column)
        if (column < NeighbourTableModel::XColumn || column > NeighbourTableModel::ZColumn)
            width += m_view->columnWidth(column);
    return width;
}

void NeighbourTable::onViewSelectionChanged()
{
    if (m_syncing)
        return;
    const QModelIndexList rows = m_view->selectionModel()->selectedRows();
    if (rows.isEmpty())
        m_selection.select(std::nullopt);
    else
        m_selection.select(m_model->keyAt(rows.first().row()));
}

void NeighbourTable::followSelection()
{
    const auto &key = m_selection.selected();
    const int row = key ? m_model->rowOf(*key) : -1;
    const QModelIndexList current = m_view->selectionModel()->selectedRows();
    if ((row < 0 && current.isEmpty()) || (current.size() == 1 && current.first().row() == row))
        return;
    m_syncing = true;
    if (row < 0) {
        m_view->selectionModel()->clearSelection();
    } else {
        m_view->selectionModel()->select(m_model->index(row, 0),
                                         QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
        m_view->scrollTo(m_model->index(row, 0));
    }
    m_syncing = false;
}

QVariantMap NeighbourTable::saveSettings() const { return headerSettings(m_view->horizontalHeader()); }

void NeighbourTable::restoreSettings(const QVariantMap &settings)
{
    restoreHeaderSettings(m_view->horizontalHeader(), settings);
}

} // namespace reloki
