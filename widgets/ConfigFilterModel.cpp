#include "ConfigFilterModel.h"

#include "ConfigDocument.h"
#include "ConfigTreeModel.h"

namespace reloki {

ConfigFilterModel::ConfigFilterModel(QObject *parent) : QSortFilterProxyModel(parent)
{
    setRecursiveFilteringEnabled(true);
    // The modified flag changes with every edit: filter again on each.
    setDynamicSortFilter(true);
    setFilterRole(ConfigTreeModel::ModifiedRole);
}

void ConfigFilterModel::setSearchText(const QString &text)
{
    if (text == m_search)
        return;
    m_search = text;
    invalidateRowsFilter();
}

void ConfigFilterModel::setModifiedOnly(bool modifiedOnly)
{
    if (modifiedOnly == m_modifiedOnly)
        return;
    m_modifiedOnly = modifiedOnly;
    invalidateRowsFilter();
}

void ConfigFilterModel::setPendingOnly(bool pendingOnly)
{
    if (pendingOnly == m_pendingOnly)
        return;
    m_pendingOnly = pendingOnly;
    invalidateRowsFilter();
}

int ConfigFilterModel::shownParameterCount() const
{
    int count = 0;
    for (int group = 0; group < rowCount(); ++group)
        count += rowCount(index(group, 0));
    return count;
}

bool ConfigFilterModel::filterAcceptsRow(int sourceRow, const QModelIndex &sourceParent) const
{
    const QModelIndex row = sourceModel()->index(sourceRow, 0, sourceParent);
    const bool isGroup = !sourceParent.isValid();
    const bool filtering = m_modifiedOnly || m_pendingOnly || !m_search.trimmed().isEmpty();
    // Recursive filtering shows a group when one of its rows is accepted.
    if (isGroup)
        return !filtering;
    if (m_modifiedOnly && !row.data(ConfigTreeModel::ModifiedRole).toBool())
        return false;
    if (m_pendingOnly &&
        row.data(ConfigTreeModel::SyncStateRole).toInt() == static_cast<int>(ParameterSyncState::Synced))
        return false;
    const QString search = m_search.trimmed();
    return search.isEmpty() ||
           row.data(ConfigTreeModel::SearchTextRole).toString().contains(search, Qt::CaseInsensitive);
}

} // namespace reloki
