#include "BoardTask.h"

#include "CliCommon.h"

#include <QCoreApplication>
#include <QTimer>

#include <cstdio>

namespace reloki::cli {

BoardTask::BoardTask(const QString &port, QString command)
    : m_board(BoardParameterSession::serialLink(port)), m_command(std::move(command)), m_port(port)
{
    connect(&m_board.session(), &BoardSession::errorOccurred, this,
            [this](const QString &message) { printError(m_command, message); });
    connect(&m_board.session(), &BoardSession::warning, this,
            [this](const QString &message) { printWarning(m_command, message); });
    connect(&m_board, &BoardParameterSession::connected, this, [this] { m_onConnected(); });
    connect(&m_board, &BoardParameterSession::incompatible, this, [this] { finish(ExitDataError); });
    connect(&m_board, &BoardParameterSession::noAnswer, this, [this] {
        printError(
            m_command,
            QStringLiteral("no board answered on %1 within %2 s").arg(m_port).arg(m_board.connectTimeoutMs() / 1000));
        finish(ExitDataError);
    });
}

int BoardTask::exec(std::function<void()> onConnected)
{
    m_onConnected = std::move(onConnected);
    QTimer::singleShot(0, this, [this] { m_board.start(); });
    return QCoreApplication::exec();
}

int BoardTask::execWithValues(std::function<void(const ParameterValues &values)> onValues)
{
    connect(&client(), &ParameterClient::readAllFinished, this,
            [this, onValues = std::move(onValues)](bool ok, const QString &error) {
                if (!ok) {
                    printError(m_command, error);
                    finish(ExitDataError);
                    return;
                }
                onValues(boardValues(client()));
            });
    return exec([this] { client().readAll(); });
}

void BoardTask::finish(int exitCode)
{
    if (m_finished)
        return;
    m_finished = true;
    m_board.close();
    exitEventLoop(exitCode);
}

void BoardTask::writeAll(std::vector<ParameterWrite> writes,
                         std::function<void(const std::vector<std::string> &failed)> done)
{
    const auto printOutcome = [](const ParameterWrite &write, bool ok, const QString &reason) {
        QString line = QStringLiteral("%1 = %2: ")
                           .arg(QString::fromStdString(write.spec->name),
                                QString::fromStdString(ParameterSchema::formatValue(*write.spec, write.value)));
        if (ok) {
            line += QStringLiteral("verified");
            if (write.spec->rebootRequired)
                line += QStringLiteral(" (takes effect after a reboot)");
        } else {
            line += QStringLiteral("FAILED: ") + reason;
        }
        printLine(line);
        std::fflush(stdout);
    };
    m_board.writeAll(std::move(writes), printOutcome, std::move(done));
}

void BoardTask::saveToFlash(std::function<void(bool saved)> done)
{
    m_board.saveToFlash([this, done = std::move(done)](bool ok, const QString &reason) {
        if (ok)
            printLine(QStringLiteral("saved to flash"));
        else
            printError(m_command, QStringLiteral("save to flash FAILED: ") + reason);
        std::fflush(stdout);
        done(ok);
    });
}

void BoardTask::finishAfterWrites(const std::vector<std::string> &failed, bool save)
{
    if (!failed.empty()) {
        if (save)
            printError(m_command, QStringLiteral("not saved to flash: %1 value(s) not verified").arg(failed.size()));
        finish(ExitDataError);
        return;
    }
    if (!save) {
        finish(ExitOk);
        return;
    }
    saveToFlash([this](bool saved) { finish(saved ? ExitOk : ExitDataError); });
}

void printLine(const QString &line) { std::printf("%s\n", line.toLocal8Bit().constData()); }

void printWarning(const QString &command, const QString &message)
{
    printError(command, QStringLiteral("warning: ") + message);
}

} // namespace reloki::cli
