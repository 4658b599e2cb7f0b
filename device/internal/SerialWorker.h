#pragma once

#include "SerialLink.h"

#include <QByteArray>
#include <QObject>
#include <QSerialPort>

namespace reloki {

/// The thread-side half of SerialLink: owns the QSerialPort. Internal to
/// device/.
class SerialWorker : public QObject {
    Q_OBJECT
public:
    using QObject::QObject;
    ~SerialWorker() override;

    void openPort(const SerialLinkSettings &settings);
    void closePort();
    void writeBytes(const QByteArray &bytes);

signals:
    void opened();
    void bytesRead(const QByteArray &bytes, qint64 hostTimeUs);
    void bytesWritten(qint64 bytes);
    void failed(const QString &message);
    void closed();

private:
    void onReadyRead();
    void onError(QSerialPort::SerialPortError error);
    void lose(const QString &message);
    /// The port's error, and for a lock that failed who holds it.
    QString errorText() const;

    QSerialPort *m_port = nullptr;
    QString m_portPath;   ///< as the user named it, for messages
    QString m_systemPath; ///< the device it resolved to when opened
    bool m_failedThisCycle = false;
};

} // namespace reloki
