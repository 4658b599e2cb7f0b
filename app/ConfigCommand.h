#pragma once

#include <QStringList>

namespace reloki::cli {

/// `reloki config get|set|apply|diff`: read, write, apply and compare a
/// board's parameters and config files (docs/cli.md, docs/file-formats.md).
/// `arguments` starts with the command name.
int runConfigCommand(const QStringList &arguments);

} // namespace reloki::cli
