#include "RowBatch.h"

#include "SqliteErrors.h"

#include <sqlite3.h>

#include <algorithm>
#include <utility>

namespace reloki {

RowBatch::~RowBatch() { reset(); }

bool RowBatch::prepare(sqlite3 *db, const char *table, const std::vector<std::string> &columns, int rowsPerStatement,
                       QString &error)
{
    reset();
    m_db = db;
    if (!m_db) {
        error = QStringLiteral("the SQLite driver gave no connection handle");
        return false;
    }
    m_columns = columns.size();
    m_rowsPerStatement = static_cast<std::size_t>(std::max(1, rowsPerStatement));
    m_values.reserve(m_columns * m_rowsPerStatement);
    std::string head = std::string("INSERT INTO ") + table + " (";
    std::string row = "(";
    for (const std::string &column : columns) {
        const bool first = row.size() == 1;
        head += std::string(first ? "" : ", ") + column;
        row += first ? "?" : ", ?";
    }
    head += ") VALUES ";
    row += ')';
    std::string rows = row;
    for (std::size_t i = 1; i < m_rowsPerStatement; ++i)
        rows += ", " + row;
    for (auto [statement, sql] : {std::pair{&m_full, head + rows}, std::pair{&m_single, head + row}}) {
        if (sqlite3_prepare_v3(m_db, sql.c_str(), static_cast<int>(sql.size()), SQLITE_PREPARE_PERSISTENT, statement,
                               nullptr) != SQLITE_OK) {
            error = describeSqliteError(m_db);
            reset();
            return false;
        }
    }
    return true;
}

bool RowBatch::add(std::span<const SqlValue> row, QString &error)
{
    for (SqlValue value : row) {
        if (value.kind == SqlValue::Kind::Bytes) {
            // The caller's buffer is reused for the next row; keep a copy.
            value.i64 = static_cast<std::int64_t>(m_bytes.size());
            m_bytes.insert(m_bytes.end(), value.data, value.data + value.size);
            value.data = nullptr;
        }
        m_values.push_back(value);
    }
    if (m_values.size() < m_columns * m_rowsPerStatement)
        return true;
    const bool written = write(m_full, 0, m_values.size(), error);
    discard();
    return written;
}

bool RowBatch::flush(QString &error)
{
    bool written = true;
    for (std::size_t first = 0; written && first < m_values.size(); first += m_columns)
        written = write(m_single, first, m_columns, error);
    discard();
    return written;
}

bool RowBatch::write(sqlite3_stmt *statement, std::size_t firstValue, std::size_t values, QString &error)
{
    int status = SQLITE_OK;
    for (std::size_t i = 0; i < values && status == SQLITE_OK; ++i) {
        const SqlValue &value = m_values[firstValue + i];
        const int column = static_cast<int>(i) + 1;
        switch (value.kind) {
        case SqlValue::Kind::Null:
            status = sqlite3_bind_null(statement, column);
            break;
        case SqlValue::Kind::Integer:
            status = sqlite3_bind_int64(statement, column, value.i64);
            break;
        case SqlValue::Kind::Real:
            status = sqlite3_bind_double(statement, column, value.f64);
            break;
        case SqlValue::Kind::StaticText:
            status = sqlite3_bind_text(statement, column, value.data, static_cast<int>(value.size), SQLITE_STATIC);
            break;
        case SqlValue::Kind::Bytes:
            // m_bytes does not change until the statement has run.
            status = sqlite3_bind_blob(statement, column, m_bytes.data() + value.i64, static_cast<int>(value.size),
                                       SQLITE_STATIC);
            break;
        }
    }
    if (status == SQLITE_OK)
        status = sqlite3_step(statement);
    // The message belongs to the failed call; reset would keep only the code.
    if (status != SQLITE_DONE)
        error = describeSqliteError(m_db);
    sqlite3_reset(statement);
    return status == SQLITE_DONE;
}

void RowBatch::discard()
{
    m_values.clear();
    m_bytes.clear();
}

void RowBatch::reset()
{
    discard();
    // Finalized before the connection closes, which refuses while any
    // statement is live.
    for (sqlite3_stmt **statement : {&m_full, &m_single}) {
        sqlite3_finalize(*statement);
        *statement = nullptr;
    }
    m_db = nullptr;
}

} // namespace reloki
