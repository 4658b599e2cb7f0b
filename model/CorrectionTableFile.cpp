// The correction table's file (docs/file-formats.md, "Correction table"):
// JSON of format versions 1 to 3, read and written whole.

#include "CorrectionTable.h"

#include "Angles.h"
#include "ArrayFile.h"
#include "Carrier.h"
#include "EstimateCsv.h"
#include "JsonDepth.h"

#include <nlohmann/json.hpp>

#include <cmath>

namespace reloki {

namespace {

/// A board's antennas are within 200 mm of its origin on each axis (the
/// range of array.a1_x_mm .. a4_z_mm); beyond that, k b . u can overflow.
constexpr double kMaxAntennaCoordinateM = 0.2;
constexpr std::string_view kFormatName = "reloki-correction-table";
/// A board_info's USB serial is a short string; anything longer is no serial.
constexpr std::size_t kMaxUsbSerialChars = 128;

} // namespace

std::string formatCorrectionJson(const CorrectionTable &table)
{
    const CorrectionTarget &target = table.target();
    std::string out = "{\n";
    out += "  \"format\": \"" + std::string(kFormatName) + "\",\n";
    out += "  \"format_version\": " + std::to_string(kCorrectionFormatVersion) + ",\n";
    out += "  \"array\": {\n    \"kind\": \"" + std::string(arrayKindName(target.kind)) + "\",\n    \"positions_m\": [";
    for (std::size_t n = 0; n < kAntennaCount; ++n) {
        const Eigen::Vector3d &p = target.positionsM[n];
        out += std::string(n ? ", " : "") + "[" + formatNumber(p.x()) + ", " + formatNumber(p.y()) + ", " +
               formatNumber(p.z()) + "]";
    }
    out += "]\n  },\n";
    out += "  \"channel\": " + std::to_string(target.channel) + ",\n";
    if (const std::optional<CorrectionBoard> &board = table.board())
        out += "  \"board\": {\"id\": " + std::to_string(board->id) +
               ", \"usb_serial\": " + nlohmann::json(board->usbSerial).dump() + "},\n";
    out += "  \"carrier_hz\": " + formatNumber(target.frequencyHz) + ",\n";
    out += "  \"grid\": {\"step_deg\": " + formatNumber(table.stepDeg()) +
           ", \"min_readings\": " + std::to_string(table.minReadings()) + "},\n";
    out += "  \"pairs\": [";
    for (std::size_t pair = 0; pair < kPairCount; ++pair)
        out += std::string(pair ? ", " : "") + "\"" + pairLabel(pair) + "\"";
    out += "],\n  \"cells\": [";
    bool first = true;
    for (int row = 0; row < table.rows(); ++row) {
        for (int column = 0; column < (table.isPole(row) ? 1 : table.columns()); ++column) {
            const CorrectionCell &cell = table.cell(row, column);
            if (cell.readings == 0)
                continue;
            out += std::string(first ? "" : ",") + "\n    {\"el_deg\": " + formatNumber(table.elevationDeg(row)) +
                   ", \"az_deg\": " + formatNumber(table.isPole(row) ? 0.0 : table.azimuthDeg(column)) +
                   ", \"n\": " + std::to_string(cell.readings) + ", \"error_deg\": [";
            for (std::size_t pair = 0; pair < kPairCount; ++pair) {
                // 1e-4 deg: far below any phase noise, and the file stays readable.
                const double deg = std::round(radToDeg(cell.errorRad[pair]) * 1e4) / 1e4;
                out += std::string(pair ? ", " : "") + formatNumber(deg);
            }
            out += "], \"spread_deg\": [";
            for (std::size_t pair = 0; pair < kPairCount; ++pair) {
                const double deg = std::round(radToDeg(cell.spreadRad[pair]) * 1e4) / 1e4;
                out += std::string(pair ? ", " : "") + formatNumber(deg);
            }
            out += "]";
            if (cell.gapReadings > 0)
                out += ", \"first_path_gap_db\": {\"n\": " + std::to_string(cell.gapReadings) +
                       ", \"mean\": " + formatNumber(std::round(cell.gapMeanDb * 1e4) / 1e4) +
                       ", \"sd\": " + formatNumber(std::round(cell.gapSdDb * 1e4) / 1e4) + "}";
            out += "}";
            first = false;
        }
    }
    out += "\n  ]\n}\n";
    return out;
}

namespace {

Result<double> numberAt(const nlohmann::json &object, const char *key, const std::string &where)
{
    const auto it = object.find(key);
    if (it == object.end())
        return Error{where + "missing \"" + key + "\""};
    if (!it->is_number() || !std::isfinite(it->get<double>()))
        return Error{where + "\"" + key + "\" must be a number, got " + it->dump()};
    return it->get<double>();
}

Result<int> integerAt(const nlohmann::json &object, const char *key, const std::string &where, int lo, int hi)
{
    const auto it = object.find(key);
    if (it == object.end())
        return Error{where + "missing \"" + key + "\""};
    const bool inRange = !it->is_number_integer()   ? false
                         : it->is_number_unsigned() ? it->get<std::uint64_t>() <= static_cast<std::uint64_t>(hi) &&
                                                          static_cast<std::int64_t>(it->get<std::uint64_t>()) >= lo
                                                    : it->get<std::int64_t>() >= lo && it->get<std::int64_t>() <= hi;
    if (!inRange)
        return Error{where + "\"" + key + "\" must be an integer " + std::to_string(lo) + ".." + std::to_string(hi) +
                     ", got " + it->dump()};
    return static_cast<int>(it->get<std::int64_t>());
}

Result<CorrectionTarget> targetOf(const nlohmann::json &document)
{
    CorrectionTarget target;
    const auto array = document.find("array");
    if (array == document.end() || !array->is_object())
        return Error{"missing the \"array\" object (its kind and positions_m)"};
    const auto kind = array->find("kind");
    if (kind == array->end() || !kind->is_string() || !arrayKindFromName(kind->get<std::string>()))
        return Error{"array.kind must be \"rta\", \"orthogonal\" or \"custom\", got " +
                     (kind == array->end() ? std::string("nothing") : kind->dump())};
    target.kind = *arrayKindFromName(kind->get<std::string>());
    const auto positions = array->find("positions_m");
    if (positions == array->end() || !positions->is_array() || positions->size() != kAntennaCount)
        return Error{"array.positions_m must hold four [x, y, z] positions in metres"};
    for (std::size_t n = 0; n < kAntennaCount; ++n) {
        const nlohmann::json &point = (*positions)[n];
        if (!point.is_array() || point.size() != 3)
            return Error{"array.positions_m[" + std::to_string(n) + "] must be [x, y, z]"};
        for (std::size_t axis = 0; axis < 3; ++axis) {
            if (!point[axis].is_number() || !std::isfinite(point[axis].get<double>()))
                return Error{"array.positions_m[" + std::to_string(n) + "] holds a value that is not a number"};
            if (std::abs(point[axis].get<double>()) > kMaxAntennaCoordinateM)
                return Error{"array.positions_m[" + std::to_string(n) + "] holds " +
                             formatNumber(point[axis].get<double>()) + " m, beyond a board's +-" +
                             formatNumber(kMaxAntennaCoordinateM) + " m"};
            target.positionsM[n](static_cast<Eigen::Index>(axis)) = point[axis].get<double>();
        }
    }
    Result<int> channel = integerAt(document, "channel", "", 0, 255);
    if (!channel)
        return Error{channel.error()};
    const std::optional<Carrier> carrier = Carrier::forChannel(*channel);
    if (!carrier)
        return Error{"\"channel\" must be 5 or 9, got " + std::to_string(*channel)};
    target.channel = *channel;
    target.frequencyHz = carrier->frequencyHz;
    if (Result<double> hz = numberAt(document, "carrier_hz", ""); !hz)
        return Error{hz.error()};
    else if (std::abs(*hz - carrier->frequencyHz) >= 1.0)
        return Error{"\"carrier_hz\" " + formatNumber(*hz) + " is not channel " + std::to_string(*channel) + "'s " +
                     formatNumber(carrier->frequencyHz)};
    return target;
}

/// The "board" object: the board a table was learned on (format version 3).
Result<CorrectionBoard> boardOf(const nlohmann::json &board)
{
    if (!board.is_object())
        return Error{"\"board\" must be an object with id and usb_serial"};
    Result<int> id = integerAt(board, "id", "board: ", 0, 65535);
    if (!id)
        return Error{id.error()};
    const auto serial = board.find("usb_serial");
    if (serial == board.end() || !serial->is_string() || serial->get<std::string>().size() > kMaxUsbSerialChars)
        return Error{"board: \"usb_serial\" must be a string of at most " + std::to_string(kMaxUsbSerialChars) +
                     " characters" + (serial == board.end() ? std::string() : ", got " + serial->dump())};
    return CorrectionBoard{*id, serial->get<std::string>()};
}

/// A cell entry's values: n and error_deg, and from format version 2
/// spread_deg and first_path_gap_db. `where` names the entry in errors.
Result<CorrectionCell> cellValuesOf(const nlohmann::json &entry, const std::string &where, int version)
{
    Result<int> n = integerAt(entry, "n", where, 0, 1'000'000'000);
    if (!n)
        return Error{n.error()};
    const auto errors = entry.find("error_deg");
    if (errors == entry.end() || !errors->is_array() || errors->size() != kPairCount)
        return Error{where + "\"error_deg\" must hold six numbers, one per pair"};
    CorrectionCell cell;
    cell.readings = *n;
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        const nlohmann::json &value = (*errors)[pair];
        if (!value.is_number() || !std::isfinite(value.get<double>()) || std::abs(value.get<double>()) > 180.0)
            return Error{where + "error_deg[" + std::to_string(pair) + "] (pair " + pairLabel(pair) +
                         ") must be a number within -180..180, got " + value.dump()};
        cell.errorRad[pair] = degToRad(value.get<double>());
    }
    if (version >= 2) {
        const auto spreads = entry.find("spread_deg");
        if (spreads == entry.end() || !spreads->is_array() || spreads->size() != kPairCount)
            return Error{where + "\"spread_deg\" must hold six numbers, one per pair"};
        for (std::size_t pair = 0; pair < kPairCount; ++pair) {
            const nlohmann::json &value = (*spreads)[pair];
            if (!value.is_number() || !std::isfinite(value.get<double>()) || value.get<double>() < 0.0 ||
                value.get<double>() > 360.0)
                return Error{where + "spread_deg[" + std::to_string(pair) + "] (pair " + pairLabel(pair) +
                             ") must be a number within 0..360, got " + value.dump()};
            cell.spreadRad[pair] = degToRad(value.get<double>());
        }
        if (const auto gap = entry.find("first_path_gap_db"); gap != entry.end()) {
            const std::string gapWhere = where + "first_path_gap_db: ";
            if (!gap->is_object())
                return Error{gapWhere + "must be an object with n, mean and sd"};
            Result<int> gapReadings = integerAt(*gap, "n", gapWhere, 0, 1'000'000'000);
            Result<double> mean = numberAt(*gap, "mean", gapWhere);
            Result<double> sd = numberAt(*gap, "sd", gapWhere);
            if (!gapReadings || !mean || !sd)
                return Error{!gapReadings ? gapReadings.error() : !mean ? mean.error() : sd.error()};
            if (std::abs(*mean) > 200.0 || *sd < 0.0 || *sd > 200.0)
                return Error{gapWhere + "mean must be within -200..200 dB and sd within 0..200 dB, got " +
                             formatNumber(*mean) + " and " + formatNumber(*sd)};
            cell.gapReadings = *gapReadings;
            cell.gapMeanDb = *mean;
            cell.gapSdDb = *sd;
        }
    }
    return cell;
}

} // namespace

Result<CorrectionTable> parseCorrectionJson(std::string_view text)
{
    Result<nlohmann::json> parsed = parseJsonDocument(text, "correction table");
    if (!parsed)
        return Error{parsed.error()};
    const nlohmann::json &document = *parsed;
    if (!document.is_object())
        return Error{"expected a JSON object (a correction table), got " + std::string(document.type_name())};
    const auto format = document.find("format");
    if (format == document.end() || *format != kFormatName)
        return Error{"not a correction table: \"format\" must be \"" + std::string(kFormatName) + "\", got " +
                     (format == document.end() ? std::string("nothing") : format->dump())};
    Result<int> version = integerAt(document, "format_version", "", 0, 1'000'000);
    if (!version)
        return Error{version.error()};
    if (*version < 1 || *version > kCorrectionFormatVersion)
        return Error{"the table has format version " + std::to_string(*version) +
                     "; this station reads versions 1 to " + std::to_string(kCorrectionFormatVersion)};
    Result<CorrectionTarget> target = targetOf(document);
    if (!target)
        return Error{target.error()};
    const auto grid = document.find("grid");
    if (grid == document.end() || !grid->is_object())
        return Error{"missing the \"grid\" object (step_deg, min_readings)"};
    Result<double> step = numberAt(*grid, "step_deg", "grid: ");
    if (!step)
        return Error{step.error()};
    Result<int> minReadings = integerAt(*grid, "min_readings", "grid: ", 1, 1'000'000'000);
    if (!minReadings)
        return Error{minReadings.error()};
    Result<CorrectionTable> made = CorrectionTable::empty(*target, *step, *minReadings);
    if (!made)
        return Error{"grid: " + made.error()};
    CorrectionTable &table = made.value();
    if (const auto board = document.find("board"); board != document.end()) {
        Result<CorrectionBoard> named = boardOf(*board);
        if (!named)
            return Error{named.error()};
        table.setBoard(*named);
    }

    const auto cells = document.find("cells");
    if (cells == document.end() || !cells->is_array())
        return Error{"missing the \"cells\" list"};
    std::vector<bool> seen(static_cast<std::size_t>(table.rows()) * static_cast<std::size_t>(table.columns()), false);
    for (std::size_t i = 0; i < cells->size(); ++i) {
        const nlohmann::json &entry = (*cells)[i];
        const std::string where = "cells[" + std::to_string(i) + "]: ";
        if (!entry.is_object())
            return Error{where + "must be an object with el_deg, az_deg, n and error_deg"};
        Result<double> el = numberAt(entry, "el_deg", where);
        Result<double> az = numberAt(entry, "az_deg", where);
        if (!el || !az)
            return Error{!el ? el.error() : az.error()};
        const double rowPosition = (*el + 90.0) / table.stepDeg();
        const double columnPosition = (*az + 180.0) / table.stepDeg();
        if (std::abs(rowPosition - std::round(rowPosition)) > 1e-6 || rowPosition < -1e-6 ||
            rowPosition > table.rows() - 1 + 1e-6 || std::abs(columnPosition - std::round(columnPosition)) > 1e-6 ||
            columnPosition < -1e-6 || columnPosition > table.columns() + 1e-6)
            return Error{where + "(el " + formatNumber(*el) + ", az " + formatNumber(*az) +
                         ") deg is not a node of the " + formatNumber(table.stepDeg()) + " deg grid"};
        const int row = static_cast<int>(std::lround(rowPosition));
        const int column = static_cast<int>(std::lround(columnPosition)) % table.columns();
        const std::size_t node = table.nodeIndex(row, column);
        if (seen[node])
            return Error{where + "(el " + formatNumber(*el) + ", az " + formatNumber(*az) + ") deg appears twice"};
        seen[node] = true;
        Result<CorrectionCell> cell = cellValuesOf(entry, where, *version);
        if (!cell)
            return Error{cell.error()};
        table.setCell(row, column, *cell);
    }
    return made;
}

Result<CorrectionTable> loadCorrectionFile(const std::string &path)
{
    Result<std::string> text = readTextFile(path, kMaxCorrectionFileBytes);
    if (!text)
        return Error{text.error()};
    Result<CorrectionTable> table = parseCorrectionJson(*text);
    if (!table)
        return Error{path + ": " + table.error()};
    return table;
}

std::optional<Error> saveCorrectionFile(const CorrectionTable &table, const std::string &path, const OutputRules &rules)
{
    return writeWholeFile(path, formatCorrectionJson(table), rules);
}

} // namespace reloki
