#pragma once

#include "Frame.h"
#include "Link.h"

#include <QByteArray>
#include <QList>

namespace reloki::test {

/// A Link the test drives by hand: it records what the host writes and
/// lets the test deliver board bytes, open results and port loss.
class FakeLink : public Link {
    Q_OBJECT
public:
    using Link::Link;

    void open() override
    {
        ++opens;
        if (failOpens > 0) {
            --failOpens;
            emit errorOccurred(QStringLiteral("fake: cannot open"));
            return;
        }
        isOpen = true;
        emit opened();
    }
    void close() override
    {
        isOpen = false;
        ++closes;
    }
    bool write(const QByteArray &bytes) override
    {
        if (refuseWrites)
            return false;
        written.append(bytes);
        return true;
    }
    QString description() const override { return QStringLiteral("fake"); }
    void rememberUsbSerial(const QString &serial) override { rememberedSerial = serial; }

    void deliver(const proto::Message &message, std::uint16_t seq, std::uint64_t timeUs)
    {
        const auto frame = proto::encodeFrame(message, seq, timeUs);
        emit bytesReceived(
            QByteArray(reinterpret_cast<const char *>(frame.data()), static_cast<qsizetype>(frame.size())), 42);
    }
    void unplug()
    {
        isOpen = false;
        emit errorOccurred(QStringLiteral("fake: port went away"));
    }

    int opens = 0;
    int closes = 0;
    int failOpens = 0;
    bool isOpen = false;
    bool refuseWrites = false;
    QList<QByteArray> written;
    QString rememberedSerial;
};

/// The board_info a board of this protocol version (board 3, "RLK-3")
/// answers the handshake with.
inline proto::BoardInfo fakeBoardInfo(std::uint16_t version = proto::kProtocolVersion)
{
    proto::BoardInfo info;
    info.boardId = 3;
    info.usbSerial = "RLK-3";
    info.protocolVersion = version;
    return info;
}

} // namespace reloki::test
