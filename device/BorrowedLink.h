#pragma once

#include "Link.h"

#include <QString>

namespace reloki {

/// A port another Link holds, shared: the live session keeps its link
/// open and reads every frame, and a check of the board (the window's
/// conformance check) sees the same bytes and writes its own frames
/// between the session's, one whole frame per write. open() and close()
/// leave the port as it is. It may live in another thread than `owner`:
/// the owner's bytes and errors arrive by queued signal, and writes are
/// queued into the owner's thread. `owner` must outlive it.
class BorrowedLink : public Link {
    Q_OBJECT
public:
    /// Made in `owner`'s thread (it reads the owner's description).
    explicit BorrowedLink(Link &owner, QObject *parent = nullptr);

    /// opened() from the event loop: the owner's port is open already.
    void open() override;
    /// Stops passing bytes on; the owner's port stays open.
    void close() override;
    bool write(const QByteArray &bytes) override;
    QString description() const override { return m_description; }

    /// Ends it as a port that went away would (errorOccurred, every write
    /// refused): the station is closing, or the board went away.
    void fail(const QString &message);

private:
    Link &m_owner;
    QString m_description;
    bool m_open = false;
    bool m_failed = false;
};

} // namespace reloki
