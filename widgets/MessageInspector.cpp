#include "MessageInspector.h"

#include "TableStyle.h"

#include <QHeaderView>
#include <QTableWidget>
#include <QVBoxLayout>

namespace reloki {

MessageInspector::MessageInspector(QWidget *parent) : QWidget(parent), m_table(new QTableWidget(0, ColumnCount, this))
{
    setObjectName(QStringLiteral("messageInspector"));
    m_table->setObjectName(QStringLiteral("messageInspectorTable"));
    m_table->setHorizontalHeaderLabels(
        {tr("Board"), tr("Type"), tr("Count"), tr("Rate (Hz)"), tr("Last value"), tr("Hex (last frame)")});
    m_table->setEditTriggers(QAbstractItemView::NoEditTriggers);
    m_table->setSelectionBehavior(QAbstractItemView::SelectRows);
    m_table->setWordWrap(false);
    m_table->verticalHeader()->hide();
    m_table->verticalHeader()->setDefaultSectionSize(m_table->fontMetrics().height() + 6);
    m_table->horizontalHeader()->setStretchLastSection(true);
    const int digit = m_table->fontMetrics().horizontalAdvance(QLatin1Char('0'));
    m_table->setColumnWidth(BoardColumn, 7 * digit);
    m_table->setColumnWidth(TypeColumn, 16 * digit);
    m_table->setColumnWidth(CountColumn, 9 * digit);
    m_table->setColumnWidth(RateColumn, 9 * digit);
    m_table->setColumnWidth(ValueColumn, 60 * digit);
    auto *layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(m_table);
}

void MessageInspector::refresh(const StationSnapshot &snapshot)
{
    // The snapshot lists types in (slot, type) order; rows follow it.
    if (m_table->rowCount() != static_cast<int>(snapshot.messages.size())) {
        m_table->setRowCount(static_cast<int>(snapshot.messages.size()));
        m_rows.clear();
    }
    QFont mono = m_table->font();
    mono.setFamily(QStringLiteral("monospace"));
    mono.setStyleHint(QFont::TypeWriter);
    for (int row = 0; row < static_cast<int>(snapshot.messages.size()); ++row) {
        const MessageTypeStats &stats = snapshot.messages[static_cast<std::size_t>(row)];
        const std::pair key(stats.slot, stats.type);
        m_rows[key] = row;
        Rate &rate = m_rates[key];
        if (rate.sinceUs == 0 || stats.count < rate.count) {
            rate = Rate{snapshot.takenHostUs, stats.count, 0.0, false};
        } else if (snapshot.takenHostUs - rate.sinceUs >= kRateIntervalUs) {
            rate.hz = static_cast<double>(stats.count - rate.count) /
                      (static_cast<double>(snapshot.takenHostUs - rate.sinceUs) / 1e6);
            rate.sinceUs = snapshot.takenHostUs;
            rate.count = stats.count;
            rate.valid = true;
        }
        const std::string_view name = proto::messageTypeName(stats.type);
        const BoardView *board = nullptr;
        for (const BoardView &view : snapshot.boards)
            board = view.slot == stats.slot ? &view : board;
        const QString texts[ColumnCount] = {
            board && board->info ? QString::number(board->info->boardId) : tr("?"),
            QStringLiteral("%1 (0x%2)")
                .arg(QString::fromLatin1(name.data(), static_cast<qsizetype>(name.size())))
                .arg(stats.type, 2, 16, QLatin1Char('0')),
            QString::number(stats.count),
            rate.valid ? QString::number(rate.hz, 'f', 1) : QStringLiteral("\u2014"),
            stats.lastValue,
            stats.lastHex,
        };
        for (int column = 0; column < ColumnCount; ++column) {
            QTableWidgetItem *item = m_table->item(row, column);
            if (!item) {
                item = new QTableWidgetItem;
                if (column == CountColumn || column == RateColumn || column == BoardColumn)
                    item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
                if (column == HexColumn)
                    item->setFont(mono);
                m_table->setItem(row, column, item);
            }
            if (item->text() != texts[column]) {
                item->setText(texts[column]);
                if (column == ValueColumn || column == HexColumn)
                    item->setToolTip(texts[column]);
            }
        }
    }
}

QString MessageInspector::value(int slot, std::uint8_t type, Column column) const
{
    const auto found = m_rows.find({slot, type});
    if (found == m_rows.end() || column < 0 || column >= ColumnCount)
        return {};
    const QTableWidgetItem *item = m_table->item(found->second, column);
    return item ? item->text() : QString();
}

QVariantMap MessageInspector::saveSettings() const { return headerSettings(m_table->horizontalHeader()); }

void MessageInspector::restoreSettings(const QVariantMap &settings)
{
    restoreHeaderSettings(m_table->horizontalHeader(), settings);
}

} // namespace reloki
