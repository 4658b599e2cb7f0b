#include "ConfigDiffDialog.h"

#include <QCheckBox>
#include <QDialogButtonBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

namespace reloki {

namespace {

const QColor kChangedBackground(255, 243, 196);
const QColor kRefusedText(120, 120, 120);

QString stateText(const ConfigDiffEntry &entry)
{
    switch (entry.state) {
    case ConfigDiffState::Unchanged:
        return ConfigDiffDialog::tr("unchanged");
    case ConfigDiffState::Changed:
        return ConfigDiffDialog::tr("changed");
    case ConfigDiffState::ReadOnly:
        return ConfigDiffDialog::tr("read-only: not written");
    case ConfigDiffState::Unknown:
        return ConfigDiffDialog::tr("unknown to the board: not written");
    case ConfigDiffState::Missing:
        break;
    }
    return ConfigDiffDialog::tr("not in the file: left as it is");
}

QString orAbsent(const std::string &text)
{
    return text.empty() ? QStringLiteral("\u2014") : QString::fromStdString(text);
}

} // namespace

ConfigDiffDialog::ConfigDiffDialog(ConfigDiff diff, const QStringList &warnings, const QString &path, QWidget *parent)
    : QDialog(parent), m_diff(std::move(diff)), m_path(path),
      m_table(new QTableWidget(int(m_diff.entries.size()), ColumnCount, this)), m_counts(new QLabel(this)),
      m_warnings(new QLabel(this)), m_showUnchanged(new QCheckBox(tr("Show unchanged rows"), this)),
      m_apply(new QPushButton(this))
{
    setObjectName(QStringLiteral("configDiffDialog"));
    setWindowTitle(tr("Apply %1 to the board").arg(path));
    m_table->setObjectName(QStringLiteral("diffTable"));
    m_counts->setObjectName(QStringLiteral("diffCounts"));
    m_warnings->setObjectName(QStringLiteral("diffWarnings"));
    m_showUnchanged->setObjectName(QStringLiteral("diffShowUnchanged"));
    m_apply->setObjectName(QStringLiteral("diffApplyButton"));

    m_table->setHorizontalHeaderLabels({tr("Parameter"), tr("Board"), tr("File"), tr("State")});
    m_table->verticalHeader()->hide();
    m_table->setEditTriggers(QAbstractItemView::NoEditTriggers);
    m_table->setSelectionBehavior(QAbstractItemView::SelectRows);
    m_table->horizontalHeader()->setStretchLastSection(true);
    for (int row = 0; row < int(m_diff.entries.size()); ++row) {
        const ConfigDiffEntry &entry = m_diff.entries[std::size_t(row)];
        auto *name = new QTableWidgetItem(QString::fromStdString(entry.name));
        const bool changed = entry.state == ConfigDiffState::Changed;
        // Only a changed row can be written; the rest explain themselves.
        name->setFlags(changed ? Qt::ItemIsEnabled | Qt::ItemIsSelectable | Qt::ItemIsUserCheckable
                               : Qt::ItemIsEnabled | Qt::ItemIsSelectable);
        if (changed)
            name->setCheckState(Qt::Checked);
        m_table->setItem(row, NameColumn, name);
        m_table->setItem(row, BoardColumn, new QTableWidgetItem(orAbsent(entry.currentText)));
        m_table->setItem(row, FileColumn, new QTableWidgetItem(orAbsent(entry.targetText)));
        m_table->setItem(row, StateColumn, new QTableWidgetItem(stateText(entry)));
        for (int column = 0; column < ColumnCount; ++column) {
            QTableWidgetItem *item = m_table->item(row, column);
            if (changed)
                item->setBackground(kChangedBackground);
            else if (entry.state != ConfigDiffState::Unchanged)
                item->setForeground(kRefusedText);
        }
    }
    m_table->resizeColumnsToContents();

    m_counts->setText(countsText());
    m_warnings->setWordWrap(true);
    m_warnings->setVisible(!warnings.isEmpty());
    if (!warnings.isEmpty()) {
        QStringList lines;
        for (const QString &warning : warnings)
            lines.append(QStringLiteral("\u26a0 ") + warning);
        m_warnings->setText(lines.join(QLatin1Char('\n')));
        m_warnings->setStyleSheet(QStringLiteral("QLabel { background: #ffe0c0; color: #803000; padding: 4px; }"));
    }

    auto *checkAll = new QPushButton(tr("Check all changed"), this);
    checkAll->setObjectName(QStringLiteral("diffCheckAll"));
    auto *checkNone = new QPushButton(tr("Uncheck all"), this);
    checkNone->setObjectName(QStringLiteral("diffCheckNone"));
    connect(checkAll, &QPushButton::clicked, this, [this] {
        for (const ConfigDiffEntry &entry : m_diff.entries)
            setChecked(QString::fromStdString(entry.name), true);
    });
    connect(checkNone, &QPushButton::clicked, this, [this] {
        for (const ConfigDiffEntry &entry : m_diff.entries)
            setChecked(QString::fromStdString(entry.name), false);
    });
    auto *buttons = new QDialogButtonBox(QDialogButtonBox::Cancel, this);
    buttons->addButton(m_apply, QDialogButtonBox::AcceptRole);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    connect(m_apply, &QPushButton::clicked, this, [this] {
        const QStringList names = checkedNames();
        if (names.isEmpty())
            return;
        emit applyRequested(names);
        accept();
    });
    connect(m_table, &QTableWidget::itemChanged, this, &ConfigDiffDialog::updateApplyButton);
    connect(m_showUnchanged, &QCheckBox::toggled, this, &ConfigDiffDialog::updateHiddenRows);

    auto *header = new QLabel(tr("What the file would change on the board. Only checked rows are written, each "
                                 "verified by read-back."),
                              this);
    header->setWordWrap(true);
    auto *tools = new QHBoxLayout;
    tools->addWidget(m_counts, 1);
    tools->addWidget(m_showUnchanged);
    tools->addWidget(checkAll);
    tools->addWidget(checkNone);
    auto *layout = new QVBoxLayout(this);
    layout->addWidget(header);
    layout->addWidget(m_warnings);
    layout->addLayout(tools);
    layout->addWidget(m_table, 1);
    layout->addWidget(buttons);
    resize(720, 520);
    updateHiddenRows();
    updateApplyButton();
}

QStringList ConfigDiffDialog::checkedNames() const
{
    QStringList names;
    for (int row = 0; row < m_table->rowCount(); ++row) {
        const QTableWidgetItem *item = m_table->item(row, NameColumn);
        if ((item->flags() & Qt::ItemIsUserCheckable) && item->checkState() == Qt::Checked)
            names.append(item->text());
    }
    return names;
}

bool ConfigDiffDialog::setChecked(const QString &name, bool checked)
{
    const int row = rowOf(name);
    if (row < 0)
        return false;
    QTableWidgetItem *item = m_table->item(row, NameColumn);
    if (!(item->flags() & Qt::ItemIsUserCheckable))
        return false;
    item->setCheckState(checked ? Qt::Checked : Qt::Unchecked);
    return true;
}

int ConfigDiffDialog::rowOf(const QString &name) const
{
    for (int row = 0; row < m_table->rowCount(); ++row) {
        if (m_table->item(row, NameColumn)->text() == name)
            return row;
    }
    return -1;
}

QString ConfigDiffDialog::countsText() const
{
    return tr("%1 changed \u00b7 %2 unchanged \u00b7 %3 unknown \u00b7 %4 read-only \u00b7 %5 not in the file")
        .arg(m_diff.changed)
        .arg(m_diff.unchanged)
        .arg(m_diff.unknown)
        .arg(m_diff.readOnly)
        .arg(m_diff.missing);
}

QString ConfigDiffDialog::warningsText() const { return m_warnings->text(); }

void ConfigDiffDialog::updateApplyButton()
{
    const int count = int(checkedNames().size());
    m_apply->setText(tr("Write %n checked", nullptr, count));
    m_apply->setEnabled(count > 0);
}

void ConfigDiffDialog::updateHiddenRows()
{
    for (int row = 0; row < int(m_diff.entries.size()); ++row) {
        const ConfigDiffState state = m_diff.entries[std::size_t(row)].state;
        const bool quiet = state == ConfigDiffState::Unchanged || state == ConfigDiffState::Missing;
        m_table->setRowHidden(row, quiet && !m_showUnchanged->isChecked());
    }
}

} // namespace reloki
