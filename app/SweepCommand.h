#pragma once

#include <QStringList>

namespace reloki::cli {

/// `reloki sweep --simulate [--array rta|orthogonal] [--readings N]
/// [--grid paper|coarse|between] [--seed N] --output FILE.db [--force]`: the
/// simulator's pan/tilt sweep run as fast as the computer allows and
/// recorded to a session file by the real pipeline and recorder
/// (docs/cli.md). `arguments` starts with the command name.
int runSweepCommand(const QStringList &arguments);

} // namespace reloki::cli
