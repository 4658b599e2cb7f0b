#pragma once

#include <QHash>
#include <QList>
#include <QString>

namespace reloki {

/// One serial port as the connection picker shows it.
struct SerialPortDescription {
    QString portName;    ///< e.g. ttyACM0
    QString systemPath;  ///< e.g. /dev/ttyACM0
    QString description; ///< the USB product string, when the system knows it
    QString manufacturer;
    QString serialNumber; ///< the USB serial number: how a board is recognised after a replug
    quint16 vendorId = 0;
    quint16 productId = 0;
    bool hasUsbIds = false;
    /// The udev link naming this device by vendor, product and serial
    /// (/dev/serial/by-id/usb-…), which survives a replug: empty where the
    /// system has none.
    QString stablePath;

    /// "1234:abcd", or empty when the port is not a USB device.
    QString vidPid() const;
};

/// The serial ports present now, sorted by port name, with their
/// /dev/serial/by-id names.
QList<SerialPortDescription> availableSerialPorts();

/// The symbolic links in `directory` by the device each resolves to
/// (canonical path -> link path); empty when the folder does not exist.
QHash<QString, QString> serialLinksByDevice(const QString &directory = QStringLiteral("/dev/serial/by-id"));

} // namespace reloki
