#pragma once

#include <QStringList>

namespace reloki::cli {

/// `reloki accuracy [--array rta|orthogonal] [--method paper|exact|ml|all]
/// [--noise-deg S] [--n N] [--seed N] [--json]`: the estimators' errors on
/// simulated readings beside the Cramer-Rao bound (docs/accuracy.md).
/// `arguments` starts with the command name.
int runAccuracyCommand(const QStringList &arguments);

} // namespace reloki::cli
