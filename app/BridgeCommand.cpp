#include "Commands.h"

#include "BoardSources.h"
#include "CliCommon.h"
#include "FoxgloveAddress.h"
#include "FoxglovePipelineServer.h"
#include "Pipeline.h"
#include "RunLimit.h"
#include "StationState.h"

#include <QCommandLineParser>
#include <QCoreApplication>

#include <atomic>
#include <cstdio>

namespace reloki::cli {

namespace {

const QString kCommand = QStringLiteral("bridge");

struct BridgeSettings {
    BoardSources boards;
    FoxgloveAddress foxglove;
    double durationS = 0.0; ///< 0: until SIGINT/SIGTERM
};

CommandOptions<BridgeSettings> bridgeOptions()
{
    const QCommandLineOption foxglove =
        makeOption("foxglove",
                   QStringLiteral("Serve the Foxglove WebSocket protocol on [ADDR:]PORT (required; 127.0.0.1 unless "
                                  "an address is given: any other address lets anyone on that network read the "
                                  "stream)."),
                   "[ADDR:]PORT");
    const QCommandLineOption duration =
        makeOption("duration", QStringLiteral("Stop after S seconds (default: until SIGINT/SIGTERM)."), "S");

    CommandOptions<BridgeSettings> options(
        kCommand, QStringLiteral("Serve the boards live to Foxglove (or Lichtblick) over the Foxglove WebSocket "
                                 "protocol: each board's neighbours in 3D, frames, estimates, measurements, phases, "
                                 "health, info and log (docs/foxglove.md), until --duration or SIGINT/SIGTERM. "
                                 "Prints the address, then a summary line at the end."));
    addBoardChoice(options,
                   QStringLiteral("Serve the in-process simulated boards of the scenario (every board, the receiver "
                                  "first)."));
    options.add(foxglove, [foxglove](const QCommandLineParser &parser, BridgeSettings &settings) -> OptionCheck {
        if (!parser.isSet(foxglove))
            return refuse(QStringLiteral("--foxglove [ADDR:]PORT is required"));
        Result<FoxgloveAddress> address = parseFoxgloveAddress(parser.value(foxglove));
        if (!address)
            return refuse(QStringLiteral("--foxglove: ") + QString::fromStdString(address.error()));
        settings.foxglove = std::move(address).value();
        return std::nullopt;
    });
    options.add(duration, [duration](const QCommandLineParser &parser, BridgeSettings &settings) -> OptionCheck {
        if (!parser.isSet(duration))
            return std::nullopt;
        return readNumber<BridgeSettings>(duration, true,
                                          [](BridgeSettings &s) -> double & { return s.durationS; })(parser, settings);
    });
    addBoardSimulation(options);
    return options;
}

/// The boards' pipeline and the server that serves it, in this (the main)
/// thread, until the duration or a stop signal.
class BridgeRun : public QObject {
public:
    BridgeRun(const BridgeSettings &settings, const std::atomic<bool> &stopRequested)
        : m_settings(settings),
          m_foxglove(m_pipeline, QStringLiteral("ReLoki Station %1").arg(QCoreApplication::applicationVersion())),
          m_limit(stopRequested, settings.durationS, [this](const QString &) { finish(); })
    {}

    /// False when the address cannot be served (reported).
    bool start()
    {
        if (!m_foxglove.listen(m_settings.foxglove)) {
            printError(kCommand, m_foxglove.errorString());
            return false;
        }
        if (const QString warning = m_settings.foxglove.exposureWarning(); !warning.isEmpty())
            printError(kCommand, QStringLiteral("warning: ") + warning);
        for (std::unique_ptr<Link> &link : boardLinks(m_settings.boards)) {
            const int slot = m_pipeline.addBoard(std::move(link));
            QObject::connect(&m_pipeline.session(slot), &BoardSession::errorOccurred, this,
                             [](const QString &message) { printError(kCommand, message); });
        }
        std::printf("serving Foxglove on ws://%s\n", m_settings.foxglove.text().toLocal8Bit().constData());
        std::fflush(stdout);
        m_limit.start();
        return true;
    }

    int exitCode() const { return m_exitCode; }

private:
    void finish()
    {
        m_limit.stop();
        m_foxglove.close();
        m_pipeline.closeAll();
        std::printf("served %llu messages, %llu dropped for slow clients\n",
                    static_cast<unsigned long long>(m_foxglove.server().sentMessages()),
                    static_cast<unsigned long long>(m_foxglove.server().droppedMessages()));
        std::fflush(stdout);
        m_exitCode = ExitOk;
        exitEventLoop(m_exitCode);
    }

    const BridgeSettings &m_settings;
    StationState m_state;
    Pipeline m_pipeline{m_state};
    FoxglovePipelineServer m_foxglove;
    RunLimit m_limit;
    int m_exitCode = ExitDataError;
};

} // namespace

int runBridgeCommand(const QStringList &arguments)
{
    return bridgeOptions().run(arguments, [](const BridgeSettings &settings) {
        BridgeRun run(settings, installStopSignalHandlers());
        if (!run.start())
            return int(ExitDataError);
        QCoreApplication::exec();
        return run.exitCode();
    });
}

} // namespace reloki::cli
