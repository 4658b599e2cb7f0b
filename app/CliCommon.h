#pragma once

#include "CorrectionTable.h"
#include "EstimationSettings.h"
#include "OutputFile.h"
#include "Result.h"

#include <QCommandLineParser>
#include <QString>
#include <QStringList>

#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <variant>

namespace reloki::cli {

/// Exit statuses shared by every subcommand.
enum ExitCode : int {
    ExitOk = 0,
    ExitDataError = 1,  ///< the command ran, but some input was bad (reported on stderr)
    ExitUsageError = 2, ///< an invalid option, argument or file: nothing was done
};

/// Why an option's value is refused: the message (naming the option) and
/// the exit status (a usage error unless the value names bad data).
struct OptionRefusal {
    QString message;
    int code = ExitUsageError;
};
using OptionCheck = std::optional<OptionRefusal>;

/// Prints "reloki <command>: <message>" on stderr.
void printError(const QString &command, const QString &message);

// How every command reads its options: one table (CommandOptions.h) declares
// each option (names, value name, description, default) and how it is read
// and checked into the command's settings, and opens the command's run:
//     return commandOptions().run(arguments, runCommand);
// runs runCommand(settings) once every row is read, else ends with the exit
// code, the problem already reported or --help printed (parseOptionsOnly
// below). A row's reader returns an OptionCheck, its refusal a message naming
// the option; a reader of a group of options (SimOptions, readNumberOption,
// reestimationOverrides) returns Result<T>, whose error a row refuses with.

/// Adds --help and parses a subcommand's options: nullopt to go on, else
/// the exit code (help printed: 0; a parse error reported: 2).
std::optional<int> parseCommandOptions(QCommandLineParser &parser, const QStringList &arguments,
                                       const QString &command);
/// parseCommandOptions for a command that takes options only: an argument
/// is reported ("unexpected argument 'X'") and gives 2.
std::optional<int> parseOptionsOnly(QCommandLineParser &parser, const QStringList &arguments, const QString &command);

/// `--verbose`, for the commands that read recordings: a damaged file's
/// every problem, not only the one-line error.
const QCommandLineOption &verboseOption();

/// printError, then the usage error's exit code: `return usageError(...)`.
int usageError(const QString &command, const QString &message);
int usageError(const QString &command, const std::string &message);

/// A finite number, or nullopt for text that is not one (or NaN, inf).
std::optional<double> parseFiniteNumber(const QString &text);

/// Installs SIGINT and SIGTERM handlers that set the returned flag (and
/// ignores SIGPIPE, so a reader of stdout that goes away stops nobody).
/// Long-running commands poll it and finish cleanly.
const std::atomic<bool> &installStopSignalHandlers();

/// Ends the command's event loop with `code`, whether exec() is running
/// yet or not: QCoreApplication::exit before exec() is lost (a command
/// that fails while starting would then run for ever), a queued call is
/// delivered as soon as exec() turns.
void exitEventLoop(int code);

/// The parser's help with the usage line users type ("reloki <command>
/// [options]") in place of the binary's path.
QString commandHelp(const QCommandLineParser &parser, const QString &command);

/// What a re-estimation of a recording puts over the recorded boards' own
/// parameters: a board config file's (`--config FILE.json`), then an
/// incidence model (`--method exact|paper`), and a direction-dependent
/// correction (`--correction TABLE.json`) around the estimates. All are
/// optional (empty strings: not given); the error names the option and
/// the problem.
struct ReestimationOverrides {
    reloki::ParameterValues values;
    std::shared_ptr<const reloki::CorrectionTable> correction; ///< nullptr: none
    QStringList warnings;                                      ///< the config file's load warnings
};
Result<ReestimationOverrides> reestimationOverrides(const QString &configPath, const QString &method,
                                                    const QString &correctionPath = QString());

/// The table of `--correction TABLE.json`; the error starts "--correction: ".
Result<std::shared_ptr<const reloki::CorrectionTable>> loadCorrectionOption(const QString &path);

/// Whether an existing regular output file is replaced (export, replay,
/// covmap, estimate, config get) or only with --force (record, sweep,
/// correction learn).
enum class OutputOverwrite { Replace, OnlyWithForce };

/// The rules of an output of a command that reads `inputs` (whose SQLite
/// companion names are refused too); "-" is stdout when `dashIsStdout`.
reloki::OutputRules outputRules(const QStringList &inputs, OutputOverwrite overwrite, bool dashIsStdout = false);

/// Nullopt when `path` may be written under `rules`; else the refusal
/// ("<option>: <why>") with its exit status: 1 when the output is one of
/// the inputs (data would be lost), else 2.
OptionCheck outputRefusal(const QString &option, const QString &path, const reloki::OutputRules &rules);
/// outputRefusal, reported: `return *code` when it is not nullopt.
std::optional<int> refuseOutput(const QString &command, const QString &option, const QString &path,
                                const reloki::OutputRules &rules);

/// refuseOutput, then the OutputFile itself; else the exit status once the
/// problem is reported.
std::variant<reloki::OutputFile, int> openOutput(const QString &command, const QString &option, const QString &path,
                                                 const reloki::OutputRules &rules);

} // namespace reloki::cli
