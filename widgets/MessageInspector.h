#pragma once

#include "StationState.h"

#include <QVariantMap>
#include <QWidget>

#include <map>

class QTableWidget;

namespace reloki {

/// Per board and message type: count, rate (Hz, from successive
/// snapshots), the last decoded value and its bytes in hex
/// (MessageTypeStats).
class MessageInspector : public QWidget {
    Q_OBJECT
public:
    enum Column { BoardColumn, TypeColumn, CountColumn, RateColumn, ValueColumn, HexColumn, ColumnCount };
    static constexpr qint64 kRateIntervalUs = 1'000'000;

    /// objectNames: "messageInspector", its table "messageInspectorTable".
    explicit MessageInspector(QWidget *parent = nullptr);

    void refresh(const StationSnapshot &snapshot);

    QVariantMap saveSettings() const;
    void restoreSettings(const QVariantMap &settings);

    /// The text of `column` in the row of (slot, type), or empty.
    QString value(int slot, std::uint8_t type, Column column) const;

private:
    struct Rate {
        qint64 sinceUs = 0;
        std::uint64_t count = 0;
        double hz = 0.0;
        bool valid = false;
    };
    QTableWidget *m_table;
    std::map<std::pair<int, std::uint8_t>, Rate> m_rates;
    std::map<std::pair<int, std::uint8_t>, int> m_rows;
};

} // namespace reloki
