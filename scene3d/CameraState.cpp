#include "CameraState.h"

#include <QDataStream>
#include <QIODevice>

#include <cmath>

namespace reloki {

namespace {

// Magic and version lead the bytes so a layout from a later release, or a
// value that is not a camera at all, is refused instead of misread.
constexpr quint32 kMagic = 0x524c4341; // "RLCA"
constexpr quint16 kVersion = 1;

double dot(const std::array<double, 3> &a, const std::array<double, 3> &b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

bool allFinite(const std::array<double, 3> &v)
{
    return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

} // namespace

bool CameraState::isValid() const
{
    if (!allFinite(position) || !allFinite(focalPoint) || !allFinite(viewUp) || !std::isfinite(viewAngleDeg))
        return false;
    if (viewAngleDeg <= 0.0 || viewAngleDeg >= 180.0)
        return false;
    const std::array<double, 3> direction{focalPoint[0] - position[0], focalPoint[1] - position[1],
                                          focalPoint[2] - position[2]};
    const double distance = std::sqrt(dot(direction, direction));
    const double upLength = std::sqrt(dot(viewUp, viewUp));
    if (distance <= 1e-9 || upLength <= 1e-9)
        return false;
    const double cosine = dot(direction, viewUp) / (distance * upLength);
    return std::abs(cosine) < 1.0 - 1e-9;
}

QByteArray CameraState::toByteArray() const
{
    QByteArray bytes;
    QDataStream out(&bytes, QIODevice::WriteOnly);
    out.setVersion(QDataStream::Qt_6_4);
    out << kMagic << kVersion;
    for (const auto *v : {&position, &focalPoint, &viewUp})
        out << (*v)[0] << (*v)[1] << (*v)[2];
    out << viewAngleDeg;
    return bytes;
}

std::optional<CameraState> CameraState::fromByteArray(const QByteArray &bytes)
{
    QDataStream in(bytes);
    in.setVersion(QDataStream::Qt_6_4);
    quint32 magic = 0;
    quint16 version = 0;
    in >> magic >> version;
    if (in.status() != QDataStream::Ok || magic != kMagic || version != kVersion)
        return std::nullopt;
    CameraState state;
    for (auto *v : {&state.position, &state.focalPoint, &state.viewUp})
        in >> (*v)[0] >> (*v)[1] >> (*v)[2];
    in >> state.viewAngleDeg;
    if (in.status() != QDataStream::Ok || !in.atEnd() || !state.isValid())
        return std::nullopt;
    return state;
}

} // namespace reloki
