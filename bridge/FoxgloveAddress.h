#pragma once

#include "Result.h"

#include <QHostAddress>
#include <QString>

namespace reloki {

/// Where the Foxglove server listens: `--foxglove [ADDR:]PORT`.
struct FoxgloveAddress {
    QHostAddress address{QHostAddress::LocalHost};
    quint16 port = 0;

    /// "127.0.0.1:8765", "[::1]:8765": what a client connects to.
    QString text() const;
    /// Empty on loopback; else the warning that anyone on that network can
    /// read the stream.
    QString exposureWarning() const;
};

/// Reads ADDR: an IPv4 or IPv6 address (unbracketed) or "localhost"; the
/// error says what is wrong.
Result<QHostAddress> parseFoxgloveHost(const QString &host);

/// Reads "[ADDR:]PORT" (ADDR an IPv4 address, a bracketed IPv6 one or
/// "localhost"; 127.0.0.1 when left out; PORT from 1 to 65535); the error
/// says what is wrong.
Result<FoxgloveAddress> parseFoxgloveAddress(const QString &text);

} // namespace reloki
