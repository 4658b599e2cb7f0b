#pragma once

// Runs the reloki binary (RELOKI_CLI) once, as a user would, and keeps its
// exit code and output for a test.

#include "ConfigFile.h"

#include <QFile>
#include <QProcess>
#include <QString>
#include <QStringList>

#include <gtest/gtest.h>

#include <string>

namespace reloki::test {

struct CliRun {
    int exitCode = -1;
    QString out;
    QString err;
};

/// The lines of a text file the command wrote, without the last line's
/// newline; none when it cannot be read.
inline QStringList readLines(const QString &path)
{
    QFile file(path);
    if (!file.open(QIODevice::ReadOnly))
        return {};
    QStringList lines = QString::fromUtf8(file.readAll()).split(QLatin1Char('\n'));
    if (!lines.isEmpty() && lines.last().isEmpty())
        lines.removeLast();
    return lines;
}

/// `reloki ARGS` to the end (at most `timeoutMs`).
inline CliRun runReloki(const QStringList &arguments, int timeoutMs = 30000)
{
    QProcess process;
    process.start(QStringLiteral(RELOKI_CLI), arguments);
    EXPECT_TRUE(process.waitForFinished(timeoutMs)) << arguments.join(QLatin1Char(' ')).toStdString();
    CliRun run;
    run.exitCode = process.exitStatus() == QProcess::NormalExit ? process.exitCode() : -1;
    run.out = QString::fromUtf8(process.readAllStandardOutput());
    run.err = QString::fromUtf8(process.readAllStandardError());
    return run;
}

/// Exit code and both outputs, for a failure message.
inline std::string describe(const CliRun &run)
{
    return "exit " + std::to_string(run.exitCode) + "\nstdout:\n" + run.out.toStdString() + "stderr:\n" +
           run.err.toStdString();
}

/// `reloki config get --port PORT` parsed; fails the test when it does
/// not load.
inline ConfigFile getConfig(const QString &port)
{
    const CliRun run = runReloki({QStringLiteral("config"), QStringLiteral("get"), QStringLiteral("--port"), port});
    EXPECT_EQ(run.exitCode, 0) << describe(run);
    Result<ConfigFile> file = parseConfigJson(run.out.toStdString());
    EXPECT_TRUE(file) << (file ? std::string() : file.error()) << "\n" << run.out.toStdString();
    return file ? std::move(file).value() : ConfigFile{};
}

/// A real parameter of a config file; -999 when it is absent.
inline double realValue(const ConfigFile &file, const std::string &name)
{
    const auto found = file.parameters.find(name);
    if (found == file.parameters.end() || !std::holds_alternative<double>(found->second))
        return -999.0;
    return std::get<double>(found->second);
}

} // namespace reloki::test
