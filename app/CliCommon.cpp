#include "CliCommon.h"

#include "ConfigFile.h"

#include <QCoreApplication>
#include <QMetaObject>

#include <cmath>
#include <csignal>
#include <cstdio>

namespace reloki::cli {

namespace {

std::atomic<bool> g_stopRequested{false};
static_assert(std::atomic<bool>::is_always_lock_free, "set from a signal handler");

extern "C" void requestStop(int) { g_stopRequested.store(true); }

} // namespace

std::optional<int> parseCommandOptions(QCommandLineParser &parser, const QStringList &arguments, const QString &command)
{
    const QCommandLineOption helpOption = parser.addHelpOption();
    if (!parser.parse(arguments)) {
        printError(command, parser.errorText());
        return ExitUsageError;
    }
    if (parser.isSet(helpOption)) {
        std::printf("%s", commandHelp(parser, command).toLocal8Bit().constData());
        return ExitOk;
    }
    return std::nullopt;
}

std::optional<double> parseFiniteNumber(const QString &text)
{
    bool ok = false;
    const double value = text.trimmed().toDouble(&ok);
    if (!ok || !std::isfinite(value))
        return std::nullopt;
    return value;
}

const std::atomic<bool> &installStopSignalHandlers()
{
    struct sigaction action {};
    action.sa_handler = requestStop;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
    std::signal(SIGPIPE, SIG_IGN);
    return g_stopRequested;
}

void exitEventLoop(int code)
{
    QMetaObject::invokeMethod(
        QCoreApplication::instance(), [code] { QCoreApplication::exit(code); }, Qt::QueuedConnection);
}

void printError(const QString &command, const QString &message)
{
    const QByteArray text = (QStringLiteral("reloki ") + command + QStringLiteral(": ") + message).toLocal8Bit();
    std::fprintf(stderr, "%s\n", text.constData());
}

const QCommandLineOption &verboseOption()
{
    static const QCommandLineOption option(
        QStringLiteral("verbose"), QStringLiteral("List every problem of a damaged recording, not only the first."));
    return option;
}

int usageError(const QString &command, const QString &message)
{
    printError(command, message);
    return ExitUsageError;
}

int usageError(const QString &command, const std::string &message)
{
    return usageError(command, QString::fromStdString(message));
}

std::optional<int> parseOptionsOnly(QCommandLineParser &parser, const QStringList &arguments, const QString &command)
{
    if (const std::optional<int> code = parseCommandOptions(parser, arguments, command))
        return code;
    if (!parser.positionalArguments().isEmpty())
        return usageError(command,
                          QStringLiteral("unexpected argument '%1'").arg(parser.positionalArguments().first()));
    return std::nullopt;
}

QString commandHelp(const QCommandLineParser &parser, const QString &command)
{
    QString text = parser.helpText();
    const qsizetype end = text.indexOf(QLatin1Char('\n'));
    const QString usage = QStringLiteral("Usage: reloki ") + command + QStringLiteral(" [options]");
    return end < 0 ? usage : usage + text.mid(end);
}

Result<std::shared_ptr<const reloki::CorrectionTable>> loadCorrectionOption(const QString &path)
{
    Result<CorrectionTable> table = loadCorrectionFile(path.toStdString());
    if (!table)
        return Error{"--correction: " + table.error()};
    return std::make_shared<const CorrectionTable>(std::move(table).value());
}

Result<ReestimationOverrides> reestimationOverrides(const QString &configPath, const QString &method,
                                                    const QString &correctionPath)
{
    ReestimationOverrides overrides;
    if (!correctionPath.isEmpty()) {
        Result<std::shared_ptr<const CorrectionTable>> table = loadCorrectionOption(correctionPath);
        if (!table)
            return Error{table.error()};
        overrides.correction = std::move(table).value();
    }
    if (!configPath.isEmpty()) {
        Result<ConfigFile> config = loadConfigFile(configPath.toStdString());
        if (!config)
            return Error{"--config: " + config.error()};
        for (const std::string &warning : config->warnings)
            overrides.warnings.append(
                QStringLiteral("--config %1: warning: %2").arg(configPath, QString::fromStdString(warning)));
        overrides.values = config->parameters;
    }
    if (!method.isEmpty()) {
        const QString name = method.trimmed();
        if (name != QLatin1String("exact") && name != QLatin1String("paper"))
            return Error{"--method must be exact or paper, got '" + method.toStdString() + "'"};
        overrides.values["pdoa.incidence_model"] = std::int32_t{name == QLatin1String("paper") ? 1 : 0};
    }
    if (!overrides.values.empty()) {
        if (const Result<EstimationSettings> settings = estimationSettingsFromParameters(overrides.values); !settings)
            return Error{"--config: these parameters make no usable estimator: " + settings.error()};
    }
    return overrides;
}

OutputRules outputRules(const QStringList &inputs, OutputOverwrite overwrite, bool dashIsStdout)
{
    OutputRules rules;
    for (const QString &input : inputs) {
        if (!input.isEmpty()) // empty: an optional input not given
            rules.addInput(input.toStdString());
    }
    rules.replaceExisting = overwrite == OutputOverwrite::Replace;
    rules.dashIsStdout = dashIsStdout;
    return rules;
}

OptionCheck outputRefusal(const QString &option, const QString &path, const OutputRules &rules)
{
    const std::optional<Error> refusal = checkOutputPath(path.toStdString(), rules);
    if (!refusal)
        return std::nullopt;
    return OptionRefusal{option + QStringLiteral(": ") + QString::fromStdString(refusal->message),
                         inputAt(path.toStdString(), rules) ? ExitDataError : ExitUsageError};
}

std::optional<int> refuseOutput(const QString &command, const QString &option, const QString &path,
                                const OutputRules &rules)
{
    const OptionCheck refusal = outputRefusal(option, path, rules);
    if (!refusal)
        return std::nullopt;
    printError(command, refusal->message);
    return refusal->code;
}

std::variant<OutputFile, int> openOutput(const QString &command, const QString &option, const QString &path,
                                         const OutputRules &rules)
{
    if (const std::optional<int> code = refuseOutput(command, option, path, rules))
        return *code;
    Result<OutputFile> file = OutputFile::open(path.toStdString(), rules);
    if (!file) {
        printError(command, option + QStringLiteral(": ") + QString::fromStdString(file.error()));
        return ExitUsageError;
    }
    return std::move(file).value();
}

} // namespace reloki::cli
