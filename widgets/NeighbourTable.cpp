#include "NeighbourTable.h"

#include "NeighbourTableModel.h"
#include "TableStyle.h"

#include <QHeaderView>
#include <QItemSelectionModel>
#include <QTableView>
#include <QVBoxLayout>

namespace reloki {

NeighbourTable::NeighbourTable(NeighbourSelection &selection, QWidget *parent)
    : QWidget(parent), m_selection(selection), m_model(new NeighbourTableModel(this)), m_view(new QTableView(this))
{
    setObjectName(QStringLiteral("neighbourTable"));
    m_model->setObjectName(QStringLiteral("neighbourTableModel"));
    m_view->setObjectName(QStringLiteral("neighbourTableView"));
    m_view->setModel(m_model);
    m_view->setSelectionBehavior(QAbstractItemView::SelectRows);
    m_view->setSelectionMode(QAbstractItemView::SingleSelection);
    m_view->setAlternatingRowColors(true);
    m_view->verticalHeader()->hide();
    m_view->verticalHeader()->setDefaultSectionSize(m_view->fontMetrics().height() + 6);
    m_view->horizontalHeader()->setStretchLastSection(true);
    m_view->horizontalHeader()->setSectionsMovable(true);
    m_view->horizontalHeader()->setHighlightSections(false);
    // Wide enough for the header and the values, so the status stays in view.
    for (int column = 0; column < NeighbourTableModel::StatusColumn; ++column) {
        const QString header = m_model->headerData(column, Qt::Horizontal).toString();
        m_view->setColumnWidth(column, m_view->fontMetrics().horizontalAdvance(header + QStringLiteral("00")));
    }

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
    // A neighbour selected elsewhere before its row existed gets it now.
    if (m_model->rowCount() != before)
        followSelection();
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
