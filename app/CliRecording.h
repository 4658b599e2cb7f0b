#pragma once

#include "CliCommon.h"
#include "PipelineRecording.h"

#include <QCommandLineOption>
#include <QCommandLineParser>
#include <QCoreApplication>
#include <QString>

#include <optional>

namespace reloki::cli {

/// --output FILE.db (required) and --force of a command that records.
struct RecordingFileOptions {
    QCommandLineOption output{QStringLiteral("output"), QStringLiteral("The session file to create (required)."),
                              QStringLiteral("FILE.db")};
    QCommandLineOption force{QStringLiteral("force"),
                             QStringLiteral("Replace FILE.db when it exists (default: refuse).")};

    /// Reads the file and whether to replace it; nullopt to go on, else the
    /// exit code (--output missing, reported).
    std::optional<int> read(const QCommandLineParser &parser, const QString &command, QString &path,
                            bool &replace) const;
};

/// Why a recording could not start, on stderr as `record` and `sweep` say
/// it: the problem, and where --force would replace the file, that it would.
void printRefusal(const QString &command, const RecordingRefusal &refusal);

/// The end of a command that records (record, sweep): `run.start()` (false:
/// it could not start, reported), then the event loop until the run ends
/// it; the run's exit code.
template <class Run>
int execRecording(Run &run)
{
    if (!run.start())
        return ExitDataError;
    QCoreApplication::exec();
    return run.exitCode();
}

} // namespace reloki::cli
