#include "ConnectionsPanel.h"

#include "BoardInfo.h"
#include "StationColours.h"

#include <QCompleter>
#include <QFileInfo>
#include <QFileSystemModel>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPainter>
#include <QPixmap>
#include <QPushButton>
#include <QStyle>
#include <QTreeWidget>
#include <QVBoxLayout>

#include <algorithm>
#include <utility>

namespace reloki {

namespace {

enum PortColumn { PortName, PortDescription, PortVidPid, PortSerial, PortManufacturer, PortStable, PortColumnCount };
enum BoardColumn {
    BoardSlot,
    BoardStateColumn,
    BoardId,
    BoardLink,
    BoardFirmware,
    BoardSerial,
    BoardArray,
    BoardFrames,
    BoardErrors,
    BoardReconnects,
    BoardLastError,
    BoardColumnCount
};

QIcon swatch(const QColor &colour)
{
    QPixmap pixmap(12, 12);
    pixmap.fill(Qt::transparent);
    QPainter painter(&pixmap);
    painter.setRenderHint(QPainter::Antialiasing);
    painter.setPen(colour.darker(140));
    painter.setBrush(colour);
    painter.drawEllipse(QRectF(0.5, 0.5, 11.0, 11.0));
    return QIcon(pixmap);
}

QString arrayText(const proto::BoardInfo &info)
{
    QString kind;
    switch (info.arrayKind) {
    case proto::ArrayKindCode::Rta:
        kind = QStringLiteral("RTA");
        break;
    case proto::ArrayKindCode::Orthogonal:
        kind = QStringLiteral("orthogonal");
        break;
    case proto::ArrayKindCode::Custom:
        kind = QStringLiteral("custom");
        break;
    }
    return ConnectionsPanel::tr("%1, ch %2").arg(kind).arg(info.channel);
}

} // namespace

ConnectionsPanel::ConnectionsPanel(QWidget *parent)
    : QWidget(parent), m_ports(new QTreeWidget(this)), m_boards(new QTreeWidget(this)),
      m_connect(new QPushButton(tr("&Connect"), this)), m_refreshPorts(new QPushButton(tr("Refresh"), this)),
      m_disconnect(new QPushButton(tr("&Disconnect"), this)), m_move(new QPushButton(tr("&Move to port"), this)),
      m_path(new QLineEdit(this)), m_openPath(new QPushButton(tr("&Open"), this)), m_portsNote(new QLabel(this))
{
    setObjectName(QStringLiteral("connectionsPanel"));
    m_ports->setObjectName(QStringLiteral("portList"));
    m_boards->setObjectName(QStringLiteral("boardList"));
    m_connect->setObjectName(QStringLiteral("connectButton"));
    m_refreshPorts->setObjectName(QStringLiteral("refreshPortsButton"));
    m_disconnect->setObjectName(QStringLiteral("disconnectButton"));
    m_move->setObjectName(QStringLiteral("movePortButton"));
    m_move->setToolTip(tr("Reconnect the selected board on the port typed above, e.g. after it came back under "
                          "another name"));
    m_portsNote->setObjectName(QStringLiteral("portsNote"));

    m_ports->setRootIsDecorated(false);
    m_ports->setUniformRowHeights(true);
    m_ports->setHeaderLabels(
        {tr("Port"), tr("Description"), tr("VID:PID"), tr("Serial"), tr("Manufacturer"), tr("Stable name (by-id)")});
    m_ports->setToolTip(tr("Serial ports present now; boards are recognised by their USB serial number"));
    sizePortColumns();
    m_boards->setRootIsDecorated(false);
    m_boards->setUniformRowHeights(true);
    m_boards->setHeaderLabels({QString(), tr("State"), tr("Board"), tr("Link"), tr("Firmware"), tr("USB serial"),
                               tr("Array"), tr("Frames"), tr("Errors"), tr("Reconnects"), tr("Last error")});
    m_boards->header()->setStretchLastSection(true);
    m_portsNote->setWordWrap(true);
    m_portsNote->setForegroundRole(QPalette::PlaceholderText);

    // Each list's buttons beside its title, so that the whole panel (ports,
    // path field, boards) fits a laptop's dock without scrolling; the board
    // list shows three boards, header included.
    auto *portsRow = new QHBoxLayout;
    portsRow->addWidget(new QLabel(tr("<b>Serial ports</b>"), this));
    portsRow->addStretch(1);
    portsRow->addWidget(m_connect);
    portsRow->addWidget(m_refreshPorts);
    auto *boardsRow = new QHBoxLayout;
    boardsRow->addWidget(new QLabel(tr("<b>Boards</b>"), this));
    boardsRow->addStretch(1);
    boardsRow->addWidget(m_disconnect);
    boardsRow->addWidget(m_move);
    const int rowHeight = std::max(fontMetrics().height(), 12) + 4;
    m_ports->setMinimumHeight(m_ports->header()->sizeHint().height() + 2 * rowHeight + 2 * m_ports->frameWidth());
    m_boards->setMinimumHeight(m_boards->header()->sizeHint().height() + 3 * rowHeight + 2 * m_boards->frameWidth() +
                               style()->pixelMetric(QStyle::PM_ScrollBarExtent));

    auto *layout = new QVBoxLayout(this);
    layout->setContentsMargins(4, 4, 4, 4);
    layout->addLayout(portsRow);
    layout->addWidget(m_ports, 2);
    layout->addWidget(m_portsNote);
    layout->addLayout(createPathRow());
    layout->addLayout(boardsRow);
    layout->addWidget(m_boards, 3);

    connect(m_connect, &QPushButton::clicked, this, &ConnectionsPanel::onConnectClicked);
    connect(m_refreshPorts, &QPushButton::clicked, this, &ConnectionsPanel::refreshPortsRequested);
    connect(m_disconnect, &QPushButton::clicked, this, &ConnectionsPanel::onDisconnectClicked);
    connect(m_move, &QPushButton::clicked, this, &ConnectionsPanel::onMoveClicked);
    connect(m_ports, &QTreeWidget::itemSelectionChanged, this, &ConnectionsPanel::updateButtons);
    // A click, not a selection: the list is rebuilt every 2 s and must not
    // overwrite what the user types.
    connect(m_ports, &QTreeWidget::itemClicked, this, &ConnectionsPanel::onPortSelected);
    connect(m_boards, &QTreeWidget::itemSelectionChanged, this, &ConnectionsPanel::updateButtons);
    connect(m_ports, &QTreeWidget::itemDoubleClicked, this, &ConnectionsPanel::onConnectClicked);
    setPorts({});
}

QLayout *ConnectionsPanel::createPathRow()
{
    m_path->setObjectName(QStringLiteral("portPathEdit"));
    m_openPath->setObjectName(QStringLiteral("openPathButton"));
    m_path->setPlaceholderText(tr("Any port: /dev/pts/3, /tmp/reloki3, /dev/serial/by-id/…"));
    m_path->setToolTip(tr("A port the list does not show (a pseudo-terminal, a socat relay, a udev symlink): "
                          "type its path, Tab completes"));
    m_path->setClearButtonEnabled(true);
    // Completes from the file system: /dev holds devices, which only the
    // System filter lists.
    auto *files = new QFileSystemModel(this);
    files->setFilter(QDir::AllEntries | QDir::System | QDir::NoDotAndDotDot);
    files->setRootPath(QStringLiteral("/"));
    auto *completer = new QCompleter(files, this);
    completer->setObjectName(QStringLiteral("portPathCompleter"));
    m_path->setCompleter(completer);
    m_openPath->setToolTip(tr("Add the typed port as a board"));
    connect(m_path, &QLineEdit::textChanged, this, &ConnectionsPanel::updateButtons);
    connect(m_path, &QLineEdit::returnPressed, this, &ConnectionsPanel::onOpenPathClicked);
    connect(m_openPath, &QPushButton::clicked, this, &ConnectionsPanel::onOpenPathClicked);
    auto *row = new QHBoxLayout;
    row->addWidget(m_path, 1);
    row->addWidget(m_openPath);
    return row;
}

void ConnectionsPanel::sizePortColumns()
{
    // Each column as wide as its title or a usual entry, the by-id name
    // taking what is left: the whole list side by side where the dock has
    // the room, the long names elided with their whole text a hover away.
    QHeaderView *header = m_ports->header();
    const QFontMetrics metrics = m_ports->fontMetrics();
    const int margins = 2 * (style()->pixelMetric(QStyle::PM_FocusFrameHMargin, nullptr, m_ports) + 1) +
                        2 * style()->pixelMetric(QStyle::PM_HeaderMargin, nullptr, header);
    const std::pair<PortColumn, QString> usual[] = {{PortName, QStringLiteral("/dev/ttyACM10")},
                                                    {PortVidPid, QStringLiteral("ffff:ffff")}};
    for (int column = 0; column < PortColumnCount; ++column) {
        int width = header->sectionSizeHint(column);
        for (const auto &[usualColumn, text] : usual)
            if (usualColumn == column)
                width = std::max(width, metrics.horizontalAdvance(text) + margins);
        header->resizeSection(column, width);
    }
    header->setStretchLastSection(true);
}

int ConnectionsPanel::portColumnsWidth() const
{
    const QHeaderView *header = m_ports->header();
    int width = 2 * m_ports->frameWidth();
    for (int column = 0; column < PortColumnCount - 1; ++column)
        width += header->sectionSize(column);
    return width + header->sectionSizeHint(PortColumnCount - 1);
}

void ConnectionsPanel::setPorts(const QList<SerialPortDescription> &ports)
{
    const QString selected = m_ports->currentItem() ? m_ports->currentItem()->text(PortName) : QString();
    m_portList = ports;
    m_ports->clear();
    for (const SerialPortDescription &port : ports) {
        auto *item = new QTreeWidgetItem(m_ports);
        item->setText(PortName, port.systemPath.isEmpty() ? port.portName : port.systemPath);
        item->setText(PortDescription, port.description);
        item->setToolTip(PortDescription, port.description);
        item->setText(PortVidPid, port.vidPid());
        item->setText(PortSerial, port.serialNumber);
        item->setText(PortManufacturer, port.manufacturer);
        item->setText(PortStable, QFileInfo(port.stablePath).fileName());
        item->setToolTip(PortStable, port.stablePath);
        if (item->text(PortName) == selected)
            m_ports->setCurrentItem(item);
    }
    m_portsNote->setText(ports.isEmpty() ? tr("No serial ports found. Plug a board in; the list refreshes itself.")
                                         : QString());
    m_portsNote->setVisible(ports.isEmpty());
    updateButtons();
}

void ConnectionsPanel::refresh(const StationSnapshot &snapshot)
{
    const int selectedSlot =
        m_boards->currentItem() ? m_boards->currentItem()->data(BoardSlot, Qt::UserRole).toInt() : -1;
    // A connection that handed its board back to the board's own slot is
    // not a board of its own.
    std::vector<const BoardView *> shown;
    for (const BoardView &board : snapshot.boards)
        if (board.handedToSlot < 0)
            shown.push_back(&board);
    // Rows are kept and rewritten, so a selection and scroll survive.
    while (m_boards->topLevelItemCount() > int(shown.size()))
        delete m_boards->takeTopLevelItem(m_boards->topLevelItemCount() - 1);
    for (std::size_t i = 0; i < shown.size(); ++i) {
        const BoardView &board = *shown[i];
        QTreeWidgetItem *item = m_boards->topLevelItem(int(i));
        if (!item)
            item = new QTreeWidgetItem(m_boards);
        const auto set = [item](int column, const QString &text) {
            if (item->text(column) != text)
                item->setText(column, text);
        };
        if (item->data(BoardSlot, Qt::UserRole).toInt() != board.slot || item->icon(BoardSlot).isNull()) {
            item->setData(BoardSlot, Qt::UserRole, board.slot);
            item->setIcon(BoardSlot, swatch(StationColours::board(board.slot)));
        }
        set(BoardStateColumn, boardStateName(board.state));
        item->setForeground(BoardStateColumn, StationColours::boardState(board.state));
        set(BoardLink, board.link);
        item->setToolTip(BoardLink, board.link);
        if (board.info) {
            const proto::BoardInfo &info = *board.info;
            set(BoardId, QString::number(info.boardId));
            set(BoardFirmware, tr("%1 (protocol %2)")
                                   .arg(QString::fromStdString(firmwareText(info)),
                                        QString::fromStdString(proto::protocolVersionText(info.protocolVersion))));
            set(BoardSerial, QString::fromStdString(info.usbSerial));
            set(BoardArray, arrayText(info));
        } else {
            for (int column : {int(BoardId), int(BoardFirmware), int(BoardSerial), int(BoardArray)})
                set(column, tr("—"));
        }
        const proto::LinkCounters &c = board.counters;
        set(BoardFrames, QString::number(c.frames));
        const std::uint64_t errors = c.crcErrors + c.malformed + c.oversizeFrames;
        set(BoardErrors, QString::number(errors));
        item->setToolTip(BoardErrors, tr("CRC %1, malformed %2, oversize %3, resyncs %4, sequence gaps %5, unknown "
                                         "types %6, reboots %7")
                                          .arg(c.crcErrors)
                                          .arg(c.malformed)
                                          .arg(c.oversizeFrames)
                                          .arg(c.resyncs)
                                          .arg(c.seqGaps)
                                          .arg(c.unknownTypes)
                                          .arg(c.reboots));
        set(BoardReconnects, QString::number(board.reconnects));
        set(BoardLastError, board.lastError);
        item->setToolTip(BoardLastError, board.lastError);
        if (board.slot == selectedSlot && m_boards->currentItem() != item)
            m_boards->setCurrentItem(item);
    }
    updateButtons();
}

QString ConnectionsPanel::boardStateText(int slot) const
{
    for (int i = 0; i < m_boards->topLevelItemCount(); ++i) {
        const QTreeWidgetItem *item = m_boards->topLevelItem(i);
        if (item->data(BoardSlot, Qt::UserRole).toInt() == slot)
            return item->text(BoardStateColumn);
    }
    return {};
}

QVariantMap ConnectionsPanel::saveSettings() const
{
    return {{QStringLiteral("portsHeader"), m_ports->header()->saveState()},
            {QStringLiteral("boardsHeader"), m_boards->header()->saveState()}};
}

void ConnectionsPanel::restoreSettings(const QVariantMap &settings)
{
    m_ports->header()->restoreState(settings.value(QStringLiteral("portsHeader")).toByteArray());
    m_boards->header()->restoreState(settings.value(QStringLiteral("boardsHeader")).toByteArray());
}

void ConnectionsPanel::onConnectClicked()
{
    QTreeWidgetItem *item = m_ports->currentItem();
    if (!item)
        return;
    const int row = m_ports->indexOfTopLevelItem(item);
    if (row >= 0 && row < m_portList.size())
        emit connectRequested(m_portList.at(row));
}

void ConnectionsPanel::onOpenPathClicked()
{
    const QString path = m_path->text().trimmed();
    if (path.isEmpty())
        return;
    SerialPortDescription port;
    port.portName = path;
    port.systemPath = path;
    // A listed port keeps its USB serial, so a replug finds it again.
    for (const SerialPortDescription &listed : std::as_const(m_portList))
        if (listed.systemPath == path || listed.stablePath == path)
            port.serialNumber = listed.serialNumber;
    emit connectRequested(port);
}

void ConnectionsPanel::onMoveClicked()
{
    const QTreeWidgetItem *item = m_boards->currentItem();
    const QString path = m_path->text().trimmed();
    if (item && !path.isEmpty())
        emit moveRequested(item->data(BoardSlot, Qt::UserRole).toInt(), path);
}

void ConnectionsPanel::onPortSelected()
{
    // The selected port goes in the path field, so Move to port can use it;
    // its by-id name where it has one, which survives a replug.
    if (QTreeWidgetItem *item = m_ports->currentItem()) {
        const int row = m_ports->indexOfTopLevelItem(item);
        if (row >= 0 && row < m_portList.size()) {
            const SerialPortDescription &port = m_portList.at(row);
            m_path->setText(!port.stablePath.isEmpty() ? port.stablePath
                                                       : (port.systemPath.isEmpty() ? port.portName : port.systemPath));
        }
    }
    updateButtons();
}

void ConnectionsPanel::onDisconnectClicked()
{
    const QTreeWidgetItem *item = m_boards->currentItem();
    if (item && item->text(BoardStateColumn) != boardStateName(BoardState::Closed))
        emit disconnectRequested(item->data(BoardSlot, Qt::UserRole).toInt());
}

void ConnectionsPanel::updateButtons()
{
    m_connect->setEnabled(m_ports->currentItem() != nullptr);
    const QTreeWidgetItem *board = m_boards->currentItem();
    m_disconnect->setEnabled(board && board->text(BoardStateColumn) != boardStateName(BoardState::Closed));
    const bool havePath = !m_path->text().trimmed().isEmpty();
    m_openPath->setEnabled(havePath);
    m_move->setEnabled(board && havePath);
}

} // namespace reloki
