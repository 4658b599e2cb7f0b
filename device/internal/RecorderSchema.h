#pragma once

// The recording's file on its way in: journal mode, the schema of a new
// file (device/SessionSchema.h), the checks and ids of one continued.
// Each returns nullopt on success, else why not.

#include <QString>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

class QSqlDatabase;

namespace reloki {

/// The write-ahead log with NORMAL syncs, and the page bound when
/// `maxPageCount` is above zero.
std::optional<QString> startWriteAheadLog(QSqlDatabase &db, int maxPageCount);
/// Creates every table of a new recording (inside the caller's transaction).
std::optional<QString> createSchema(QSqlDatabase &db);
/// Appending: checks the file's schema, takes the frame id and slot that
/// follow its own, and marks it incomplete until this run closes it.
std::optional<QString> continueSchema(QSqlDatabase &db, std::int64_t &nextFrameId, int &slotOffset);
/// rpp_measurements' columns, in the order the recorder binds them.
std::vector<std::string> rppMeasurementColumns();

} // namespace reloki
