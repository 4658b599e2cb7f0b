#pragma once

#include <QStringList>

namespace reloki::cli {

/// `reloki monitor`: connect to a board as the station does, print a line
/// per second and a summary (docs/cli.md). `arguments` starts with the
/// command name.
int runMonitorCommand(const QStringList &arguments);

} // namespace reloki::cli
