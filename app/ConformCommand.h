#pragma once

#include <QStringList>

namespace reloki::cli {

/// `reloki conform --port PORT [--duration S] [--allow-writes] [--json]`:
/// checks a board against the numbered requirements of docs/protocol.md.
int runConformCommand(const QStringList &arguments);

} // namespace reloki::cli
