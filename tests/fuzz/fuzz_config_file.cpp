// The board config file loader (model/ConfigFile): the fuzzer's bytes as
// the text of a config file. A file that loads must write back to a text
// that loads to the same file (what `reloki config get` writes, `apply`
// reads), and diff against itself as unchanged.
#include "ConfigFile.h"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

namespace {

void require(bool condition)
{
    if (!condition)
        std::abort();
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    const std::string_view text(reinterpret_cast<const char *>(data), size);
    const reloki::Result<reloki::ConfigFile> file = reloki::parseConfigJson(text);
    if (!file) {
        require(!file.error().empty());
        return 0;
    }
    const std::string written = reloki::formatConfigJson(*file);
    const reloki::Result<reloki::ConfigFile> again = reloki::parseConfigJson(written);
    require(again.ok());
    require(reloki::formatConfigJson(*again) == written);
    require(!reloki::diffConfigFiles(*again, *again).anyDifference());
    (void)reloki::diffConfig(file->parameters, *again);
    return 0;
}
