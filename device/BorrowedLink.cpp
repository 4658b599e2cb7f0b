#include "BorrowedLink.h"

#include <QTimer>

namespace reloki {

BorrowedLink::BorrowedLink(Link &owner, QObject *parent)
    : Link(parent), m_owner(owner), m_description(owner.description())
{
    // Direct when both live in one thread, queued across threads.
    connect(&owner, &Link::bytesReceived, this, [this](const QByteArray &bytes, qint64 hostTimeUs) {
        if (m_open && !m_failed)
            emit bytesReceived(bytes, hostTimeUs);
    });
    connect(&owner, &Link::errorOccurred, this, [this](const QString &message) {
        if (m_open && !m_failed)
            fail(message);
    });
}

void BorrowedLink::open()
{
    QTimer::singleShot(0, this, [this] {
        if (m_failed) {
            emit errorOccurred(tr("the port is gone"));
            return;
        }
        m_open = true;
        emit opened();
    });
}

void BorrowedLink::close()
{
    if (!m_open)
        return;
    m_open = false;
    emit closed();
}

bool BorrowedLink::write(const QByteArray &bytes)
{
    if (!m_open || m_failed)
        return false;
    Link *owner = &m_owner;
    QMetaObject::invokeMethod(
        owner, [owner, bytes] { owner->write(bytes); }, Qt::QueuedConnection);
    return true;
}

void BorrowedLink::fail(const QString &message)
{
    if (m_failed)
        return;
    m_failed = true;
    emit errorOccurred(message);
}

} // namespace reloki
