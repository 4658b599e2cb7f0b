#pragma once

#include <QByteArray>
#include <QObject>
#include <QString>

namespace reloki {

/// A byte pipe to one board: a serial port, the in-process simulator or a
/// replayed recording. Bytes are timestamped where they are read. A Link
/// lives in the thread of its user (the pipeline); implementations that
/// block (serial I/O) do their work on a worker thread of their own.
class Link : public QObject {
    Q_OBJECT
public:
    using QObject::QObject;
    ~Link() override = default;

    /// Starts connecting; opened() or errorOccurred() follows.
    virtual void open() = 0;
    /// Closes; returns within the shutdown bound even with a wedged port.
    virtual void close() = 0;
    /// Queues bytes for the board. Returns false, and reports once per
    /// connect cycle, when the bounded write backlog is full.
    virtual bool write(const QByteArray &bytes) = 0;
    /// What the user sees, e.g. "/dev/ttyACM0" or "simulated board 3".
    virtual QString description() const = 0;
    /// The board's USB serial number once known, so a reopen can find the
    /// board under another port name. Links without ports ignore it.
    virtual void rememberUsbSerial(const QString &usbSerial) { Q_UNUSED(usbSerial); }
    /// Points the link at another port for its next open (the board came
    /// back under another name); false for links without ports.
    virtual bool movePort(const QString &port)
    {
        Q_UNUSED(port);
        return false;
    }

signals:
    void opened();
    /// Bytes from the board with the host time they were read (us since
    /// the Unix epoch).
    void bytesReceived(const QByteArray &bytes, qint64 hostTimeUs);
    /// The port went away (unplug, far end closed) or could not be opened;
    /// reported once per connect cycle.
    void errorOccurred(const QString &message);
    /// Something the user should know that does not end the connection
    /// (e.g. the write backlog is full); reported once per connect cycle.
    void warning(const QString &message);
    void closed();
};

} // namespace reloki
