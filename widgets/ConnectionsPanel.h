#pragma once

#include "SerialPortCatalog.h"
#include "StationState.h"

#include <QList>
#include <QVariantMap>
#include <QWidget>

class QLabel;
class QPushButton;
class QTreeWidget;

namespace reloki {

/// The Connections dock: the serial ports present (description, VID:PID,
/// USB serial) with a connect button, and every board the station has,
/// in its colour, with its connection state, board info and link counters.
/// Owns no data: ports come from setPorts(), boards from refresh().
class ConnectionsPanel : public QWidget {
    Q_OBJECT
public:
    /// objectNames: "connectionsPanel", "portList", "connectButton",
    /// "refreshPortsButton", "boardList", "disconnectButton".
    explicit ConnectionsPanel(QWidget *parent = nullptr);

    void setPorts(const QList<SerialPortDescription> &ports);
    void refresh(const StationSnapshot &snapshot);

    /// The state column of the board in `slot`, e.g. "connected"; empty
    /// when the panel does not list it.
    QString boardStateText(int slot) const;

    QVariantMap saveSettings() const;
    void restoreSettings(const QVariantMap &settings);

signals:
    void connectRequested(const reloki::SerialPortDescription &port);
    void disconnectRequested(int slot);
    void refreshPortsRequested();

private:
    void onConnectClicked();
    void onDisconnectClicked();
    void updateButtons();

    QTreeWidget *m_ports;
    QTreeWidget *m_boards;
    QPushButton *m_connect;
    QPushButton *m_refreshPorts;
    QPushButton *m_disconnect;
    QLabel *m_portsNote;
    QList<SerialPortDescription> m_portList;
};

} // namespace reloki
