#pragma once

#include <QStringList>

namespace reloki::cli {

/// `reloki covmap FILE.db --csv OUT.csv [--method exact|paper|board]`: the
/// covariance map of a recorded sweep, one row per cell (docs/cli.md).
/// `arguments` starts with the command name.
int runCovmapCommand(const QStringList &arguments);

/// `reloki covmap-compare A.db B.db --csv OUT.csv [--method ...]`: two
/// sweeps' maps compared cell by cell by the paper's rule, the counts per
/// class printed (docs/cli.md).
int runCovmapCompareCommand(const QStringList &arguments);

} // namespace reloki::cli
