#include "BoardTask.h"

#include "CliCommon.h"
#include "SerialLink.h"

#include <QCoreApplication>

#include <cstdio>
#include <memory>

namespace reloki::cli {

namespace {

/// Long enough for a board to answer the handshake after the port opens.
constexpr int kConnectTimeoutMs = 5000;

QString text(const std::string &s) { return QString::fromStdString(s); }

} // namespace

BoardTask::BoardTask(const QString &port, QString command)
    : m_session(std::make_unique<SerialLink>(SerialLinkSettings{port, {}, 921600, 64 * 1024})), m_client(m_session),
      m_command(std::move(command)), m_port(port)
{
    connect(&m_session, &BoardSession::stateChanged, this, &BoardTask::onState);
    connect(&m_session, &BoardSession::errorOccurred, this,
            [this](const QString &message) { printError(m_command, message); });
    connect(&m_session, &BoardSession::warning, this,
            [this](const QString &message) { printWarning(m_command, message); });
    connect(&m_client, &ParameterClient::setFinished, this, &BoardTask::onSetFinished);
    m_connectTimer.setSingleShot(true);
    connect(&m_connectTimer, &QTimer::timeout, this, [this] {
        printError(m_command,
                   QStringLiteral("no board answered on %1 within %2 s").arg(m_port).arg(kConnectTimeoutMs / 1000));
        finish(ExitDataError);
    });
}

int BoardTask::exec(std::function<void()> onConnected)
{
    m_onConnected = std::move(onConnected);
    QTimer::singleShot(0, this, [this] {
        m_connectTimer.start(kConnectTimeoutMs);
        m_session.start();
    });
    return QCoreApplication::exec();
}

int BoardTask::execWithValues(std::function<void(const ParameterValues &values)> onValues)
{
    connect(&m_client, &ParameterClient::readAllFinished, this,
            [this, onValues = std::move(onValues)](bool ok, const QString &error) {
                if (!ok) {
                    printError(m_command, error);
                    finish(ExitDataError);
                    return;
                }
                onValues(boardValues(m_client));
            });
    return exec([this] { m_client.readAll(); });
}

void BoardTask::finish(int exitCode)
{
    if (m_finished)
        return;
    m_finished = true;
    m_connectTimer.stop();
    m_session.close();
    exitEventLoop(exitCode);
}

void BoardTask::writeAll(std::vector<ParameterWrite> writes,
                         std::function<void(const std::vector<std::string> &failed)> done)
{
    m_writes = std::move(writes);
    m_written = 0;
    m_failed.clear();
    m_writesDone = std::move(done);
    if (m_writes.empty()) {
        m_writesDone(m_failed);
        return;
    }
    for (const ParameterWrite &write : m_writes)
        m_client.set(write.spec->name, write.value);
}

void BoardTask::saveToFlash(std::function<void(bool saved)> done)
{
    // One save in flight: the connection goes with its answer.
    auto connection = std::make_shared<QMetaObject::Connection>();
    *connection = connect(&m_client, &ParameterClient::commandFinished, this,
                          [this, connection, done = std::move(done)](const QString &, bool ok, const QString &reason) {
                              disconnect(*connection);
                              if (ok)
                                  printLine(QStringLiteral("saved to flash"));
                              else
                                  printError(m_command, QStringLiteral("save to flash FAILED: ") + reason);
                              std::fflush(stdout);
                              done(ok);
                          });
    m_client.save();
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

void BoardTask::onState(BoardState state)
{
    if (state == BoardState::Connected && !m_started) {
        m_started = true;
        m_connectTimer.stop();
        m_onConnected();
    } else if (state == BoardState::Incompatible) {
        finish(ExitDataError);
    }
}

void BoardTask::onSetFinished(const QString &name, bool ok, const QString &reason)
{
    if (m_written >= m_writes.size())
        return;
    const ParameterWrite &write = m_writes[m_written++];
    QString line = QStringLiteral("%1 = %2: ").arg(name, text(ParameterSchema::formatValue(*write.spec, write.value)));
    if (ok) {
        line += QStringLiteral("verified");
        if (write.spec->rebootRequired)
            line += QStringLiteral(" (takes effect after a reboot)");
    } else {
        line += QStringLiteral("FAILED: ") + reason;
        m_failed.push_back(write.spec->name);
    }
    printLine(line);
    std::fflush(stdout);
    if (m_written == m_writes.size())
        m_writesDone(m_failed);
}

void printLine(const QString &line) { std::printf("%s\n", line.toLocal8Bit().constData()); }

void printWarning(const QString &command, const QString &message)
{
    printError(command, QStringLiteral("warning: ") + message);
}

ParameterValues boardValues(const ParameterClient &client)
{
    ParameterValues values;
    for (const auto &[name, value] : client.values())
        values[name] = value;
    return values;
}

QCommandLineOption portOption()
{
    return QCommandLineOption(QStringLiteral("port"), QStringLiteral("Serial port or path of the board."),
                              QStringLiteral("PORT"));
}

std::optional<QString> requiredPort(const QCommandLineParser &parser, const QCommandLineOption &portOption,
                                    const QString &command)
{
    if (!parser.isSet(portOption) || parser.value(portOption).isEmpty()) {
        printError(command, QStringLiteral("--port PORT is required"));
        return std::nullopt;
    }
    return parser.value(portOption);
}

} // namespace reloki::cli
