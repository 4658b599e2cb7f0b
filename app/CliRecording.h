#pragma once

#include "CliCommon.h"
#include "CommandOptions.h"
#include "PipelineRecording.h"

#include <QCommandLineOption>
#include <QCommandLineParser>
#include <QCoreApplication>
#include <QString>

#include <optional>

namespace reloki::cli {

/// Adds --output FILE.db (required) and --force, of a command that records,
/// to its table: read into the settings' `output` and `force`.
template <class Settings>
void addRecordingFile(CommandOptions<Settings> &options)
{
    const QCommandLineOption output =
        makeOption("output", QStringLiteral("The session file to create (required)."), "FILE.db");
    const QCommandLineOption force =
        makeOption("force", QStringLiteral("Replace FILE.db when it exists (default: refuse)."));
    options.add({output, force}, [output, force](const QCommandLineParser &parser, Settings &settings) -> OptionCheck {
        if (!parser.isSet(output) || parser.value(output).trimmed().isEmpty())
            return refuse(QStringLiteral("--output FILE.db is required"));
        settings.output = parser.value(output);
        settings.force = parser.isSet(force);
        return std::nullopt;
    });
}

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
