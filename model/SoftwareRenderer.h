#pragma once

#include <algorithm>
#include <array>
#include <cctype>
#include <string>
#include <string_view>

namespace reloki {

/// Whether an OpenGL renderer string (GL_RENDERER) names a rasteriser that
/// draws on the CPU: Mesa's llvmpipe and softpipe, SwiftShader, or one that
/// says "software". There every pixel composed or sampled costs CPU time,
/// so the views draw with less OpenGL (docs/performance.md).
inline bool isSoftwareRendererName(std::string_view renderer)
{
    std::string lower(renderer);
    std::transform(lower.begin(), lower.end(), lower.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    constexpr std::array<std::string_view, 4> kSoftware{"llvmpipe", "softpipe", "software", "swiftshader"};
    return std::any_of(kSoftware.begin(), kSoftware.end(),
                       [&](std::string_view name) { return lower.find(name) != std::string::npos; });
}

} // namespace reloki
