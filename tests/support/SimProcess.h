#pragma once

// Runs `reloki sim --pty ARGS` for a test (RELOKI_CLI names the binary)
// and reads the "PTY <path>" line it starts with.

#include <QElapsedTimer>
#include <QProcess>
#include <QString>
#include <QStringList>

namespace reloki::test {

/// Starts `reloki sim --pty ARGS` and reads its first line.
class SimProcess {
public:
    explicit SimProcess(const QStringList &arguments)
    {
        m_process.start(QStringLiteral(RELOKI_CLI),
                        QStringList{QStringLiteral("sim"), QStringLiteral("--pty")} + arguments);
        if (!m_process.waitForStarted(5000))
            return;
        m_firstLine = readLine(10000);
    }
    ~SimProcess()
    {
        if (m_process.state() != QProcess::NotRunning) {
            m_process.terminate();
            if (!m_process.waitForFinished(3000))
                m_process.kill();
            m_process.waitForFinished(1000);
        }
    }
    QString readLine(int timeoutMs)
    {
        QElapsedTimer clock;
        clock.start();
        while (!m_process.canReadLine() && clock.elapsed() < timeoutMs && m_process.state() == QProcess::Running)
            m_process.waitForReadyRead(50);
        return QString::fromUtf8(m_process.readLine()).trimmed();
    }
    const QString &firstLine() const { return m_firstLine; }
    QString path() const { return m_firstLine.startsWith(QStringLiteral("PTY ")) ? m_firstLine.mid(4) : QString(); }
    QProcess &process() { return m_process; }

private:
    QProcess m_process;
    QString m_firstLine;
};

} // namespace reloki::test
