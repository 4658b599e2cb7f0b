#include "Commands.h"

#include "BoardInfo.h"
#include "BoardTask.h"
#include "CliCommon.h"
#include "CommandOptions.h"
#include "ConfigChecks.h"
#include "ConfigFile.h"
#include "ParameterClient.h"
#include "ParameterSchema.h"
#include "ParameterWrites.h"

#include <QCommandLineParser>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

namespace reloki::cli {

namespace {

const char kConfigUsage[] =
    "usage: reloki config <subcommand> [options]\n"
    "\n"
    "subcommands:\n"
    "  get    --port PORT [--output FILE.json]                 read every parameter into a config file\n"
    "  set    --port PORT [--save] NAME VALUE [NAME VALUE]...  write values (display units), verified by read-back\n"
    "  apply  --port PORT FILE.json [--dry-run|--save]         write a file's changed parameters\n"
    "  diff   FILE_A.json FILE_B.json                           compare two config files\n"
    "\n"
    "Run 'reloki config <subcommand> --help' for its options.\n";

QString text(const std::string &s) { return QString::fromStdString(s); }

/// The arguments of `config set` with its NAME VALUE pairs behind a "--",
/// so that a negative value ("-55") is taken as a value, not as the options
/// -5 -5: the program name, the options with their values, "--", then the
/// positionals in their order.
QStringList withPositionalsLast(const QStringList &arguments, const QList<QCommandLineOption> &options)
{
    const auto takesValue = [&options](const QString &argument) {
        const QString name = argument.mid(argument.startsWith(QLatin1String("--")) ? 2 : 1);
        return std::any_of(options.begin(), options.end(), [&name](const QCommandLineOption &option) {
            return !option.valueName().isEmpty() && option.names().contains(name);
        });
    };
    QStringList optionArguments = arguments.mid(0, 1);
    QStringList positionals;
    for (qsizetype i = 1; i < arguments.size(); ++i) {
        const QString &argument = arguments[i];
        if (argument == QLatin1String("--")) {
            positionals += arguments.mid(i + 1);
            break;
        }
        if (!argument.startsWith(QLatin1Char('-')) || argument.size() == 1 || parseFiniteNumber(argument)) {
            positionals.append(argument);
            continue;
        }
        optionArguments.append(argument);
        if (!argument.contains(QLatin1Char('=')) && takesValue(argument) && i + 1 < arguments.size())
            optionArguments.append(arguments[++i]);
    }
    return optionArguments + QStringList{QStringLiteral("--")} + positionals;
}

QCommandLineOption saveOption()
{
    return QCommandLineOption(
        QStringLiteral("save"),
        QStringLiteral("After every value is verified, save the parameters to the board's flash."));
}

/// Prints checkConfigRequest's findings on the request before anything is
/// written; false when it is refused.
bool checkRequest(const ParameterValues &board, const std::vector<ParameterWrite> &writes, const QString &command)
{
    ParameterValues requested;
    for (const ParameterWrite &write : writes)
        requested[write.spec->name] = write.value;
    const ConfigRequestCheck check = checkConfigRequest(board, requested);
    for (const ConfigRequestIssue &found : check.issues) {
        switch (found.finding) {
        case ConfigRequestFinding::Refusing:
            printError(command, text(found.issue.message));
            break;
        case ConfigRequestFinding::PreExisting:
            printWarning(command, QStringLiteral("the board's configuration already has a problem this request does "
                                                 "not touch: ") +
                                      text(found.issue.message));
            break;
        case ConfigRequestFinding::Warning:
            printWarning(command, text(found.issue.message));
            break;
        }
    }
    if (check.refused())
        printError(command, QStringLiteral("nothing was written"));
    return !check.refused();
}

/// Loads a config file, printing its warnings; nullopt (reported) when bad.
std::optional<ConfigFile> loadFile(const QString &path, const QString &command)
{
    Result<ConfigFile> file = loadConfigFile(path.toStdString());
    if (!file) {
        for (const QString &line : text(file.error()).split(QLatin1Char('\n')))
            printError(command, line);
        return std::nullopt;
    }
    for (const std::string &warning : file->warnings)
        printWarning(command, path + QStringLiteral(": ") + text(warning));
    return std::move(file).value();
}

QString orAbsent(const std::string &value) { return value.empty() ? QStringLiteral("(absent)") : text(value); }

/// Prints the entries that differ and the counts. Against a board, a
/// parameter the file leaves out is only counted; between files it is
/// printed as "only in A".
void printDiff(const ConfigDiff &diff, bool againstBoard)
{
    for (const ConfigDiffEntry &e : diff.entries) {
        const QString name = text(e.name);
        switch (e.state) {
        case ConfigDiffState::Unchanged:
            break;
        case ConfigDiffState::Changed:
            printLine(
                QStringLiteral("changed    %1: %2 -> %3").arg(name, orAbsent(e.currentText), orAbsent(e.targetText)));
            break;
        case ConfigDiffState::ReadOnly:
            printLine(QStringLiteral("read-only  %1: %2 -> %3 (read-only: not written)")
                          .arg(name, orAbsent(e.currentText), orAbsent(e.targetText)));
            break;
        case ConfigDiffState::Unknown:
            if (againstBoard)
                printLine(QStringLiteral("unknown    %1: %2 (the board does not know it: not written)")
                              .arg(name, orAbsent(e.targetText)));
            else if (e.differs)
                printLine(QStringLiteral("unknown    %1: %2 -> %3 (not in the schema)")
                              .arg(name, orAbsent(e.currentText), orAbsent(e.targetText)));
            break;
        case ConfigDiffState::Missing:
            if (!againstBoard)
                printLine(QStringLiteral("only in A  %1: %2").arg(name, orAbsent(e.currentText)));
            break;
        }
    }
    printLine(QStringLiteral("%1 changed, %2 unchanged, %3 unknown, %4 read-only, %5 %6")
                  .arg(diff.changed)
                  .arg(diff.unchanged)
                  .arg(diff.unknown)
                  .arg(diff.readOnly)
                  .arg(diff.missing)
                  .arg(againstBoard ? QStringLiteral("not in the file") : QStringLiteral("only in A")));
}

// ---- get -----------------------------------------------------------------

int runGet(const QStringList &arguments)
{
    const QString command = QStringLiteral("config get");
    QCommandLineParser parser;
    parser.setApplicationDescription(
        QStringLiteral("Read every parameter of the board into a config file (stdout without --output)."));
    const QCommandLineOption port = boardPortOption();
    const QCommandLineOption outputOption(QStringLiteral("output"), QStringLiteral("Write the file here."),
                                          QStringLiteral("FILE.json"));
    parser.addOptions({port, outputOption});
    if (const std::optional<int> code = parseOptionsOnly(parser, arguments, command))
        return *code;
    if (const OptionCheck refusal = requirePort(parser, port))
        return usageError(command, refusal->message);
    const QString portName = parser.value(port);
    // "-" is stdout, as without --output.
    const QString output = parser.value(outputOption) == QLatin1String("-") ? QString() : parser.value(outputOption);
    if (parser.isSet(outputOption) && parser.value(outputOption).isEmpty()) {
        printError(command, QStringLiteral("--output needs a file name"));
        return ExitUsageError;
    }
    const OutputRules rules = outputRules({}, OutputOverwrite::Replace);
    if (!output.isEmpty()) {
        if (const std::optional<int> code = refuseOutput(command, QStringLiteral("--output"), output, rules))
            return *code;
    }

    BoardTask task(portName, command);
    return task.execWithValues([&](const ParameterValues &values) {
        for (const std::string &misfit : schemaMisfits(values))
            printWarning(command, QStringLiteral("the board's value does not fit the schema: ") + text(misfit));
        const auto &info = task.session().boardInfo();
        const ConfigFile file = makeConfigFile(values, info ? std::optional<std::int32_t>(info->boardId) : std::nullopt,
                                               info ? firmwareText(*info) : std::string());
        if (output.isEmpty()) {
            const std::string json = formatConfigJson(file);
            std::fwrite(json.data(), 1, json.size(), stdout);
            std::fflush(stdout);
            task.finish(ExitOk);
            return;
        }
        if (const std::optional<Error> failed = saveConfigFile(file, output.toStdString(), rules)) {
            printError(command, text(failed->message));
            task.finish(ExitUsageError);
            return;
        }
        printLine(QStringLiteral("wrote %1 parameters of board %2 to %3")
                      .arg(values.size())
                      .arg(info ? QString::number(info->boardId) : QStringLiteral("(unknown)"), output));
        task.finish(ExitOk);
    });
}

// ---- set -----------------------------------------------------------------

int runSet(const QStringList &arguments)
{
    const QString command = QStringLiteral("config set");
    QCommandLineParser parser;
    parser.setApplicationDescription(
        QStringLiteral("Write parameters, given in display units (deg, mm, ns, cm), each verified by read-back. "
                       "Every value is checked against the schema, then the board's configuration with the values "
                       "merged in is checked as a whole: nothing is written unless all pass."));
    const QCommandLineOption port = boardPortOption();
    const QCommandLineOption save = saveOption();
    parser.addOptions({port, save});
    parser.addPositionalArgument(QStringLiteral("NAME VALUE"), QStringLiteral("Parameter and value; repeat for more."),
                                 QStringLiteral("NAME VALUE [NAME VALUE]..."));
    if (const std::optional<int> code =
            parseCommandOptions(parser, withPositionalsLast(arguments, {port, save}), command))
        return *code;
    if (const OptionCheck refusal = requirePort(parser, port))
        return usageError(command, refusal->message);
    const QString portName = parser.value(port);
    const QStringList pairs = parser.positionalArguments();
    if (pairs.isEmpty() || pairs.size() % 2 != 0) {
        printError(command, QStringLiteral("expected NAME VALUE pairs, got %1 argument(s)").arg(pairs.size()));
        return ExitUsageError;
    }

    std::vector<std::pair<std::string, std::string>> typed;
    for (qsizetype i = 0; i < pairs.size(); i += 2)
        typed.emplace_back(pairs[i].toStdString(), pairs[i + 1].toStdString());
    const TypedParameterWrites request = parseParameterWrites(typed);
    if (!request.problems.empty()) {
        for (const std::string &problem : request.problems)
            printError(command, text(problem));
        printError(command, QStringLiteral("nothing was written"));
        return ExitUsageError;
    }
    const std::vector<ParameterWrite> &writes = request.writes;

    const bool saveAfter = parser.isSet(save);

    BoardTask task(portName, command);
    return task.execWithValues([&](const ParameterValues &values) {
        if (!checkRequest(values, writes, command)) {
            task.finish(ExitUsageError);
            return;
        }
        const std::size_t total = writes.size();
        task.writeAll(writes, [&task, total, saveAfter](const std::vector<std::string> &failed) {
            printLine(QStringLiteral("verified %1 of %2").arg(total - failed.size()).arg(total));
            task.finishAfterWrites(failed, saveAfter);
        });
    });
}

// ---- apply ---------------------------------------------------------------

int runApply(const QStringList &arguments)
{
    const QString command = QStringLiteral("config apply");
    QCommandLineParser parser;
    parser.setApplicationDescription(
        QStringLiteral("Compare a config file with the board, print the differences and write the changed writable "
                       "parameters, each verified by read-back."));
    const QCommandLineOption port = boardPortOption();
    const QCommandLineOption dryRunOption(QStringLiteral("dry-run"),
                                          QStringLiteral("Print the differences; write nothing."));
    const QCommandLineOption save = saveOption();
    parser.addOptions({port, dryRunOption, save});
    parser.addPositionalArgument(QStringLiteral("FILE.json"), QStringLiteral("The config file to apply."));
    if (const std::optional<int> code = parseCommandOptions(parser, arguments, command))
        return *code;
    if (const OptionCheck refusal = requirePort(parser, port))
        return usageError(command, refusal->message);
    const QString portName = parser.value(port);
    if (parser.positionalArguments().size() != 1) {
        printError(
            command,
            QStringLiteral("expected one FILE.json, got %1 argument(s)").arg(parser.positionalArguments().size()));
        return ExitUsageError;
    }
    const QString path = parser.positionalArguments().first();
    const std::optional<ConfigFile> file = loadFile(path, command);
    if (!file)
        return ExitUsageError;
    const bool dryRun = parser.isSet(dryRunOption);
    const bool saveAfter = parser.isSet(save);
    if (dryRun && saveAfter) {
        printError(command, QStringLiteral("--dry-run writes nothing, so it cannot --save"));
        return ExitUsageError;
    }

    BoardTask task(portName, command);
    return task.execWithValues([&](const ParameterValues &values) {
        const auto &info = task.session().boardInfo();
        for (const std::string &mismatch :
             configFileMismatches(*file, path.toStdString(), info ? std::optional(info->boardId) : std::nullopt,
                                  info ? std::optional(firmwareText(*info)) : std::nullopt, values))
            printWarning(command, text(mismatch));

        const ConfigDiff diff = diffConfig(values, *file);
        printDiff(diff, true);
        std::vector<ParameterWrite> writes = changedParameterWrites(diff);
        if (!checkRequest(values, writes, command)) {
            task.finish(ExitUsageError);
            return;
        }
        if (dryRun) {
            printLine(QStringLiteral("dry run: nothing written (%1 would be)").arg(writes.size()));
            task.finish(ExitOk);
            return;
        }
        if (writes.empty()) {
            // Saving still makes sense: the live values may match the file
            // while the flash does not.
            printLine(QStringLiteral("nothing to write"));
            task.finishAfterWrites({}, saveAfter);
            return;
        }
        const std::size_t total = writes.size();
        task.writeAll(std::move(writes), [&task, total, saveAfter](const std::vector<std::string> &failed) {
            QString summary = QStringLiteral("applied %1 of %2").arg(total - failed.size()).arg(total);
            if (!failed.empty()) {
                QStringList names;
                for (const std::string &name : failed)
                    names.append(text(name));
                summary += QStringLiteral("; not applied: ") + names.join(QStringLiteral(", "));
            }
            printLine(summary);
            task.finishAfterWrites(failed, saveAfter);
        });
    });
}

// ---- diff ----------------------------------------------------------------

int runDiff(const QStringList &arguments)
{
    const QString command = QStringLiteral("config diff");
    QCommandLineParser parser;
    parser.setApplicationDescription(
        QStringLiteral("Print the parameters that differ between two config files. Exit 0 if none, 1 if any."));
    parser.addPositionalArgument(QStringLiteral("FILE_A.json"), QStringLiteral("The first file."));
    parser.addPositionalArgument(QStringLiteral("FILE_B.json"), QStringLiteral("The second file."));
    if (const std::optional<int> code = parseCommandOptions(parser, arguments, command))
        return *code;
    if (parser.positionalArguments().size() != 2) {
        printError(command, QStringLiteral("expected FILE_A.json FILE_B.json, got %1 argument(s)")
                                .arg(parser.positionalArguments().size()));
        return ExitUsageError;
    }
    const std::optional<ConfigFile> a = loadFile(parser.positionalArguments().at(0), command);
    const std::optional<ConfigFile> b = loadFile(parser.positionalArguments().at(1), command);
    if (!a || !b)
        return ExitUsageError;
    for (const std::string &mismatch : configFilesMismatches(*a, *b))
        printWarning(command, text(mismatch));
    const ConfigDiff diff = diffConfigFiles(*a, *b);
    printDiff(diff, false);
    return diff.anyDifference() ? ExitDataError : ExitOk;
}

} // namespace

int runConfigCommand(const QStringList &arguments)
{
    // arguments: "config" <subcommand> [options]; each subcommand's parser
    // sees its name where a program name would be.
    const QString sub = arguments.size() > 1 ? arguments.at(1) : QString();
    const QStringList rest = arguments.mid(1);
    if (sub == QLatin1String("get"))
        return runGet(rest);
    if (sub == QLatin1String("set"))
        return runSet(rest);
    if (sub == QLatin1String("apply"))
        return runApply(rest);
    if (sub == QLatin1String("diff"))
        return runDiff(rest);
    if (sub == QLatin1String("--help") || sub == QLatin1String("-h") || sub == QLatin1String("help")) {
        std::fputs(kConfigUsage, stdout);
        return ExitOk;
    }
    if (sub.isEmpty())
        printError(QStringLiteral("config"), QStringLiteral("a subcommand is required"));
    else
        printError(QStringLiteral("config"), QStringLiteral("unknown subcommand '%1'").arg(sub));
    std::fputs(kConfigUsage, stderr);
    return ExitUsageError;
}

} // namespace reloki::cli
