#pragma once

#include <QAbstractItemModel>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace reloki {

class ConfigDocument;
struct ParameterSpec;

/// The parameters of a ConfigDocument as a two-level tree: the schema's
/// groups (board, radio, array, ...) and their parameters, in schema
/// order. Columns: name, value (display unit, editable unless read-only),
/// default, state (synced, pending, writing, failed with the board's
/// reason, or the validation message of a refused value). A thin observer:
/// it owns no value and edits through the document.
class ConfigTreeModel : public QAbstractItemModel {
    Q_OBJECT
public:
    enum Column { NameColumn, ValueColumn, DefaultColumn, StateColumn, ColumnCount };

    /// QString: the parameter's dotted name (empty on group rows).
    static constexpr int NameRole = Qt::UserRole + 1;
    /// bool: the value differs from the schema default.
    static constexpr int ModifiedRole = Qt::UserRole + 2;
    /// int: a ParameterSyncState.
    static constexpr int SyncStateRole = Qt::UserRole + 3;
    /// QString: what the search matches (name, description, unit).
    static constexpr int SearchTextRole = Qt::UserRole + 4;
    /// QString: the validation message of the last value refused.
    static constexpr int ValidationRole = Qt::UserRole + 5;

    explicit ConfigTreeModel(ConfigDocument &document, QObject *parent = nullptr);

    /// The index of `name` in `column`; invalid for an unknown name.
    QModelIndex indexOf(const QString &name, int column = NameColumn) const;
    /// The spec of a parameter row; nullptr on group rows.
    const ParameterSpec *specAt(const QModelIndex &index) const;

    QModelIndex index(int row, int column, const QModelIndex &parent = {}) const override;
    QModelIndex parent(const QModelIndex &child) const override;
    int rowCount(const QModelIndex &parent = {}) const override;
    int columnCount(const QModelIndex &parent = {}) const override;
    QVariant data(const QModelIndex &index, int role = Qt::DisplayRole) const override;
    bool setData(const QModelIndex &index, const QVariant &value, int role = Qt::EditRole) override;
    QVariant headerData(int section, Qt::Orientation orientation, int role = Qt::DisplayRole) const override;
    Qt::ItemFlags flags(const QModelIndex &index) const override;

private:
    struct Group {
        QString name;
        std::vector<std::size_t> specs; ///< schema indices
    };
    // internalId: 0 on group rows, schema index + 1 on parameter rows.
    static constexpr quintptr kGroupId = 0;

    QVariant parameterData(const ParameterSpec &spec, int column, int role) const;
    void onParameterChanged(const QString &name);
    void onValuesReset();

    ConfigDocument &m_document;
    std::vector<Group> m_groups;
    /// Per schema index: its group and its row in it.
    std::vector<std::pair<int, int>> m_position;
};

} // namespace reloki
