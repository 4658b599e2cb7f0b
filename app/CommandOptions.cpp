#include "CommandOptions.h"

namespace reloki::cli {

QCommandLineOption makeOption(const char *name, const QString &description, const char *valueName,
                              const QString &defaultValue)
{
    return QCommandLineOption(QString::fromLatin1(name), description,
                              valueName ? QString::fromLatin1(valueName) : QString(), defaultValue);
}

QCommandLineOption boardPortOption()
{
    return makeOption("port", QStringLiteral("Serial port or path of the board."), "PORT");
}

QCommandLineOption jsonOption(const QString &description) { return makeOption("json", description); }

QCommandLineOption csvOption(const QString &what)
{
    return makeOption("csv", QStringLiteral("Write %1 to OUT.csv ('-' for stdout).").arg(what), "OUT.csv");
}

QCommandLineOption simulateOption(const QString &description) { return makeOption("simulate", description); }

Result<double> readNumberOption(const QCommandLineParser &parser, const QCommandLineOption &option, bool positive)
{
    const std::optional<double> value = parseFiniteNumber(parser.value(option));
    if (!value || (positive ? !(*value > 0.0) : *value < 0.0))
        return Error{"--" + option.names().first().toStdString() + " must be a " +
                     (positive ? "positive" : "non-negative") + " number, got '" + parser.value(option).toStdString() +
                     "'"};
    return *value;
}

OptionCheck requirePort(const QCommandLineParser &parser, const QCommandLineOption &port)
{
    if (!parser.isSet(port) || parser.value(port).isEmpty())
        return refuse(QStringLiteral("--port PORT is required"));
    return std::nullopt;
}

OptionCheck readCorrectionTable(const QCommandLineParser &parser, const QCommandLineOption &correction,
                                bool boardEstimates, const QString &boardRefusal, QString &path,
                                std::shared_ptr<const CorrectionTable> &table)
{
    if (!parser.isSet(correction))
        return std::nullopt;
    if (boardEstimates)
        return refuse(boardRefusal);
    path = parser.value(correction);
    Result<std::shared_ptr<const CorrectionTable>> loaded = loadCorrectionOption(path);
    if (!loaded)
        return refuse(loaded.error());
    table = std::move(loaded).value();
    return std::nullopt;
}

} // namespace reloki::cli
