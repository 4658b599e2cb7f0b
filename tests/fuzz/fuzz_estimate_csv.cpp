// The CSV input of `reloki estimate` (model/EstimateCsv): the fuzzer's
// bytes as the input stream, estimated with the command's defaults (the
// regular tetrahedron on channel 5, the exact incidence model). Every
// data row gives exactly one output row, read or bad_input.
#include "ArrayGeometry.h"
#include "BearingEstimator.h"
#include "Carrier.h"
#include "EstimateCsv.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <sstream>
#include <string>

namespace {

void require(bool condition)
{
    if (!condition)
        std::abort();
}

const reloki::BearingEstimator &estimator()
{
    static const reloki::BearingEstimator instance = [] {
        const std::optional<reloki::Carrier> carrier = reloki::Carrier::forChannel(5);
        require(carrier.has_value());
        const reloki::Result<reloki::ArrayGeometry> geometry = reloki::ArrayGeometry::rta(*carrier);
        require(geometry.ok());
        return reloki::BearingEstimator(*geometry, reloki::EstimatorConfig{});
    }();
    return instance;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    std::istringstream input(std::string(reinterpret_cast<const char *>(data), size));
    std::ostringstream output;
    std::ostringstream diagnostics;
    const reloki::EstimateRunSummary summary = reloki::runEstimateCsv(input, output, diagnostics, estimator());
    require(summary.badRows <= summary.rows);
    const std::string out = output.str();
    const auto lines = static_cast<std::size_t>(std::count(out.begin(), out.end(), '\n'));
    if (summary.headerError) {
        require(summary.rows == 0 && !diagnostics.str().empty());
    } else {
        require(lines == summary.rows + 1); // the header, then one line per row
        require((summary.badRows > 0) == !diagnostics.str().empty());
    }
    return 0;
}
