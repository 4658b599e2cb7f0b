#pragma once

#include <QStringList>

namespace reloki::cli {

/// `reloki replay FILE.db [--speed X|--max] [--config FILE.json]
/// [--method exact|paper] --csv OUT.csv`: a recording run headless through
/// the live pipeline, writing the station's re-estimates (docs/cli.md).
/// `arguments` starts with the command name.
int runReplayCommand(const QStringList &arguments);

} // namespace reloki::cli
