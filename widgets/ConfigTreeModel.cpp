#include "ConfigTreeModel.h"

#include "ConfigDocument.h"

#include <QBrush>
#include <QColor>
#include <QFont>

#include <algorithm>

namespace reloki {

namespace {

const QColor kPendingBackground(255, 243, 196);
const QColor kWritingBackground(214, 232, 255);
const QColor kFailedBackground(255, 210, 210);
const QColor kFailedText(170, 0, 0);
const QColor kReadOnlyText(120, 120, 120);

QString stateText(ParameterSyncState state, bool online)
{
    switch (state) {
    case ParameterSyncState::Synced:
        return online ? ConfigTreeModel::tr("synced") : QString();
    case ParameterSyncState::Pending:
        return online ? ConfigTreeModel::tr("pending") : ConfigTreeModel::tr("edited");
    case ParameterSyncState::Writing:
        return ConfigTreeModel::tr("writing\u2026");
    case ParameterSyncState::Failed:
        break;
    }
    return ConfigTreeModel::tr("failed");
}

QString limitsText(const ParameterSpec &spec)
{
    switch (spec.type) {
    case ParameterType::Bool:
        return ConfigTreeModel::tr("true or false");
    case ParameterType::Enum: {
        QStringList names;
        for (const std::string &name : spec.enumValues)
            names.append(QString::fromStdString(name));
        return names.join(QStringLiteral(", "));
    }
    case ParameterType::Int:
    case ParameterType::Real:
        break;
    }
    // The limits are the whole rule: the board keeps any value within them
    // (docs/protocol.md, the parameters); the schema's step is only the
    // increment a spin box offers.
    return ConfigTreeModel::tr("%1 to %2")
        .arg(parameterDisplayText(spec, ParameterValue{spec.minimum}),
             parameterDisplayText(spec, ParameterValue{spec.maximum}));
}

} // namespace

ConfigTreeModel::ConfigTreeModel(ConfigDocument &document, QObject *parent)
    : QAbstractItemModel(parent), m_document(document)
{
    const auto specs = document.schema().parameters();
    m_position.resize(specs.size());
    for (std::size_t i = 0; i < specs.size(); ++i) {
        const QString group = QString::fromStdString(specs[i].group);
        auto found = std::find_if(m_groups.begin(), m_groups.end(), [&](const Group &g) { return g.name == group; });
        if (found == m_groups.end())
            found = m_groups.insert(m_groups.end(), Group{group, {}});
        m_position[i] = {int(found - m_groups.begin()), int(found->specs.size())};
        found->specs.push_back(i);
    }
    connect(&m_document, &ConfigDocument::parameterChanged, this, &ConfigTreeModel::onParameterChanged);
    connect(&m_document, &ConfigDocument::valuesReset, this, &ConfigTreeModel::onValuesReset);
    connect(&m_document, &ConfigDocument::boardChanged, this, &ConfigTreeModel::onValuesReset);
}

QModelIndex ConfigTreeModel::indexOf(const QString &name, int column) const
{
    const std::optional<std::size_t> spec = m_document.schema().indexOf(name.toStdString());
    if (!spec)
        return {};
    const auto [group, row] = m_position[*spec];
    return createIndex(row, column, quintptr(*spec) + 1);
}

const ParameterSpec *ConfigTreeModel::specAt(const QModelIndex &index) const
{
    if (!index.isValid() || index.internalId() == kGroupId)
        return nullptr;
    return &m_document.schema().at(std::size_t(index.internalId() - 1));
}

QModelIndex ConfigTreeModel::index(int row, int column, const QModelIndex &parent) const
{
    if (row < 0 || column < 0 || column >= ColumnCount)
        return {};
    if (!parent.isValid())
        return row < int(m_groups.size()) ? createIndex(row, column, kGroupId) : QModelIndex();
    if (parent.internalId() != kGroupId || parent.row() >= int(m_groups.size()))
        return {};
    const Group &group = m_groups[std::size_t(parent.row())];
    if (row >= int(group.specs.size()))
        return {};
    return createIndex(row, column, quintptr(group.specs[std::size_t(row)]) + 1);
}

QModelIndex ConfigTreeModel::parent(const QModelIndex &child) const
{
    if (!child.isValid() || child.internalId() == kGroupId)
        return {};
    return createIndex(m_position[std::size_t(child.internalId() - 1)].first, 0, kGroupId);
}

int ConfigTreeModel::rowCount(const QModelIndex &parent) const
{
    if (!parent.isValid())
        return int(m_groups.size());
    if (parent.column() != 0 || parent.internalId() != kGroupId)
        return 0;
    return int(m_groups[std::size_t(parent.row())].specs.size());
}

int ConfigTreeModel::columnCount(const QModelIndex &) const { return ColumnCount; }

QVariant ConfigTreeModel::data(const QModelIndex &index, int role) const
{
    if (!index.isValid())
        return {};
    if (const ParameterSpec *spec = specAt(index))
        return parameterData(*spec, index.column(), role);
    const Group &group = m_groups[std::size_t(index.row())];
    if (index.column() == NameColumn && role == Qt::DisplayRole)
        return group.name;
    if (index.column() == NameColumn && role == Qt::FontRole) {
        QFont bold;
        bold.setBold(true);
        return bold;
    }
    if (role == NameRole)
        return QString();
    return {};
}

QVariant ConfigTreeModel::parameterData(const ParameterSpec &spec, int column, int role) const
{
    const ParameterSyncState state = m_document.state(spec.name);
    const QString validation = m_document.validationMessage(spec.name);
    const bool modified = m_document.isModifiedFromDefault(spec.name);
    switch (role) {
    case NameRole:
        return QString::fromStdString(spec.name);
    case ModifiedRole:
        return modified;
    case SyncStateRole:
        return int(state);
    case ValidationRole:
        return validation;
    case SearchTextRole:
        return QString::fromStdString(spec.name + ' ' + spec.description + ' ' + spec.displayUnit);
    case Qt::DisplayRole:
        switch (column) {
        case NameColumn:
            return QString::fromStdString(spec.name.substr(spec.group.size() + 1));
        case ValueColumn:
            return parameterCellText(spec, m_document.value(spec.name));
        case DefaultColumn:
            return parameterCellText(spec, spec.defaultValue);
        case StateColumn: {
            // The refusal of what was just typed is the most urgent news.
            if (!validation.isEmpty())
                return tr("\u2717 %1").arg(validation);
            QString text = stateText(state, m_document.isOnline());
            if (state == ParameterSyncState::Failed)
                text += QStringLiteral(": ") + m_document.failureReason(spec.name);
            if (spec.readOnly)
                text = text.isEmpty() ? tr("read-only") : tr("%1, read-only").arg(text);
            else if (spec.rebootRequired)
                text = text.isEmpty() ? tr("needs reboot") : tr("%1 \u00b7 needs reboot").arg(text);
            return text;
        }
        default:
            return {};
        }
    case Qt::EditRole:
        if (column == ValueColumn)
            return parameterEditText(spec, m_document.value(spec.name));
        return {};
    case Qt::ToolTipRole: {
        QString tip = QStringLiteral("<b>%1</b><br>%2<br>%3: %4<br>%5: %6")
                          .arg(QString::fromStdString(spec.name).toHtmlEscaped(),
                               QString::fromStdString(spec.description).toHtmlEscaped(), tr("Allowed"),
                               limitsText(spec).toHtmlEscaped(), tr("Default"),
                               parameterDisplayText(spec, spec.defaultValue).toHtmlEscaped());
        if (spec.rebootRequired)
            tip += QStringLiteral("<br>") + tr("Takes effect after save to flash and a reboot.");
        if (!validation.isEmpty())
            tip += QStringLiteral("<br><span style='color:#aa0000'>%1</span>").arg(validation.toHtmlEscaped());
        if (state == ParameterSyncState::Failed)
            tip += QStringLiteral("<br><span style='color:#aa0000'>%1</span>")
                       .arg(tr("Write failed: %1").arg(m_document.failureReason(spec.name)).toHtmlEscaped());
        return tip;
    }
    case Qt::FontRole:
        if (column == ValueColumn && modified) {
            QFont bold;
            bold.setBold(true);
            return bold;
        }
        return {};
    case Qt::ForegroundRole:
        if (column == StateColumn && (state == ParameterSyncState::Failed || !validation.isEmpty()))
            return QBrush(kFailedText);
        if (spec.readOnly)
            return QBrush(kReadOnlyText);
        return {};
    case Qt::BackgroundRole:
        if (column != ValueColumn && column != StateColumn)
            return {};
        if (state == ParameterSyncState::Failed || !validation.isEmpty())
            return QBrush(kFailedBackground);
        if (state == ParameterSyncState::Writing)
            return QBrush(kWritingBackground);
        if (state == ParameterSyncState::Pending)
            return QBrush(kPendingBackground);
        return {};
    default:
        return {};
    }
}

bool ConfigTreeModel::setData(const QModelIndex &index, const QVariant &value, int role)
{
    const ParameterSpec *spec = specAt(index);
    if (!spec || role != Qt::EditRole || index.column() != ValueColumn || spec->readOnly)
        return false;
    // A refused value leaves the model as it was; the state column says why.
    return m_document.setValueText(spec->name, value.toString());
}

QVariant ConfigTreeModel::headerData(int section, Qt::Orientation orientation, int role) const
{
    if (orientation != Qt::Horizontal || role != Qt::DisplayRole)
        return {};
    switch (section) {
    case NameColumn:
        return tr("Parameter");
    case ValueColumn:
        return tr("Value");
    case DefaultColumn:
        return tr("Default");
    case StateColumn:
        return tr("State");
    default:
        return {};
    }
}

Qt::ItemFlags ConfigTreeModel::flags(const QModelIndex &index) const
{
    if (!index.isValid())
        return Qt::NoItemFlags;
    Qt::ItemFlags flags = Qt::ItemIsEnabled | Qt::ItemIsSelectable;
    const ParameterSpec *spec = specAt(index);
    if (!spec)
        return flags;
    flags |= Qt::ItemNeverHasChildren;
    if (index.column() == ValueColumn && !spec->readOnly)
        flags |= Qt::ItemIsEditable;
    return flags;
}

void ConfigTreeModel::onParameterChanged(const QString &name)
{
    const QModelIndex first = indexOf(name, NameColumn);
    if (first.isValid())
        emit dataChanged(first, indexOf(name, ColumnCount - 1));
}

void ConfigTreeModel::onValuesReset()
{
    // The rows never change; only what they show.
    for (int group = 0; group < int(m_groups.size()); ++group) {
        const QModelIndex parent = index(group, 0);
        const int rows = rowCount(parent);
        if (rows > 0)
            emit dataChanged(index(0, 0, parent), index(rows - 1, ColumnCount - 1, parent));
    }
}

} // namespace reloki
