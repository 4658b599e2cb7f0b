#pragma once

#include <QDialog>
#include <QString>

#include <functional>

class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;

namespace reloki {

/// View > Serve to Foxglove…: the boards served live to Foxglove (or
/// Lichtblick) over the Foxglove WebSocket protocol. The address and port
/// to serve on, the warning for an address other than loopback, Start and
/// Stop, and while serving the clients connected and the messages dropped
/// for slow clients. It asks; the window's composition starts and stops
/// the server (in the pipeline's thread) and tells it the outcome.
class FoxgloveDialog : public QDialog {
    Q_OBJECT
public:
    static constexpr int kDefaultPort = 8765;

    /// Says what is wrong with an address as typed ("" when it can be
    /// served), or its exposure warning; `problem` tells which.
    struct AddressCheck {
        QString text;
        bool problem = false;
    };
    using CheckAddress = std::function<AddressCheck(const QString &address)>;

    /// objectNames: "foxgloveDialog", "foxgloveAddress", "foxglovePort",
    /// "foxgloveWarning", "foxgloveStart", "foxgloveStop", "foxgloveState",
    /// "foxgloveClients", "foxgloveDropped".
    explicit FoxgloveDialog(CheckAddress check, QWidget *parent = nullptr);

    QString address() const;
    int port() const;
    /// Sets the fields (the address the station was started with).
    void setAddress(const QString &address, int port);

    /// The status bar's words while serving: "Serving Foxglove on
    /// ws://127.0.0.1:8765 · 1 client".
    static QString statusText(const QString &url, int clients);

public slots:
    void onStarted(const QString &url, const QString &warning);
    void onFailed(const QString &error);
    void onStopped();
    void onCounts(int clients, quint64 dropped);

signals:
    /// Start pressed on an address that can be served.
    void startRequested(const QString &address, int port);
    void stopRequested();
    /// What the status bar shows: statusText() while serving, else empty.
    void statusChanged(const QString &text);

private:
    void checkAddress();
    void setServing(bool serving);
    void showCounts();

    CheckAddress m_check;
    QLineEdit *m_address = nullptr;
    QSpinBox *m_port = nullptr;
    QLabel *m_warning = nullptr;
    QPushButton *m_start = nullptr;
    QPushButton *m_stop = nullptr;
    QLabel *m_state = nullptr;
    QLabel *m_clientsLabel = nullptr;
    QLabel *m_droppedLabel = nullptr;
    QString m_url;
    int m_clients = 0;
    quint64 m_dropped = 0;
    bool m_serving = false;
};

} // namespace reloki
