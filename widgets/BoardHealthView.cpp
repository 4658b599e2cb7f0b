#include "BoardHealthView.h"

#include "BoardInfo.h"
#include "BoardNames.h"

#include <QHeaderView>
#include <QStyle>
#include <QTableWidget>
#include <QVBoxLayout>

namespace reloki {

namespace {

QString metricName(int metric)
{
    switch (metric) {
    case BoardHealthView::StateMetric:
        return BoardHealthView::tr("State");
    case BoardHealthView::LinkMetric:
        return BoardHealthView::tr("Link");
    case BoardHealthView::BoardIdMetric:
        return BoardHealthView::tr("Board id");
    case BoardHealthView::SerialMetric:
        return BoardHealthView::tr("USB serial");
    case BoardHealthView::FirmwareMetric:
        return BoardHealthView::tr("Firmware");
    case BoardHealthView::UptimeMetric:
        return BoardHealthView::tr("Uptime (s)");
    case BoardHealthView::RppAttemptsMetric:
        return BoardHealthView::tr("RPP attempts");
    case BoardHealthView::FailuresInitMetric:
        return BoardHealthView::tr("Failures: init");
    case BoardHealthView::FailuresDataMetric:
        return BoardHealthView::tr("Failures: data");
    case BoardHealthView::FailuresRangingMetric:
        return BoardHealthView::tr("Failures: ranging");
    case BoardHealthView::FailuresBearingMetric:
        return BoardHealthView::tr("Failures: bearing");
    case BoardHealthView::CsmaBackoffsMetric:
        return BoardHealthView::tr("CSMA backoffs");
    case BoardHealthView::QueueDepthMetric:
        return BoardHealthView::tr("Queue depth");
    case BoardHealthView::BytesPerSecondMetric:
        return BoardHealthView::tr("Bytes/s");
    case BoardHealthView::FramesPerSecondMetric:
        return BoardHealthView::tr("Frames/s");
    case BoardHealthView::CrcErrorsMetric:
        return BoardHealthView::tr("CRC failures");
    case BoardHealthView::ResyncsMetric:
        return BoardHealthView::tr("Resyncs");
    case BoardHealthView::SeqGapsMetric:
        return BoardHealthView::tr("Sequence gaps");
    case BoardHealthView::UnknownTypesMetric:
        return BoardHealthView::tr("Unknown types");
    case BoardHealthView::MalformedMetric:
        return BoardHealthView::tr("Malformed");
    case BoardHealthView::RebootsMetric:
        return BoardHealthView::tr("Reboots");
    case BoardHealthView::ReconnectsMetric:
        return BoardHealthView::tr("Reconnects");
    case BoardHealthView::LastErrorMetric:
        return BoardHealthView::tr("Last error");
    default:
        break;
    }
    return {};
}

QColor stateColour(BoardState state)
{
    switch (state) {
    case BoardState::Connected:
        return QColor(30, 130, 50);
    case BoardState::Replaying:
        return QColor(20, 100, 190);
    case BoardState::Connecting:
    case BoardState::Handshaking:
    case BoardState::Reconnecting:
        return QColor(170, 120, 0);
    case BoardState::Stale:
        return QColor(200, 90, 0);
    case BoardState::Incompatible:
        return QColor(180, 0, 0);
    case BoardState::Closed:
        break;
    }
    return QColor(120, 120, 120);
}

// Counters that should stay at zero on a healthy link draw attention when not.
bool isTrouble(int metric)
{
    switch (metric) {
    case BoardHealthView::CrcErrorsMetric:
    case BoardHealthView::ResyncsMetric:
    case BoardHealthView::SeqGapsMetric:
    case BoardHealthView::MalformedMetric:
    case BoardHealthView::RebootsMetric:
    case BoardHealthView::FailuresInitMetric:
    case BoardHealthView::FailuresDataMetric:
    case BoardHealthView::FailuresRangingMetric:
    case BoardHealthView::FailuresBearingMetric:
        return true;
    default:
        break;
    }
    return false;
}

} // namespace

BoardHealthView::BoardHealthView(QWidget *parent) : QWidget(parent), m_table(new QTableWidget(MetricCount, 0, this))
{
    setObjectName(QStringLiteral("boardHealthView"));
    m_table->setObjectName(QStringLiteral("boardHealthTable"));
    for (int metric = 0; metric < MetricCount; ++metric)
        m_table->setVerticalHeaderItem(metric, new QTableWidgetItem(metricName(metric)));
    m_table->setEditTriggers(QAbstractItemView::NoEditTriggers);
    m_table->setSelectionMode(QAbstractItemView::NoSelection);
    m_table->verticalHeader()->setDefaultSectionSize(m_table->fontMetrics().height() + 4);
    m_table->horizontalHeader()->setDefaultSectionSize(
        m_table->fontMetrics().horizontalAdvance(QStringLiteral("simulated board 3__")));
    m_table->horizontalHeader()->setStretchLastSection(true);
    auto *layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(m_table);
}

int BoardHealthView::columnOf(int slot)
{
    const auto found = m_columns.find(slot);
    if (found != m_columns.end())
        return found->second;
    // Columns in the order the boards came, so the first stays on the left.
    m_columns[slot] = -1;
    int column = 0;
    for (auto &[s, c] : m_columns)
        c = column++;
    const int at = m_columns[slot];
    m_table->insertColumn(at);
    m_table->setHorizontalHeaderItem(at, new QTableWidgetItem); // named by refresh()
    for (int metric = 0; metric < MetricCount; ++metric) {
        auto *item = new QTableWidgetItem;
        item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
        m_table->setItem(metric, at, item);
    }
    return at;
}

void BoardHealthView::refresh(const StationSnapshot &snapshot)
{
    for (const BoardView &board : snapshot.boards) {
        const int column = columnOf(board.slot);
        const proto::LinkCounters &c = board.counters;

        RateState &rate = m_rates[board.slot];
        if (rate.sinceUs == 0 || c.bytes < rate.bytes || c.frames < rate.frames) {
            rate = RateState{snapshot.takenHostUs, c.bytes, c.frames, 0.0, 0.0, false};
        } else if (snapshot.takenHostUs - rate.sinceUs >= kRateIntervalUs) {
            const double seconds = static_cast<double>(snapshot.takenHostUs - rate.sinceUs) / 1e6;
            rate.bytesPerSecond = static_cast<double>(c.bytes - rate.bytes) / seconds;
            rate.framesPerSecond = static_cast<double>(c.frames - rate.frames) / seconds;
            rate.sinceUs = snapshot.takenHostUs;
            rate.bytes = c.bytes;
            rate.frames = c.frames;
            rate.valid = true;
        }

        const auto set = [&](int metric, const QString &text) {
            QTableWidgetItem *item = m_table->item(metric, column);
            if (item->text() != text)
                item->setText(text);
            if (isTrouble(metric))
                item->setForeground(text != QLatin1String("0") && text != QLatin1String("\u2014")
                                        ? QBrush(QColor(200, 90, 0))
                                        : QBrush());
        };
        const QString none = QStringLiteral("\u2014");
        const auto count = [](std::uint64_t n) { return QString::number(n); };

        // Narrow: the port names a board that has not said its id yet.
        if (QTableWidgetItem *header = m_table->horizontalHeaderItem(column);
            header->text() != (board.info ? boardTitle(board) : board.link)) {
            header->setText(board.info ? boardTitle(board) : board.link);
            header->setToolTip(boardTitle(board));
        }
        set(StateMetric, boardStateName(board.state));
        m_table->item(StateMetric, column)->setForeground(stateColour(board.state));
        set(LinkMetric, board.link);
        set(BoardIdMetric, board.info ? QString::number(board.info->boardId) : none);
        set(SerialMetric,
            board.info && !board.info->usbSerial.empty() ? QString::fromStdString(board.info->usbSerial) : none);
        set(FirmwareMetric, board.info ? QString::fromStdString(firmwareText(*board.info)) : none);
        const std::optional<proto::Health> &h = board.health;
        set(UptimeMetric, h ? count(h->uptimeS) : none);
        set(RppAttemptsMetric, h ? count(h->rppAttempts) : none);
        set(FailuresInitMetric, h ? count(h->failuresInit) : none);
        set(FailuresDataMetric, h ? count(h->failuresData) : none);
        set(FailuresRangingMetric, h ? count(h->failuresRanging) : none);
        set(FailuresBearingMetric, h ? count(h->failuresBearing) : none);
        set(CsmaBackoffsMetric, h ? count(h->csmaBackoffs) : none);
        set(QueueDepthMetric, h ? count(h->queueDepth) : none);
        set(BytesPerSecondMetric, rate.valid ? QString::number(rate.bytesPerSecond, 'f', 0) : none);
        set(FramesPerSecondMetric, rate.valid ? QString::number(rate.framesPerSecond, 'f', 1) : none);
        set(CrcErrorsMetric, count(c.crcErrors));
        set(ResyncsMetric, count(c.resyncs));
        set(SeqGapsMetric, count(c.seqGaps));
        set(UnknownTypesMetric, count(c.unknownTypes));
        set(MalformedMetric, count(c.malformed));
        set(RebootsMetric, count(c.reboots));
        set(ReconnectsMetric, QString::number(board.reconnects));
        set(LastErrorMetric, board.lastError.isEmpty() ? none : board.lastError);
        m_table->item(LastErrorMetric, column)->setToolTip(board.lastError);
    }
}

int BoardHealthView::widthFor(int boards) const
{
    return m_table->verticalHeader()->sizeHint().width() + boards * m_table->horizontalHeader()->defaultSectionSize() +
           2 * m_table->frameWidth() + m_table->style()->pixelMetric(QStyle::PM_ScrollBarExtent, nullptr, m_table);
}

QString BoardHealthView::value(int slot, Metric metric) const
{
    const auto found = m_columns.find(slot);
    if (found == m_columns.end() || metric < 0 || metric >= MetricCount)
        return {};
    return m_table->item(metric, found->second)->text();
}

QVariantMap BoardHealthView::saveSettings() const
{
    return {{QStringLiteral("header"), m_table->verticalHeader()->saveState()}};
}

void BoardHealthView::restoreSettings(const QVariantMap &settings)
{
    const QByteArray header = settings.value(QStringLiteral("header")).toByteArray();
    if (!header.isEmpty())
        m_table->verticalHeader()->restoreState(header);
}

} // namespace reloki
