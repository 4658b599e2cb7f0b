#include "SessionReaderCsv.h"

#include "Angles.h"
#include "BearingEstimator.h"
#include "EstimateCsv.h"
#include "SessionSweep.h"
#include "SwarmCsv.h"

namespace reloki {

namespace {

constexpr std::size_t kExportedAntennas = 4;

void appendField(std::string &line, const std::optional<double> &value)
{
    line += ',';
    if (value)
        line += formatNumber(*value);
}

template <typename Integer>
void appendField(std::string &line, const std::optional<Integer> &value)
{
    line += ',';
    if (value)
        line += std::to_string(*value);
}

std::string maskText(int mask)
{
    BearingEstimate estimate;
    estimate.mask = static_cast<std::uint8_t>(mask);
    return estimate.maskString();
}

std::optional<double> degrees(const std::optional<double> &radians)
{
    if (!radians)
        return std::nullopt;
    return radToDeg(*radians);
}

} // namespace

std::string measurementExportHeader()
{
    std::string header = "host_time_s,device_time_us,board_id,neighbour_id,range_m";
    for (std::size_t n = 1; n <= kExportedAntennas; ++n) {
        const std::string a = ",a" + std::to_string(n) + "_";
        header += a + "i" + a + "q" + a + "sfd_angle_deg,phi" + std::to_string(n) + "_deg" + a + "first_path_index" +
                  a + "first_path_power_dbm" + a + "rx_power_dbm";
    }
    return header;
}

std::string formatHostTimeS(qint64 hostUs)
{
    const bool negative = hostUs < 0;
    const unsigned long long magnitude =
        negative ? 0ull - static_cast<unsigned long long>(hostUs) : static_cast<unsigned long long>(hostUs);
    std::string text = (negative ? "-" : "") + std::to_string(magnitude / 1'000'000);
    std::string fraction = std::to_string(magnitude % 1'000'000);
    fraction.insert(0, 6 - fraction.size(), '0');
    while (!fraction.empty() && fraction.back() == '0')
        fraction.pop_back();
    if (!fraction.empty())
        text += '.' + fraction;
    return text;
}

std::string formatEstimateCsv(const SessionEstimate &row)
{
    std::string line = formatHostTimeS(row.hostUs);
    appendField(line, std::optional<qint64>(row.deviceUs));
    appendField(line, std::optional<int>(row.boardId));
    appendField(line, std::optional<int>(row.neighbourId));
    for (const std::optional<double> *value : {&row.rangeM, &row.xM, &row.yM, &row.zM, &row.azDeg, &row.elDeg})
        appendField(line, *value);
    line += ',' + maskText(row.mask) + ',' + row.status + ',' + row.source;
    return line;
}

std::string formatMeasurementCsv(const SessionMeasurement &row)
{
    std::string line = formatHostTimeS(row.hostUs);
    appendField(line, std::optional<qint64>(row.deviceUs));
    appendField(line, row.boardId);
    appendField(line, row.neighbourId);
    appendField(line, row.rangeM);
    for (std::size_t n = 0; n < kExportedAntennas; ++n) {
        if (n >= row.antennas.size()) {
            line.append(7, ',');
            continue;
        }
        const SessionAntenna &a = row.antennas[n];
        appendField(line, std::optional<int>(a.i));
        appendField(line, std::optional<int>(a.q));
        appendField(line, degrees(a.sfdAngleRad));
        appendField(line, degrees(a.phaseRad));
        appendField(line, std::optional<int>(a.firstPathIndex));
        appendField(line, a.firstPathPowerDbm);
        appendField(line, a.rxPowerDbm);
    }
    return line;
}

std::string formatSweepCsv(const SessionMarker &marker)
{
    std::string line = formatHostTimeS(marker.hostUs);
    appendField(line, marker.boardId);
    appendField(line, marker.cellIndex);
    appendField(line, marker.trueRangeM);
    appendField(line, marker.panDeg);
    appendField(line, marker.tiltDeg);
    return line;
}

std::optional<SessionCsvExport> sessionCsvExportFromName(std::string_view name)
{
    if (name == "estimates")
        return SessionCsvExport::Estimates;
    if (name == "measurements")
        return SessionCsvExport::Measurements;
    if (name == "sweep")
        return SessionCsvExport::SweepReadings;
    if (name == "swarm")
        return SessionCsvExport::SwarmPoses;
    return std::nullopt;
}

std::string_view sessionCsvRowsName(SessionCsvExport kind)
{
    switch (kind) {
    case SessionCsvExport::Measurements:
        return "RPP measurements";
    case SessionCsvExport::SweepReadings:
        return "sweep reading estimates";
    case SessionCsvExport::SwarmPoses:
        return "swarm poses";
    case SessionCsvExport::Estimates:
        break;
    }
    return "estimates";
}

Result<qint64> exportSessionCsv(SessionReader &reader, SessionCsvExport kind,
                                const std::function<void(const std::string &)> &writeLine)
{
    qint64 rows = 0;
    const auto write = [&](const std::string &line) {
        writeLine(line);
        ++rows;
        return true;
    };
    std::optional<Error> error;
    switch (kind) {
    case SessionCsvExport::Estimates:
        writeLine(std::string(kEstimateExportHeader));
        error = reader.forEachEstimate([&](const SessionEstimate &row) { return write(formatEstimateCsv(row)); });
        break;
    case SessionCsvExport::Measurements:
        writeLine(measurementExportHeader());
        error =
            reader.forEachMeasurement([&](const SessionMeasurement &row) { return write(formatMeasurementCsv(row)); });
        break;
    case SessionCsvExport::SweepReadings:
        writeLine(std::string(kSweepReadingExportHeader));
        return exportSweepReadings(reader, writeLine);
    case SessionCsvExport::SwarmPoses:
        writeLine(std::string(kSwarmCsvHeader));
        error = reader.forEachSwarmPose([&](const SessionSwarmPose &row) { return write(formatSwarmRow(row.pose)); });
        break;
    }
    if (error)
        return *error;
    return rows;
}

} // namespace reloki
