// The correction table loader (model/CorrectionTable's parseCorrectionJson,
// what `--correction TABLE.json` reads): the fuzzer's bytes as the text of
// a table. A table that loads must write back to a text that loads to the
// same text (what `reloki correction learn` writes, `--correction` reads),
// and give a finite correction and likelihood wherever it is looked up.
#include "AntennaPairs.h"
#include "CorrectionTable.h"
#include "Direction.h"

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>
#include <string_view>

namespace {

void require(bool condition)
{
    if (!condition)
        std::abort();
}

void requireFiniteLookups(const reloki::CorrectionTable &table)
{
    // The poles, the +-180 deg seam, and a direction between nodes.
    const std::array<Eigen::Vector3d, 5> directions = {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, -1),
                                                       Eigen::Vector3d(-1, 1e-9, 0), Eigen::Vector3d(-1, -1e-9, 0),
                                                       Eigen::Vector3d(0.3, -0.5, 0.81)};
    const std::array<double, reloki::kAntennaCount> phases = {0.4, -1.2, 2.9, -3.1};
    for (const Eigen::Vector3d &direction : directions) {
        for (const double error : table.pairErrorAt(direction))
            require(std::isfinite(error) && std::abs(error) <= 3.2);
        for (const std::optional<double> gapDb : {std::optional<double>(), std::optional<double>(4.5)})
            require(std::isfinite(table.negativeLogLikelihood(phases, gapDb, direction.normalized())));
    }
    for (const std::optional<double> gapDb : {std::optional<double>(), std::optional<double>(4.5)}) {
        if (const std::optional<reloki::CorrectionTable::Node> node = table.bestMatchingNode(phases, gapDb)) {
            require(node->direction.allFinite() && std::abs(node->direction.norm() - 1.0) < 1e-9);
            require(std::abs(reloki::radToDeg(reloki::greatCircleAngle(
                        node->direction, reloki::directionFromAzEl(node->azEl.azimuth, node->azEl.elevation)))) < 1e-9);
            for (const double error : node->errorRad)
                require(std::isfinite(error) && std::abs(error) <= 3.2);
        }
    }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    const std::string_view text(reinterpret_cast<const char *>(data), size);
    const reloki::Result<reloki::CorrectionTable> table = reloki::parseCorrectionJson(text);
    if (!table) {
        require(!table.error().empty());
        return 0;
    }
    const std::string written = reloki::formatCorrectionJson(*table);
    const reloki::Result<reloki::CorrectionTable> again = reloki::parseCorrectionJson(written);
    require(again.ok());
    require(reloki::formatCorrectionJson(*again) == written);
    require(again->readingCount() == table->readingCount());
    requireFiniteLookups(*again);
    return 0;
}
