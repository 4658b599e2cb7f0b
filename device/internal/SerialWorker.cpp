#include "SerialWorker.h"

#include "HostClock.h"
#include "SerialPortCatalog.h"
#include "SerialPortLock.h"

#include <QFileInfo>

namespace reloki {

namespace {

// Where the board is now: the configured port while it exists, else the
// port whose USB serial number is the board's (a replug under a new name).
// A symlink (udev rule, a simulator's --link) is followed at every open, so
// re-pointing it is picked up.
QString resolvePort(const SerialLinkSettings &settings)
{
    const QFileInfo info(settings.portName);
    if (info.isSymLink() && info.exists())
        return info.symLinkTarget();
    const bool isPath = settings.portName.contains(QLatin1Char('/'));
    if ((isPath && info.exists()) || settings.usbSerial.isEmpty())
        return settings.portName;
    const QList<SerialPortDescription> ports = availableSerialPorts();
    for (const SerialPortDescription &port : ports) {
        if (port.serialNumber == settings.usbSerial)
            return port.systemPath;
    }
    return settings.portName;
}

} // namespace

SerialWorker::~SerialWorker() { closePort(); }

void SerialWorker::openPort(const SerialLinkSettings &settings)
{
    closePort();
    m_failedThisCycle = false;
    m_port = new QSerialPort(this);
    m_portPath = settings.portName;
    m_systemPath = resolvePort(settings);
    m_port->setPortName(m_systemPath);
    m_port->setBaudRate(settings.baudRate);
    m_port->setDataBits(QSerialPort::Data8);
    m_port->setParity(QSerialPort::NoParity);
    m_port->setStopBits(QSerialPort::OneStop);
    m_port->setFlowControl(QSerialPort::NoFlowControl);
    connect(m_port, &QSerialPort::readyRead, this, &SerialWorker::onReadyRead);
    connect(m_port, &QSerialPort::errorOccurred, this, &SerialWorker::onError);
    connect(m_port, &QSerialPort::bytesWritten, this, &SerialWorker::bytesWritten);
    if (!m_port->open(QIODevice::ReadWrite)) {
        // open() may already have reported through onError(), which drops the port.
        if (m_port)
            lose(QStringLiteral("cannot open %1: %2").arg(settings.portName, errorText()));
        return;
    }
    emit opened();
}

void SerialWorker::closePort()
{
    if (!m_port)
        return;
    m_port->disconnect(this);
    if (m_port->isOpen())
        m_port->close();
    m_port->deleteLater();
    m_port = nullptr;
    emit closed();
}

void SerialWorker::writeBytes(const QByteArray &bytes)
{
    if (!m_port || !m_port->isOpen()) {
        emit bytesWritten(bytes.size()); // nothing will drain them: release the backlog
        return;
    }
    if (m_port->write(bytes) < 0)
        lose(QStringLiteral("write to %1 failed: %2").arg(m_portPath, m_port->errorString()));
}

void SerialWorker::onReadyRead()
{
    if (!m_port)
        return;
    const QByteArray bytes = m_port->readAll();
    if (!bytes.isEmpty())
        emit bytesRead(bytes, hostTimeUs());
}

void SerialWorker::onError(QSerialPort::SerialPortError error)
{
    switch (error) {
    case QSerialPort::NoError:
    case QSerialPort::TimeoutError:
        return;
    case QSerialPort::ResourceError: // USB unplug
    case QSerialPort::ReadError:     // far end of a pseudo-terminal closed (repeats endlessly in Qt 6.4)
    case QSerialPort::WriteError:
    case QSerialPort::DeviceNotFoundError:
    case QSerialPort::PermissionError:
    case QSerialPort::OpenError:
    case QSerialPort::NotOpenError:
    case QSerialPort::UnsupportedOperationError:
    case QSerialPort::UnknownError:
        break;
    }
    if (m_port)
        lose(QStringLiteral("%1: %2").arg(m_portPath, errorText()));
}

QString SerialWorker::errorText() const
{
    QString text = m_port->errorString();
    // A port that cannot be locked: say who the lock file names, so the
    // user knows which program to close or which file to remove.
    if (m_port->error() == QSerialPort::PermissionError) {
        if (const std::optional<SerialPortLock> lock = serialPortLock(m_systemPath))
            text += QStringLiteral(": ") + lock->describe();
    }
    return text;
}

void SerialWorker::lose(const QString &message)
{
    const bool first = !m_failedThisCycle;
    m_failedThisCycle = true;
    if (m_port) {
        m_port->disconnect(this);
        if (m_port->isOpen())
            m_port->close();
        m_port->deleteLater();
        m_port = nullptr;
    }
    if (first)
        emit failed(message);
}

} // namespace reloki
