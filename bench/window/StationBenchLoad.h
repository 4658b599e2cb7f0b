#pragma once

namespace reloki {

/// `reloki-station --bench`: the window on simulated boards under a load
/// far beyond one radio channel, measured for `durationS` and reported.
struct StationBenchLoad {
    int neighbours = 16;     ///< agents every board hears
    double rateHz = 50.0;    ///< RPPs per second from each of them
    int boards = 1;          ///< boards the station is connected to
    double durationS = 20.0; ///< measured seconds, after the warm-up
    /// The 3D view's trails; measuring starts once they are this long.
    double trailS = 60.0;
    bool json = false; ///< one JSON object on the last line
};

} // namespace reloki
