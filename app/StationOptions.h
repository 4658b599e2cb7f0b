#pragma once

#include "FoxgloveAddress.h"
#include "StationBenchLoad.h"

#include <QString>
#include <QStringList>

#include <optional>

namespace reloki {

/// The command line of reloki-station, parsed and checked:
/// `reloki-station [--simulate | --port PORT... | --replay FILE.db
///  [--config FILE.json] [--method exact|paper]] [--foxglove [ADDR:]PORT]
///  [--layout FILE] [--screenshot FILE] [--quit-after S]`, or
/// `reloki-station --bench [--neighbours N] [--rate HZ] [--boards B]
///  [--duration S] [--json]`, or `reloki-station --bench --replay FILE.db
///  [--json]`.
struct StationOptions {
    /// Seconds a --screenshot run waits when --quit-after is not given.
    static constexpr double kDefaultScreenshotDelayS = 2.0;

    /// The longest trail the 3D view draws (seconds).
    static constexpr double kMaxTrailS = 120.0;

    /// `--bench`: the load the window is measured under.
    using Bench = StationBenchLoad;

    bool simulate = false;
    QStringList ports;
    /// `--replay`: a session recording played through the pipeline instead
    /// of live boards (checked to exist here; opened by the program).
    QString replayFile;
    /// With --replay: the station re-estimates with a board config file's
    /// parameters (`--config`) and an incidence model (`--method`), shown
    /// beside the recorded board estimates (empty: the recorded ones).
    QString reestimateConfig;
    QString reestimateMethod;
    /// With --replay: a direction-dependent correction table (`--correction`)
    /// around the station's estimates (empty: none).
    QString reestimateCorrection;
    /// `--foxglove`: the boards served live to Foxglove from the start
    /// (View > Serve to Foxglove… otherwise).
    std::optional<FoxgloveAddress> foxglove;
    QString layoutFile;
    QString screenshotFile;
    std::optional<double> quitAfterSeconds;
    std::optional<Bench> bench;
    /// `--bench --replay`: the window replays the recording as fast as
    /// possible into its live views and reports its resident memory.
    struct ReplayBench {
        static constexpr int kMaxPasses = 100;
        int passes = 1;    ///< times the recording is replayed, end to end
        bool json = false; ///< one JSON object on the last line
    };
    std::optional<ReplayBench> replayBench;

    /// The station runs on the simulated board set: asked for, or neither
    /// a port nor a recording.
    bool simulated() const { return simulate || (ports.isEmpty() && replayFile.isEmpty()); }
    bool replaying() const { return !replayFile.isEmpty(); }

    enum class Action { Run, ShowHelp, ShowVersion, Fail };
    struct Parsed;

    /// Parses `arguments` (program name first, as QCoreApplication gives
    /// them). Never exits: help, version and errors come back as text.
    static Parsed parse(const QStringList &arguments);
};

struct StationOptions::Parsed {
    Action action = Action::Run;
    StationOptions options;
    /// Help or version text for stdout, or the error for stderr.
    QString text;
};

} // namespace reloki
