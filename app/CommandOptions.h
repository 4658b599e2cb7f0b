#pragma once

#include "CliCommon.h"
#include "Result.h"

#include <QCommandLineOption>
#include <QCommandLineParser>
#include <QString>
#include <QStringList>

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace reloki::cli {

/// An option as --help shows it: `name`, `description`, and for an option
/// that takes a value its `valueName` and `defaultValue`.
QCommandLineOption makeOption(const char *name, const QString &description, const char *valueName = nullptr,
                              const QString &defaultValue = QString());

/// The options shared by several commands, each declared here once.
/// --port PORT: the serial port of the board the command talks to.
QCommandLineOption boardPortOption();
/// --json, with what the command prints as JSON and where.
QCommandLineOption jsonOption(const QString &description);
/// --csv OUT.csv, writing `what` (or to stdout with '-').
QCommandLineOption csvOption(const QString &what);
/// --simulate, for a command that runs on the in-process simulated boards.
QCommandLineOption simulateOption(const QString &description);

/// A finite number option's value (positive, or with `positive` false
/// non-negative); else the error naming the option.
Result<double> readNumberOption(const QCommandLineParser &parser, const QCommandLineOption &option, bool positive);

/// The problem of a missing --port (as boardPortOption describes it).
OptionCheck requirePort(const QCommandLineParser &parser, const QCommandLineOption &port);

/// --correction TABLE.json, when given, into `path` and `table`; for the
/// station's estimates only, so refused with `boardRefusal` when
/// `boardEstimates` (the command reads the board's own).
OptionCheck readCorrectionTable(const QCommandLineParser &parser, const QCommandLineOption &correction,
                                bool boardEstimates, const QString &boardRefusal, QString &path,
                                std::shared_ptr<const CorrectionTable> &table);

/// The options of one command, declared in one table: each row an option as
/// --help lists it and how its value goes into the command's `Settings`
/// (read and checked after the parse, in the rows' order, the first refusal
/// reported). Rows with several options serve groups read together
/// (SimOptions, RecordingFileOptions).
template <class Settings>
class CommandOptions {
public:
    using Reader = std::function<OptionCheck(const QCommandLineParser &parser, Settings &settings)>;

    CommandOptions(QString command, QString description)
        : m_command(std::move(command)), m_description(std::move(description))
    {}

    /// A row: its options (in help order) and how they are read (empty: an
    /// option a later row reads with others).
    CommandOptions &add(QList<QCommandLineOption> options, Reader read = {})
    {
        m_rows.push_back(Row{std::move(options), std::move(read), {}});
        return *this;
    }
    CommandOptions &add(const QCommandLineOption &option, Reader read = {})
    {
        return add(QList<QCommandLineOption>{option}, std::move(read));
    }
    /// Options added to the parser by a group of their own (SimOptions).
    CommandOptions &addGroup(std::function<void(QCommandLineParser &)> addTo, Reader read = {})
    {
        m_rows.push_back(Row{{}, std::move(read), std::move(addTo)});
        return *this;
    }
    /// A check across options, run in its place among the rows.
    CommandOptions &check(Reader read) { return addGroup({}, std::move(read)); }
    /// A positional argument as --help shows it; a command with none
    /// refuses every argument ("unexpected argument 'X'"). A check reads it.
    CommandOptions &argument(const QString &name, const QString &description)
    {
        m_arguments.emplace_back(name, description);
        return *this;
    }

    /// Parses `arguments` (--help added) and reads every row into
    /// `settings`: nullopt to go on, else the exit code (help printed: 0), the
    /// problem reported.
    std::optional<int> parse(const QStringList &arguments, Settings &settings) const
    {
        QCommandLineParser parser;
        parser.setApplicationDescription(m_description);
        for (const auto &[name, description] : m_arguments)
            parser.addPositionalArgument(name, description);
        for (const Row &row : m_rows) {
            parser.addOptions(row.options);
            if (row.addTo)
                row.addTo(parser);
        }
        if (const std::optional<int> code = m_arguments.empty() ? parseOptionsOnly(parser, arguments, m_command)
                                                                : parseCommandOptions(parser, arguments, m_command))
            return code;
        for (const Row &row : m_rows) {
            if (!row.read)
                continue;
            if (const OptionCheck refusal = row.read(parser, settings)) {
                printError(m_command, refusal->message);
                return refusal->code;
            }
        }
        return std::nullopt;
    }

    /// The opening of every command's run: `settings` from the options, then
    /// `run(settings)`'s exit code; the parse's when it does not go on.
    template <class Run>
    int run(const QStringList &arguments, Run &&run) const
    {
        Settings settings;
        if (const std::optional<int> code = parse(arguments, settings))
            return *code;
        return std::forward<Run>(run)(settings);
    }

    const QString &command() const { return m_command; }

private:
    struct Row {
        QList<QCommandLineOption> options;
        Reader read;
        std::function<void(QCommandLineParser &)> addTo;
    };

    QString m_command;
    QString m_description;
    std::vector<Row> m_rows;
    std::vector<std::pair<QString, QString>> m_arguments;
};

/// Readers of the common kinds of rows.
/// The flag's presence into `member`.
template <class Settings>
typename CommandOptions<Settings>::Reader readFlag(const QCommandLineOption &option, bool Settings::*member)
{
    return [option, member](const QCommandLineParser &parser, Settings &settings) -> OptionCheck {
        settings.*member = parser.isSet(option);
        return std::nullopt;
    };
}

/// The option's value, as given, into `member`.
template <class Settings>
typename CommandOptions<Settings>::Reader readText(const QCommandLineOption &option, QString Settings::*member)
{
    return [option, member](const QCommandLineParser &parser, Settings &settings) -> OptionCheck {
        settings.*member = parser.value(option);
        return std::nullopt;
    };
}

/// A refusal with a usage error's exit status.
inline OptionCheck refuse(const QString &message) { return OptionRefusal{message}; }
inline OptionCheck refuse(const std::string &message) { return refuse(QString::fromStdString(message)); }

/// readNumberOption's value into `field(settings)` (a reference to the
/// settings' member).
template <class Settings, class Field>
typename CommandOptions<Settings>::Reader readNumber(const QCommandLineOption &option, bool positive, Field field)
{
    return [option, positive, field](const QCommandLineParser &parser, Settings &settings) -> OptionCheck {
        const Result<double> value = readNumberOption(parser, option, positive);
        if (!value)
            return refuse(value.error());
        field(settings) = *value;
        return std::nullopt;
    };
}

} // namespace reloki::cli
