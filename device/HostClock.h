#pragma once

#include <QtGlobal>

#include <chrono>

namespace reloki {

/// Host time in microseconds since the Unix epoch, taken where bytes are read.
inline qint64 hostTimeUs()
{
    using namespace std::chrono;
    return duration_cast<microseconds>(system_clock::now().time_since_epoch()).count();
}

} // namespace reloki
