#pragma once

#include <QStringList>

namespace reloki::cli {

/// `reloki bench [--quick] [--json]`: the station's hot paths measured
/// headless, with the budgets of docs/performance.md beside the figures.
int runBenchCommand(const QStringList &arguments);

} // namespace reloki::cli
