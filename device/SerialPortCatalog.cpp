#include "SerialPortCatalog.h"

#include <QDir>
#include <QFileInfo>
#include <QSerialPortInfo>

#include <algorithm>

namespace reloki {

QString SerialPortDescription::vidPid() const
{
    if (!hasUsbIds)
        return {};
    return QStringLiteral("%1:%2").arg(vendorId, 4, 16, QLatin1Char('0')).arg(productId, 4, 16, QLatin1Char('0'));
}

QHash<QString, QString> serialLinksByDevice(const QString &directory)
{
    QHash<QString, QString> links;
    const QFileInfoList entries =
        QDir(directory).entryInfoList(QDir::System | QDir::Files | QDir::NoDotAndDotDot, QDir::Name);
    for (const QFileInfo &entry : entries) {
        const QString device = entry.canonicalFilePath();
        if (entry.isSymLink() && !device.isEmpty() && !links.contains(device))
            links.insert(device, entry.absoluteFilePath());
    }
    return links;
}

QList<SerialPortDescription> availableSerialPorts()
{
    const QHash<QString, QString> stable = serialLinksByDevice();
    QList<SerialPortDescription> ports;
    const QList<QSerialPortInfo> infos = QSerialPortInfo::availablePorts();
    for (const QSerialPortInfo &info : infos) {
        SerialPortDescription port;
        port.portName = info.portName();
        port.systemPath = info.systemLocation();
        port.description = info.description();
        port.manufacturer = info.manufacturer();
        port.serialNumber = info.serialNumber();
        port.hasUsbIds = info.hasVendorIdentifier() && info.hasProductIdentifier();
        port.vendorId = info.vendorIdentifier();
        port.productId = info.productIdentifier();
        port.stablePath = stable.value(QFileInfo(port.systemPath).canonicalFilePath());
        ports.append(port);
    }
    std::sort(ports.begin(), ports.end(),
              [](const SerialPortDescription &a, const SerialPortDescription &b) { return a.portName < b.portName; });
    return ports;
}

} // namespace reloki
