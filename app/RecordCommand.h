#pragma once

#include <QStringList>

namespace reloki::cli {

/// `reloki record`: records boards on serial ports, or the in-process
/// simulated boards, to one session file until --duration or SIGINT/SIGTERM
/// (docs/cli.md). `arguments` starts with the command name.
int runRecordCommand(const QStringList &arguments);

} // namespace reloki::cli
