#pragma once

#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace reloki::proto {

/// The length of the well-formed UTF-8 sequence at the start of `text`
/// (RFC 3629: no overlong forms, no surrogates, nothing past U+10FFFF), or
/// 0 when it does not start with one.
inline std::size_t utf8SequenceLength(std::string_view text)
{
    const auto byte = [&text](std::size_t i) { return static_cast<std::uint8_t>(text[i]); };
    const std::uint8_t lead = byte(0);
    if (lead < 0x80)
        return 1;
    std::size_t length = 0;
    std::uint8_t low = 0x80; // the second byte's range, narrowed against overlong forms and surrogates
    std::uint8_t high = 0xBF;
    if (lead >= 0xC2 && lead <= 0xDF) {
        length = 2;
    } else if (lead >= 0xE0 && lead <= 0xEF) {
        length = 3;
        low = lead == 0xE0 ? 0xA0 : 0x80;
        high = lead == 0xED ? 0x9F : 0xBF;
    } else if (lead >= 0xF0 && lead <= 0xF4) {
        length = 4;
        low = lead == 0xF0 ? 0x90 : 0x80;
        high = lead == 0xF4 ? 0x8F : 0xBF;
    } else {
        return 0;
    }
    if (text.size() < length || byte(1) < low || byte(1) > high)
        return 0;
    for (std::size_t i = 2; i < length; ++i)
        if (byte(i) < 0x80 || byte(i) > 0xBF)
            return 0;
    return length;
}

/// `text` as a string may cross the wire (docs/protocol.md, "Strings"):
/// valid UTF-8, each byte that is not part of a well-formed sequence
/// replaced by U+FFFD, and cut after the last whole character within
/// `maxBytes`.
inline std::string wireUtf8(std::string_view text, std::size_t maxBytes = 255)
{
    static constexpr std::string_view kReplacement = "\xEF\xBF\xBD"; // U+FFFD
    std::string out;
    out.reserve(text.size() < maxBytes ? text.size() : maxBytes);
    while (!text.empty()) {
        const std::size_t length = utf8SequenceLength(text);
        const std::string_view character = length ? text.substr(0, length) : kReplacement;
        if (out.size() + character.size() > maxBytes)
            break;
        out.append(character);
        text.remove_prefix(length ? length : 1);
    }
    return out;
}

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
    /// u8 length then the bytes of wireUtf8(text): valid UTF-8, cut at a
    /// character boundary within 255 bytes.
    void shortString(std::string_view text)
    {
        const std::string wire = wireUtf8(text);
        u8(static_cast<std::uint8_t>(wire.size()));
        m_out.insert(m_out.end(), wire.begin(), wire.end());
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
