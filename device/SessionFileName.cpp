#include "SessionFileName.h"

#include <QDir>
#include <QFileInfo>

#include <algorithm>

namespace reloki {

QString sessionFileName(const QString &folder, std::vector<std::uint16_t> boardIds, const QDateTime &localTime)
{
    std::sort(boardIds.begin(), boardIds.end());
    boardIds.erase(std::unique(boardIds.begin(), boardIds.end()), boardIds.end());
    QString stem = QStringLiteral("reloki");
    for (const std::uint16_t id : boardIds)
        stem += QLatin1Char('-') + QString::number(id);
    stem += QLatin1Char('-') + localTime.toString(QStringLiteral("yyyyMMdd-HHmmss"));

    const QDir dir(folder);
    QString path = dir.filePath(stem + QStringLiteral(".db"));
    for (int counter = 2; QFileInfo::exists(path); ++counter)
        path = dir.filePath(stem + QLatin1Char('-') + QString::number(counter) + QStringLiteral(".db"));
    return path;
}

} // namespace reloki
