#pragma once

#include <QString>
#include <QStringList>

#include <optional>

namespace reloki {

/// The command line of reloki-station, parsed and checked:
/// `reloki-station [--simulate] [--port PORT]... [--layout FILE]
///  [--screenshot FILE] [--quit-after S]`.
struct StationOptions {
    /// Seconds a --screenshot run waits when --quit-after is not given.
    static constexpr double kDefaultScreenshotDelayS = 2.0;

    bool simulate = false;
    QStringList ports;
    QString layoutFile;
    QString screenshotFile;
    std::optional<double> quitAfterSeconds;

    /// The station runs on the simulated board set: asked for, or no port.
    bool simulated() const { return simulate || ports.isEmpty(); }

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
