#include "TimeText.h"

#include <QCoreApplication>
#include <QDateTime>

#include <algorithm>
#include <cmath>

namespace reloki {

QString durationText(double seconds)
{
    const auto total = static_cast<long long>(std::llround(std::max(0.0, seconds)));
    if (total >= 3600)
        return QCoreApplication::translate("TimeText", "%1 h %2 min")
            .arg(total / 3600)
            .arg((total % 3600) / 60, 2, 10, QLatin1Char('0'));
    if (total >= 60)
        return QCoreApplication::translate("TimeText", "%1 min %2 s")
            .arg(total / 60)
            .arg(total % 60, 2, 10, QLatin1Char('0'));
    return QCoreApplication::translate("TimeText", "%1 s").arg(total);
}

QString clockTimeText(qint64 hostUs)
{
    return QDateTime::fromMSecsSinceEpoch(hostUs / 1000).toString(QStringLiteral("HH:mm:ss"));
}

} // namespace reloki
