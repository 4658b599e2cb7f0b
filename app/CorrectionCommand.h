#pragma once

#include <QStringList>

namespace reloki::cli {

/// `reloki correction learn SWEEP.db --output TABLE.json [--step DEG]
/// [--min-readings N] [--force]`: the direction-dependent correction table
/// of a recorded sweep (docs/cli.md, docs/correction.md). `arguments`
/// starts with the command name.
int runCorrectionCommand(const QStringList &arguments);

} // namespace reloki::cli
