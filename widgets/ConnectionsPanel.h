#pragma once

#include "SerialPortCatalog.h"
#include "StationState.h"

#include <QList>
#include <QVariantMap>
#include <QWidget>

class QLabel;
class QLineEdit;
class QPushButton;
class QTreeWidget;

namespace reloki {

/// The Connections dock: the serial ports present (description, VID:PID,
/// USB serial, /dev/serial/by-id name) with a connect button, a path field
/// (with completion) that opens any port, pseudo-terminals and symlinks
/// included, or moves the selected board to it, and every board the
/// station has, in its colour, with its connection state, board info and
/// link counters. Owns no data: ports come from setPorts(), boards from
/// refresh().
class ConnectionsPanel : public QWidget {
    Q_OBJECT
public:
    /// objectNames: "connectionsPanel", "portList", "connectButton",
    /// "refreshPortsButton", "portPathEdit", "openPathButton", "boardList",
    /// "disconnectButton", "movePortButton".
    explicit ConnectionsPanel(QWidget *parent = nullptr);

    void setPorts(const QList<SerialPortDescription> &ports);
    void refresh(const StationSnapshot &snapshot);

    /// The state column of the board in `slot`, e.g. "connected"; empty
    /// when the panel does not list it.
    QString boardStateText(int slot) const;

    /// The width that shows every column of the port list side by side.
    int portColumnsWidth() const;

    QVariantMap saveSettings() const;
    void restoreSettings(const QVariantMap &settings);

signals:
    void connectRequested(const reloki::SerialPortDescription &port);
    void disconnectRequested(int slot);
    /// The board in `slot` is to reconnect on `port` from now on.
    void moveRequested(int slot, const QString &port);
    void refreshPortsRequested();

private:
    void onConnectClicked();
    void onOpenPathClicked();
    void onDisconnectClicked();
    void onMoveClicked();
    void onPortSelected();
    void updateButtons();
    QLayout *createPathRow();
    void sizePortColumns();

    QTreeWidget *m_ports;
    QTreeWidget *m_boards;
    QPushButton *m_connect;
    QPushButton *m_refreshPorts;
    QPushButton *m_disconnect;
    QPushButton *m_move;
    QLineEdit *m_path;
    QPushButton *m_openPath;
    QLabel *m_portsNote;
    QList<SerialPortDescription> m_portList;
};

} // namespace reloki
