#pragma once

#include <QByteArray>

#include <array>
#include <optional>

namespace reloki {

/// Where the 3D view's camera is, in board-frame metres: enough to put a
/// view back exactly as a saved layout had it. A value type with no VTK in
/// it, so layouts and tests can hold one.
struct CameraState {
    std::array<double, 3> position{0.0, 0.0, 1.0};
    std::array<double, 3> focalPoint{0.0, 0.0, 0.0};
    std::array<double, 3> viewUp{0.0, 1.0, 0.0};
    /// Vertical view angle of the perspective projection, degrees.
    double viewAngleDeg = 30.0;

    /// Finite numbers, a camera not sitting on its focal point, a view-up
    /// not parallel to the viewing direction and a sane view angle.
    bool isValid() const;

    /// A versioned binary form for QSettings.
    QByteArray toByteArray() const;
    /// nullopt for bytes that are not a valid CameraState of a known version.
    static std::optional<CameraState> fromByteArray(const QByteArray &bytes);

    friend bool operator==(const CameraState &, const CameraState &) = default;
};

} // namespace reloki
