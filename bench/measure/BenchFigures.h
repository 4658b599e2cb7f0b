#pragma once

// What the two benchmarks (`reloki bench` and `reloki-station --bench`)
// share: statistics, the clocks they read and how figures are printed.

#include <QJsonValue>
#include <QString>

#include <ctime>
#include <vector>

namespace reloki::bench {

double nan();
/// The value below which `fraction` of `values` lie, interpolated between
/// neighbouring ranks; NaN when there are none.
double percentile(std::vector<double> values, double fraction);
/// Seconds on `clock` (CLOCK_MONOTONIC, CLOCK_PROCESS_CPUTIME_ID, ...).
double clockSeconds(clockid_t clock);
/// The process's peak resident set (VmHWM) in MB; NaN when unknown.
double peakResidentMb();
/// The process's resident set now (VmRSS) in MB; NaN when unknown.
double residentMb();
/// A figure for JSON, to a thousandth; null when not finite.
QJsonValue jsonNumber(double value);
/// A figure for a table; "-" when not finite.
QString figure(double value, int decimals);
/// One line of a bench table: the name left-aligned in `nameWidth`, the
/// value right-aligned in `valueWidth`, the budget after it when there is one.
QString tableRow(const QString &name, const QString &value, const QString &budget, int nameWidth, int valueWidth);

} // namespace reloki::bench
