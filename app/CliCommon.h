#pragma once

#include <QString>
#include <QStringList>

namespace reloki::cli {

/// Exit statuses shared by every subcommand.
enum ExitCode : int {
    ExitOk = 0,
    ExitDataError = 1,  ///< the command ran, but some input was bad (reported on stderr)
    ExitUsageError = 2, ///< an invalid option, argument or file: nothing was done
};

/// Prints "reloki <command>: <message>" on stderr.
void printError(const QString &command, const QString &message);

} // namespace reloki::cli
