#pragma once

#include <optional>

namespace reloki {

/// The UWB carrier of one radio channel: frequency, wavelength and wave
/// number k = 2 pi / lambda.
struct Carrier {
    static constexpr double kSpeedOfLight = 299'792'458.0; // m/s

    int channel = 5;
    double frequencyHz = 6489.6e6;

    double wavelength() const { return kSpeedOfLight / frequencyHz; }
    double wavenumber() const;

    /// Channel 5 (DW1000, 6489.6 MHz) and channel 9 (DW3000 class,
    /// 7987.2 MHz); nullopt for any other channel.
    static std::optional<Carrier> forChannel(int channel);
};

} // namespace reloki
