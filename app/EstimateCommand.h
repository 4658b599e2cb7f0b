#pragma once

#include <QStringList>

namespace reloki::cli {

/// `reloki estimate`: the bearing core on CSV rows (docs/cli.md).
/// `arguments` starts with the command name.
int runEstimateCommand(const QStringList &arguments);

} // namespace reloki::cli
