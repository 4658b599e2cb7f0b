#pragma once

#include <QDateTime>
#include <QString>

#include <cstdint>
#include <vector>

namespace reloki {

/// The automatic name of a new recording: "reloki-<board ids>-YYYYMMDD-HHMMSS.db"
/// in `folder` (ids ascending, joined with '-'; "reloki-YYYYMMDD-HHMMSS.db"
/// when none is known yet), from the local time. When that file exists
/// already (two recordings in one second) a counter "-2", "-3", ... is
/// added before ".db", so the name is always one no file has.
QString sessionFileName(const QString &folder, std::vector<std::uint16_t> boardIds,
                        const QDateTime &localTime = QDateTime::currentDateTime());

} // namespace reloki
