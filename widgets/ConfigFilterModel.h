#pragma once

#include <QSortFilterProxyModel>

namespace reloki {

/// Filters a ConfigTreeModel: a search (case-insensitive, over names,
/// descriptions and units), "modified from default only" and "pending
/// only" (edits not yet verified on the board). A group is
/// shown while any of its parameters is.
class ConfigFilterModel : public QSortFilterProxyModel {
    Q_OBJECT
public:
    explicit ConfigFilterModel(QObject *parent = nullptr);

    void setSearchText(const QString &text);
    const QString &searchText() const { return m_search; }
    void setModifiedOnly(bool modifiedOnly);
    bool modifiedOnly() const { return m_modifiedOnly; }
    void setPendingOnly(bool pendingOnly);
    bool pendingOnly() const { return m_pendingOnly; }
    /// The number of parameter rows shown.
    int shownParameterCount() const;

protected:
    bool filterAcceptsRow(int sourceRow, const QModelIndex &sourceParent) const override;

private:
    QString m_search;
    bool m_modifiedOnly = false;
    bool m_pendingOnly = false;
};

} // namespace reloki
