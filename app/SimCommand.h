#pragma once

#include <QStringList>

namespace reloki::cli {

/// `reloki sim --pty`: one simulated board behind a pseudo-terminal
/// (docs/simulator.md). `arguments` starts with the command name.
int runSimCommand(const QStringList &arguments);

} // namespace reloki::cli
