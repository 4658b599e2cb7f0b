#pragma once

// Random protocol values for the firmware library's tests: numbers across
// their whole range and strings that exercise the page's string rule
// (multi-byte characters, invalid bytes, more than 255 bytes).

#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>

namespace reloki::firmware_test {

class RandomValues {
public:
    explicit RandomValues(std::uint32_t seed) : m_rng(seed) {}

    template <typename T>
    T integer()
    {
        std::uniform_int_distribution<std::int64_t> d(std::numeric_limits<T>::min(), std::numeric_limits<T>::max());
        return static_cast<T>(d(m_rng));
    }
    std::uint64_t u64() { return std::uniform_int_distribution<std::uint64_t>()(m_rng); }
    int below(int n) { return std::uniform_int_distribution<int>(0, n - 1)(m_rng); }
    bool chance(int oneIn) { return below(oneIn) == 0; }

    /// A finite float: mostly ordinary magnitudes, sometimes any finite bit pattern.
    float finiteFloat()
    {
        if (!chance(4))
            return std::uniform_real_distribution<float>(-1.0e4f, 1.0e4f)(m_rng);
        for (;;) {
            const std::uint32_t bits = integer<std::uint32_t>();
            float v;
            std::memcpy(&v, &bits, 4);
            if (v == v && v - v == 0.0f)
                return v;
        }
    }
    double finiteDouble()
    {
        if (!chance(4))
            return std::uniform_real_distribution<double>(-1.0e6, 1.0e6)(m_rng);
        for (;;) {
            const std::uint64_t bits = u64();
            double v;
            std::memcpy(&v, &bits, 8);
            if (v == v && v - v == 0.0)
                return v;
        }
    }

    /// 0..maxBytes bytes: ASCII, two- to four-byte characters, and now and
    /// then a byte that is not well-formed UTF-8.
    std::string text(std::size_t maxBytes = 400)
    {
        static const char *const kPieces[] = {
            "a",    "Z",   "0", " ", ".", "\xC3\xA9", "\xCE\xBB", "\xE2\x82\xAC", "\xE6\x97\xA5", "\xF0\x9F\x93\xA1",
            "\x00", "\x7F"};
        static const char kInvalid[] = {'\x80', '\xBF', '\xC0', '\xC1', '\xE0', '\xED', '\xF4', '\xF5', '\xFF'};
        const std::size_t target = static_cast<std::size_t>(below(static_cast<int>(maxBytes) + 1));
        std::string out;
        while (out.size() < target) {
            if (chance(10)) {
                out += kInvalid[below(sizeof kInvalid)];
            } else {
                const int piece = below(std::size(kPieces));
                out += piece == 10 ? std::string(1, '\0') : std::string(kPieces[piece]);
            }
        }
        return out;
    }

    std::mt19937 &engine() { return m_rng; }

private:
    std::mt19937 m_rng;
};

} // namespace reloki::firmware_test
