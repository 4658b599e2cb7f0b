#pragma once

#include "Link.h"

#include <QString>

#include <atomic>

class QThread;

namespace reloki {

class SerialWorker;

/// Settings fixed at connect time.
struct SerialLinkSettings {
    QString portName;  ///< "ttyACM0" or a path such as "/dev/ttyACM0" or a symlink
    QString usbSerial; ///< when known: find the board by it if portName is gone
    qint32 baudRate = 921600;
    qint64 maxWriteBacklog = 64 * 1024; ///< bytes queued for the board before writes are refused
};

/// A board on a serial port. The QSerialPort lives in a worker QObject on
/// its own thread; this object stays in its user's thread and talks to the
/// worker through queued calls. A USB unplug (ResourceError) and the far
/// end of a pseudo-terminal closing (a stream of ReadError) both count as
/// the port going away: the port is closed and errorOccurred() is emitted
/// once; reconnecting is the BoardSession's decision.
class SerialLink : public Link {
    Q_OBJECT
public:
    explicit SerialLink(SerialLinkSettings settings, QObject *parent = nullptr);
    ~SerialLink() override;

    void open() override;
    void close() override;
    bool write(const QByteArray &bytes) override;
    QString description() const override;
    void rememberUsbSerial(const QString &usbSerial) override;
    bool movePort(const QString &port) override;

    const SerialLinkSettings &settings() const { return m_settings; }
    qint64 writeBacklog() const { return m_backlog.load(); }

private:
    void onBytesWritten(qint64 bytes);
    void onWorkerFailed(const QString &message);

    SerialLinkSettings m_settings;
    QThread *m_thread = nullptr;
    SerialWorker *m_worker = nullptr;
    std::atomic<qint64> m_backlog{0};
    bool m_backlogReported = false;
};

} // namespace reloki
