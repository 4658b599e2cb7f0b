#pragma once

#include <QStringList>

namespace reloki::cli {

/// `reloki calibrate --port PORT [--readings N] [--write [--save]] ...`:
/// per-pair bias and range-offset calibration from readings at known
/// poses (a sweep's cell markers, or a fixed pose); docs/cli.md.
/// `arguments` starts with the command name.
int runCalibrateCommand(const QStringList &arguments);

} // namespace reloki::cli
