#pragma once

#include "StationState.h"

#include <QVariantMap>
#include <QWidget>

#include <map>

class QTableWidget;

namespace reloki {

/// How healthy each board and its link are: one column per board, one row
/// per figure (state, identity, RPP attempts and failures by phase, CSMA
/// backoffs, queue depth, link counters with bytes/s and frames/s computed
/// from successive snapshots).
class BoardHealthView : public QWidget {
    Q_OBJECT
public:
    enum Metric {
        StateMetric,
        LinkMetric,
        BoardIdMetric,
        SerialMetric,
        FirmwareMetric,
        UptimeMetric,
        RppAttemptsMetric,
        FailuresInitMetric,
        FailuresDataMetric,
        FailuresRangingMetric,
        FailuresBearingMetric,
        CsmaBackoffsMetric,
        QueueDepthMetric,
        BytesPerSecondMetric,
        FramesPerSecondMetric,
        CrcErrorsMetric,
        ResyncsMetric,
        SeqGapsMetric,
        UnknownTypesMetric,
        MalformedMetric,
        RebootsMetric,
        ReconnectsMetric,
        LastErrorMetric,
        MetricCount
    };
    /// Rates are averaged over at least this long, so they read steadily.
    static constexpr qint64 kRateIntervalUs = 1'000'000;

    /// objectNames: "boardHealthView", its table "boardHealthTable".
    explicit BoardHealthView(QWidget *parent = nullptr);

    void refresh(const StationSnapshot &snapshot);

    QVariantMap saveSettings() const;
    void restoreSettings(const QVariantMap &settings);

    /// The text shown for `metric` of the board in `slot` (empty if none).
    QString value(int slot, Metric metric) const;
    /// The width that shows `boards` boards' columns side by side, with
    /// the figures' names and a vertical scroll bar.
    int widthFor(int boards) const;

private:
    struct RateState {
        qint64 sinceUs = 0;
        std::uint64_t bytes = 0;
        std::uint64_t frames = 0;
        double bytesPerSecond = 0.0;
        double framesPerSecond = 0.0;
        bool valid = false;
    };
    int columnOf(int slot);

    QTableWidget *m_table;
    std::map<int, int> m_columns; ///< slot -> column
    std::map<int, RateState> m_rates;
};

} // namespace reloki
