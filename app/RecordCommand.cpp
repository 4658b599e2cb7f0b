#include "Commands.h"

#include "BoardSources.h"
#include "CliCommon.h"
#include "CliRecording.h"
#include "PipelineRecording.h"
#include "RunLimit.h"

#include <QCommandLineParser>

#include <atomic>
#include <cstdio>
#include <memory>
#include <optional>

namespace reloki::cli {

namespace {

const QString kCommand = QStringLiteral("record");

struct RecordSettings {
    BoardSources boards;
    double durationS = 0.0; ///< 0: until SIGINT/SIGTERM
    QString output;
    bool force = false;
};

CommandOptions<RecordSettings> recordOptions()
{
    const QCommandLineOption duration =
        makeOption("duration", QStringLiteral("Stop after S seconds (default: until SIGINT/SIGTERM)."), "S");

    CommandOptions<RecordSettings> options(
        kCommand,
        QStringLiteral("Record every frame, measurement and estimate of the boards to one session file "
                       "(docs/file-formats.md), until --duration or SIGINT/SIGTERM. Prints a summary line at the "
                       "end."));
    addBoardChoice(options, QStringLiteral("Record the in-process simulated boards of the scenario (every board, the "
                                           "receiver first)."));
    options.add(duration, [duration](const QCommandLineParser &parser, RecordSettings &settings) -> OptionCheck {
        if (!parser.isSet(duration))
            return std::nullopt;
        return readNumber<RecordSettings>(duration, true,
                                          [](RecordSettings &s) -> double & { return s.durationS; })(parser, settings);
    });
    addRecordingFile(options);
    addBoardSimulation(options);
    return options;
}

/// Runs the pipeline with the recording tap until the duration, a stop
/// signal or a recording error, then closes the file and says what it holds.
class RecordRun : public QObject {
public:
    RecordRun(const RecordSettings &settings, const std::atomic<bool> &stopRequested)
        : m_settings(settings),
          m_limit(stopRequested, settings.durationS, [this](const QString &reason) { finish(reason); })
    {
        connect(&m_recording, &PipelineRecording::boardProblem, this,
                [](const QString &message) { printError(kCommand, message); });
        connect(&m_recording, &PipelineRecording::failed, this, [this](const QString &message) {
            printError(kCommand, message);
            finish(QString());
        });
    }

    /// False when the file could not be created (reported).
    bool start()
    {
        RecorderOptions options;
        options.overwrite = m_settings.force;
        if (const std::optional<RecordingRefusal> refusal = m_recording.start(m_settings.output, options)) {
            printRefusal(kCommand, *refusal);
            return false;
        }
        for (std::unique_ptr<Link> &link : boardLinks(m_settings.boards))
            m_recording.addBoard(std::move(link));
        m_limit.start();
        return true;
    }

    int exitCode() const { return m_exitCode; }

private:
    /// `reason` empty: the recording failed (already reported).
    void finish(const QString &reason)
    {
        if (m_finished)
            return;
        m_finished = true;
        m_limit.stop();
        const bool closed = m_recording.finish(reason);
        const RecorderStats stats = m_recording.stats();
        const int boards = m_recording.pipeline().boardCount();
        std::printf("%s %llu frames, %llu estimates from %d board%s in %.1f s to %s%s\n", closed ? "recorded" : "kept",
                    static_cast<unsigned long long>(stats.framesWritten),
                    static_cast<unsigned long long>(stats.estimatesWritten), boards, boards == 1 ? "" : "s",
                    stats.durationS, m_settings.output.toLocal8Bit().constData(),
                    closed ? "" : " (not closed cleanly)");
        std::fflush(stdout);
        if (closed && stats.framesWritten == 0)
            printError(kCommand, QStringLiteral("no frames were recorded: no board answered"));
        m_exitCode = closed && stats.framesWritten > 0 ? ExitOk : ExitDataError;
        exitEventLoop(m_exitCode);
    }

    const RecordSettings &m_settings;
    PipelineRecording m_recording;
    RunLimit m_limit;
    int m_exitCode = ExitDataError;
    bool m_finished = false;
};

} // namespace

int runRecordCommand(const QStringList &arguments)
{
    return recordOptions().run(arguments, [](const RecordSettings &settings) {
        RecordRun run(settings, installStopSignalHandlers());
        return execRecording(run);
    });
}

} // namespace reloki::cli
