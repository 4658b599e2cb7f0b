#include "NeighbourSample.h"

namespace reloki {

bool NeighbourSample::boardDisagrees() const
{
    const bool boardOk = boardStatus == proto::BoardBearingStatus::Ok;
    return boardOk != station.hasBearing() || boardMask != station.mask;
}

} // namespace reloki
