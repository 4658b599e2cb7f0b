#include "SerialLink.h"

#include "SerialWorker.h"

#include <QLoggingCategory>
#include <QThread>

Q_LOGGING_CATEGORY(lcSerial, "reloki.device.serial", QtWarningMsg)

namespace reloki {

namespace {
// Shutdown bound: close() must return well inside the 3 s users accept.
constexpr int kThreadStopMs = 2000;
} // namespace

SerialLink::SerialLink(SerialLinkSettings settings, QObject *parent)
    : Link(parent), m_settings(std::move(settings)), m_thread(new QThread), m_worker(new SerialWorker)
{
    m_thread->setObjectName(QStringLiteral("serial ") + m_settings.portName);
    m_worker->moveToThread(m_thread);
    connect(m_thread, &QThread::finished, m_worker, &QObject::deleteLater);
    connect(m_worker, &SerialWorker::opened, this, &Link::opened);
    connect(m_worker, &SerialWorker::bytesRead, this, &Link::bytesReceived);
    connect(m_worker, &SerialWorker::bytesWritten, this, &SerialLink::onBytesWritten);
    connect(m_worker, &SerialWorker::failed, this, &SerialLink::onWorkerFailed);
    connect(m_worker, &SerialWorker::closed, this, &Link::closed);
    m_thread->start();
}

SerialLink::~SerialLink()
{
    if (!m_thread)
        return;
    m_worker->disconnect(this);
    QMetaObject::invokeMethod(m_worker, &SerialWorker::closePort, Qt::QueuedConnection);
    m_thread->quit();
    if (m_thread->wait(kThreadStopMs)) {
        delete m_thread;
    } else {
        // Never terminate(): a thread stuck in the kernel is left to finish
        // on its own (and the QThread object with it) rather than corrupt state.
        qCWarning(lcSerial) << "serial thread for" << m_settings.portName << "did not stop in" << kThreadStopMs << "ms";
        connect(m_thread, &QThread::finished, m_thread, &QObject::deleteLater);
    }
}

void SerialLink::open()
{
    m_backlog = 0;
    m_backlogReported = false;
    const SerialLinkSettings settings = m_settings;
    QMetaObject::invokeMethod(
        m_worker, [worker = m_worker, settings] { worker->openPort(settings); }, Qt::QueuedConnection);
}

void SerialLink::close() { QMetaObject::invokeMethod(m_worker, &SerialWorker::closePort, Qt::QueuedConnection); }

bool SerialLink::write(const QByteArray &bytes)
{
    if (m_backlog.load() + bytes.size() > m_settings.maxWriteBacklog) {
        if (!m_backlogReported) {
            m_backlogReported = true;
            emit warning(QStringLiteral("%1: write backlog full (%2 bytes): the board is not reading")
                             .arg(m_settings.portName)
                             .arg(m_backlog.load()));
        }
        return false;
    }
    m_backlog += bytes.size();
    QMetaObject::invokeMethod(
        m_worker, [worker = m_worker, bytes] { worker->writeBytes(bytes); }, Qt::QueuedConnection);
    return true;
}

QString SerialLink::description() const { return m_settings.portName; }

void SerialLink::rememberUsbSerial(const QString &usbSerial) { m_settings.usbSerial = usbSerial; }

bool SerialLink::movePort(const QString &port)
{
    m_settings.portName = port;
    m_thread->setObjectName(QStringLiteral("serial ") + port);
    return true;
}

void SerialLink::onBytesWritten(qint64 bytes)
{
    m_backlog -= bytes;
    if (m_backlog.load() < 0)
        m_backlog = 0;
}

void SerialLink::onWorkerFailed(const QString &message) { emit errorOccurred(message); }

} // namespace reloki
