#include "AntennaPairs.h"

namespace reloki {

std::string pairLabel(std::size_t index)
{
    const AntennaPair &pair = kAntennaPairs.at(index);
    return "(" + std::to_string(pair.n + 1) + "," + std::to_string(pair.o + 1) + ")";
}

} // namespace reloki
