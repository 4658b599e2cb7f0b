#include "FoxgloveAddress.h"

namespace reloki {

QString FoxgloveAddress::text() const
{
    const QString host = address.protocol() == QAbstractSocket::IPv6Protocol
                             ? QLatin1Char('[') + address.toString() + QLatin1Char(']')
                             : address.toString();
    return host + QLatin1Char(':') + QString::number(port);
}

QString FoxgloveAddress::exposureWarning() const
{
    if (address.isLoopback())
        return {};
    return QStringLiteral("serving on %1, which is not loopback: anyone on that network can read the stream")
        .arg(address.toString());
}

Result<QHostAddress> parseFoxgloveHost(const QString &host)
{
    if (host.trimmed() == QLatin1String("localhost"))
        return QHostAddress(QHostAddress::LocalHost);
    QHostAddress address;
    if (host.trimmed().isEmpty() || !address.setAddress(host.trimmed()))
        return Error{"\"" + host.toStdString() + "\" is not an IP address"};
    return address;
}

Result<FoxgloveAddress> parseFoxgloveAddress(const QString &text)
{
    FoxgloveAddress parsed;
    QString portText = text;
    if (const qsizetype colon = text.lastIndexOf(QLatin1Char(':')); colon >= 0) {
        QString host = text.left(colon);
        portText = text.mid(colon + 1);
        if (host.startsWith(QLatin1Char('[')) && host.endsWith(QLatin1Char(']')))
            host = host.mid(1, host.size() - 2);
        Result<QHostAddress> address = parseFoxgloveHost(host);
        if (!address)
            return Error{address.error() + " (give ADDR:PORT with a numeric address, e.g. 0.0.0.0:8765)"};
        parsed.address = *address;
    }
    bool number = false;
    const uint port = portText.toUInt(&number);
    if (!number || port == 0 || port > 65535)
        return Error{"\"" + portText.toStdString() + "\" is not a port from 1 to 65535"};
    parsed.port = static_cast<quint16>(port);
    return parsed;
}

} // namespace reloki
