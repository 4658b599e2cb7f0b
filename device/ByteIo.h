#pragma once

#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace reloki::proto {

/// Appends little-endian fixed-size fields to a byte vector.
class ByteWriter {
public:
    explicit ByteWriter(std::vector<std::uint8_t> &out) : m_out(out) {}

    void u8(std::uint8_t v) { m_out.push_back(v); }
    void u16(std::uint16_t v) { put(v, 2); }
    void u32(std::uint32_t v) { put(v, 4); }
    void u64(std::uint64_t v) { put(v, 8); }
    void i16(std::int16_t v) { u16(static_cast<std::uint16_t>(v)); }
    void i32(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
    void f32(float v)
    {
        std::uint32_t bits;
        std::memcpy(&bits, &v, 4);
        u32(bits);
    }
    void f64(double v)
    {
        std::uint64_t bits;
        std::memcpy(&bits, &v, 8);
        u64(bits);
    }
    /// u8 length then the bytes; longer strings are cut at 255 bytes.
    void shortString(std::string_view text)
    {
        const std::size_t n = text.size() > 255 ? 255 : text.size();
        u8(static_cast<std::uint8_t>(n));
        m_out.insert(m_out.end(), text.begin(), text.begin() + static_cast<std::ptrdiff_t>(n));
    }
    void bytes(std::span<const std::uint8_t> data) { m_out.insert(m_out.end(), data.begin(), data.end()); }

private:
    void put(std::uint64_t v, int n)
    {
        for (int i = 0; i < n; ++i)
            m_out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
    }
    std::vector<std::uint8_t> &m_out;
};

/// Reads little-endian fields; any read past the end sets failed() and
/// yields zeros, so a decoder checks once at the end.
class ByteReader {
public:
    explicit ByteReader(std::span<const std::uint8_t> data) : m_data(data) {}

    std::uint8_t u8() { return static_cast<std::uint8_t>(get(1)); }
    std::uint16_t u16() { return static_cast<std::uint16_t>(get(2)); }
    std::uint32_t u32() { return static_cast<std::uint32_t>(get(4)); }
    std::uint64_t u64() { return get(8); }
    std::int16_t i16() { return static_cast<std::int16_t>(u16()); }
    std::int32_t i32() { return static_cast<std::int32_t>(u32()); }
    float f32()
    {
        const std::uint32_t bits = u32();
        float v;
        std::memcpy(&v, &bits, 4);
        return v;
    }
    double f64()
    {
        const std::uint64_t bits = u64();
        double v;
        std::memcpy(&v, &bits, 8);
        return v;
    }
    std::string shortString()
    {
        const std::size_t n = u8();
        if (m_failed || remaining() < n) {
            m_failed = true;
            return {};
        }
        std::string text(reinterpret_cast<const char *>(m_data.data() + m_pos), n);
        m_pos += n;
        return text;
    }
    std::vector<std::uint8_t> rest()
    {
        std::vector<std::uint8_t> out(m_data.begin() + static_cast<std::ptrdiff_t>(m_pos), m_data.end());
        m_pos = m_data.size();
        return out;
    }
    std::size_t remaining() const { return m_data.size() - m_pos; }
    bool failed() const { return m_failed; }
    /// True when every byte was read and nothing ran past the end.
    bool consumedExactly() const { return !m_failed && m_pos == m_data.size(); }

private:
    std::uint64_t get(int n)
    {
        if (m_failed || remaining() < static_cast<std::size_t>(n)) {
            m_failed = true;
            return 0;
        }
        std::uint64_t v = 0;
        for (int i = 0; i < n; ++i)
            v |= static_cast<std::uint64_t>(m_data[m_pos + static_cast<std::size_t>(i)]) << (8 * i);
        m_pos += static_cast<std::size_t>(n);
        return v;
    }
    std::span<const std::uint8_t> m_data;
    std::size_t m_pos = 0;
    bool m_failed = false;
};

} // namespace reloki::proto
