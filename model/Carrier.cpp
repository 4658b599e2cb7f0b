#include "Carrier.h"

#include "Angles.h"

namespace reloki {

double Carrier::wavenumber() const { return 2.0 * kPi / wavelength(); }

std::optional<Carrier> Carrier::forChannel(int channel)
{
    switch (channel) {
    case 5:
        return Carrier{5, 6489.6e6};
    case 9:
        return Carrier{9, 7987.2e6};
    default:
        return std::nullopt;
    }
}

} // namespace reloki
