#pragma once

// Bulk inserts through SQLite's own API: the recorder's hot rows.

#include <QString>

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace reloki {

/// One column's value in a RowBatch: NULL, an integer, a real, a text that
/// outlives the batch (a literal) or bytes the batch copies.
struct SqlValue {
    enum class Kind : std::uint8_t { Null, Integer, Real, StaticText, Bytes };

    static SqlValue null() { return {}; }
    static SqlValue integer(std::int64_t value) { return {Kind::Integer, value, 0.0, nullptr, 0}; }
    static SqlValue real(double value) { return {Kind::Real, 0, value, nullptr, 0}; }
    /// NULL when `present` is false.
    static SqlValue nullableReal(bool present, double value) { return present ? real(value) : null(); }
    static SqlValue staticText(std::string_view text) { return {Kind::StaticText, 0, 0.0, text.data(), text.size()}; }
    static SqlValue bytes(const std::uint8_t *data, std::size_t size)
    {
        return {Kind::Bytes, 0, 0.0, reinterpret_cast<const char *>(data), size};
    }

    Kind kind = Kind::Null;
    std::int64_t i64 = 0; ///< the integer; for queued bytes, their offset in the batch's copy
    double f64 = 0.0;
    const char *data = nullptr;
    std::size_t size = 0;
};

/// Rows of one table inserted `rowsPerStatement` at a time through SQLite's
/// own API on the Qt connection's handle: the hot path of a recording,
/// where Qt's QVariant binding cost more than SQLite's writing. SQLite's
/// cost per statement is paid once per `rowsPerStatement` rows.
class RowBatch {
public:
    RowBatch() = default;
    RowBatch(const RowBatch &) = delete;
    RowBatch &operator=(const RowBatch &) = delete;
    ~RowBatch();

    /// Prepares the statements on `db` (the connection's sqlite3 handle);
    /// false with the reason in `error`.
    bool prepare(sqlite3 *db, const char *table, const std::vector<std::string> &columns, int rowsPerStatement,
                 QString &error);
    /// Queues one row (one value per column); writes when a statement is full.
    bool add(std::span<const SqlValue> row, QString &error);
    bool add(std::initializer_list<SqlValue> row, QString &error)
    {
        return add(std::span(row.begin(), row.end()), error);
    }
    /// Writes the rows still queued.
    bool flush(QString &error);
    /// Forgets the queued rows (a failed batch).
    void discard();
    /// Forgets the queued rows and the statements.
    void reset();

private:
    bool write(sqlite3_stmt *statement, std::size_t firstValue, std::size_t values, QString &error);

    sqlite3 *m_db = nullptr;
    sqlite3_stmt *m_full = nullptr;   ///< rowsPerStatement rows
    sqlite3_stmt *m_single = nullptr; ///< one row, for what is left at the end of a batch
    std::size_t m_columns = 0;
    std::size_t m_rowsPerStatement = 1;
    std::vector<SqlValue> m_values;
    std::vector<char> m_bytes; ///< the queued rows' bytes values
};

} // namespace reloki
