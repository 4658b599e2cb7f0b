#include "NeighbourSample.h"

#include "CorrectionTable.h"

namespace reloki {

bool NeighbourSample::boardDisagrees() const
{
    const bool boardOk = boardStatus == proto::BoardBearingStatus::Ok;
    return boardOk != station.hasBearing() || boardMask != station.mask;
}

std::optional<double> NeighbourSample::firstPathGapDb() const
{
    std::array<double, kAntennaCount> rx{};
    std::array<double, kAntennaCount> firstPath{};
    for (std::size_t n = 0; n < kAntennaCount; ++n) {
        rx[n] = rxPowerDbm[n];
        firstPath[n] = firstPathPowerDbm[n];
    }
    return reloki::firstPathGapDb(rx, firstPath);
}

} // namespace reloki
