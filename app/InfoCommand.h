#pragma once

#include <QStringList>

namespace reloki::cli {

/// `reloki info FILE.db [--json]`: what a session recording holds
/// (docs/cli.md). `arguments` starts with the command name.
int runInfoCommand(const QStringList &arguments);

} // namespace reloki::cli
