#include "MeasurementModel.h"

namespace reloki {

std::array<double, kAntennaCount> idealPhasesOfArrival(const ArrayGeometry &geometry, const Eigen::Vector3d &unit,
                                                       double commonPhaseRad)
{
    const double k = geometry.carrier().wavenumber();
    std::array<double, kAntennaCount> phases{};
    for (std::size_t n = 0; n < kAntennaCount; ++n)
        phases[n] = k * geometry.positions()[n].dot(unit) + commonPhaseRad;
    return phases;
}

} // namespace reloki
