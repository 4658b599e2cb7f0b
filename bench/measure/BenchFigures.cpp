#include "BenchFigures.h"

#include <QFile>

#include <algorithm>
#include <cmath>
#include <limits>

namespace reloki::bench {

double nan() { return std::numeric_limits<double>::quiet_NaN(); }

double percentile(std::vector<double> values, double fraction)
{
    if (values.empty())
        return nan();
    std::sort(values.begin(), values.end());
    const double rank = fraction * static_cast<double>(values.size() - 1);
    const auto below = static_cast<std::size_t>(std::floor(rank));
    const std::size_t above = std::min(below + 1, values.size() - 1);
    return values[below] + (rank - static_cast<double>(below)) * (values[above] - values[below]);
}

double clockSeconds(clockid_t clock)
{
    timespec now{};
    clock_gettime(clock, &now);
    return static_cast<double>(now.tv_sec) + static_cast<double>(now.tv_nsec) / 1e9;
}

namespace {

/// A "Name:  N kB" line of /proc/self/status, in MB; NaN when absent.
double statusMb(const QByteArray &name)
{
    QFile status(QStringLiteral("/proc/self/status"));
    if (!status.open(QIODevice::ReadOnly | QIODevice::Text))
        return nan();
    for (const QByteArray &line : status.readAll().split('\n')) {
        if (!line.startsWith(name))
            continue;
        bool ok = false;
        const double kB = line.mid(name.size()).trimmed().split(' ').value(0).toDouble(&ok);
        return ok ? kB / 1024.0 : nan();
    }
    return nan();
}

} // namespace

double peakResidentMb() { return statusMb(QByteArrayLiteral("VmHWM:")); }

double residentMb() { return statusMb(QByteArrayLiteral("VmRSS:")); }

QJsonValue jsonNumber(double value)
{
    if (!std::isfinite(value))
        return QJsonValue(QJsonValue::Null);
    return std::round(value * 1000.0) / 1000.0;
}

QString figure(double value, int decimals)
{
    return std::isfinite(value) ? QString::number(value, 'f', decimals) : QStringLiteral("-");
}

QString tableRow(const QString &name, const QString &value, const QString &budget, int nameWidth, int valueWidth)
{
    QString row = QStringLiteral("  %1 %2").arg(name, -nameWidth).arg(value, valueWidth);
    if (!budget.isEmpty())
        row += QStringLiteral("  ") + budget;
    return row + QLatin1Char('\n');
}

} // namespace reloki::bench
