#include "FaultInjector.h"

#include "Frame.h"

#include <cmath>
#include <limits>

namespace reloki::sim {

namespace {

constexpr double kUsPerS = 1e6;

std::uint64_t toUs(double s) { return static_cast<std::uint64_t>(std::llround(s * kUsPerS)); }

} // namespace

bool FaultConfig::any() const
{
    return garbageRate > 0 || bitflipRate > 0 || dropRate > 0 || hostDropRate > 0 || rebootEveryS > 0 ||
           stallAfterS > 0 || unplugEveryS > 0;
}

std::optional<std::string> FaultConfig::problem() const
{
    auto share = [](double v, const char *name) -> std::optional<std::string> {
        if (!std::isfinite(v) || v < 0.0 || v >= 1.0)
            return std::string(name) + " must be a share in [0, 1), got " + std::to_string(v);
        return std::nullopt;
    };
    if (auto p = share(garbageRate, "--garbage-rate"))
        return p;
    if (auto p = share(bitflipRate, "--bitflip-rate"))
        return p;
    if (auto p = share(dropRate, "--drop-rate"))
        return p;
    if (auto p = share(hostDropRate, "--host-drop-rate"))
        return p;
    auto time = [](double v, const char *name) -> std::optional<std::string> {
        if (!std::isfinite(v) || v < 0.0 || v > 1e6)
            return std::string(name) + " must be a number of seconds >= 0, got " + std::to_string(v);
        return std::nullopt;
    };
    for (const auto &[value, name] :
         {std::pair{rebootEveryS, "--reboot-every"}, std::pair{stallAfterS, "--stall-after"},
          std::pair{stallForS, "--stall-for"}, std::pair{unplugEveryS, "--unplug-every"},
          std::pair{unplugForS, "--unplug-for"}}) {
        if (auto p = time(value, name))
            return p;
    }
    if ((unplugEveryS > 0) != (unplugForS > 0))
        return std::string("--unplug-every and --unplug-for go together");
    if (unplugEveryS > 0 && unplugForS >= unplugEveryS)
        return std::string("--unplug-for must be shorter than --unplug-every");
    if (stallForS > 0 && stallAfterS <= 0)
        return std::string("--stall-for needs --stall-after");
    return std::nullopt;
}

FaultInjector::FaultInjector(const FaultConfig &config, std::uint64_t seed)
    : m_config(config), m_rng(Rng::mix({seed, 0x4641554C54ull /* "FAULT" */})),
      m_hostRng(Rng::mix({seed, 0x484F5354ull /* "HOST" */}))
{
    if (m_config.bitflipRate > 0.0)
        m_bitsUntilFlip = drawFlipGap();
    m_nextBurstBytes = static_cast<std::size_t>(m_rng.integer(1, 2 * kMeanBurstBytes - 1));
}

void FaultInjector::appendGarbageBurst(std::vector<std::uint8_t> &out, std::size_t length)
{
    const std::size_t start = out.size();
    for (std::size_t i = 0; i < length; ++i)
        out.push_back(static_cast<std::uint8_t>(m_rng.next()));
    // Now and then the garbage looks like the start of a frame, as a
    // torn frame does, to exercise the decoder's CRC and length checks.
    if (length >= 4 && m_rng.chance(0.125)) {
        out[start] = proto::kSync0;
        out[start + 1] = proto::kSync1;
    }
    ++m_counters.garbageBursts;
    m_counters.garbageBytes += length;
}

std::uint64_t FaultInjector::drawFlipGap()
{
    // Geometric gaps between flips: one draw per flip, not one per bit.
    const double u = 1.0 - m_rng.uniform(); // (0, 1]
    const double g = std::floor(std::log(u) / std::log1p(-m_config.bitflipRate));
    return g >= 1e18 ? std::numeric_limits<std::uint64_t>::max() / 2 : static_cast<std::uint64_t>(g);
}

void FaultInjector::flipBits(std::vector<std::uint8_t> &out, std::size_t from)
{
    const double p = m_config.bitflipRate;
    if (p <= 0.0)
        return;
    std::uint64_t bit = 0;
    const std::uint64_t bits = static_cast<std::uint64_t>(out.size() - from) * 8u;
    for (;;) {
        if (m_bitsUntilFlip >= bits - bit) {
            m_bitsUntilFlip -= bits - bit;
            return;
        }
        bit += m_bitsUntilFlip;
        out[from + bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
        ++m_counters.bitsFlipped;
        ++bit;
        m_bitsUntilFlip = drawFlipGap();
    }
}

void FaultInjector::process(std::span<const std::uint8_t> frames, std::vector<std::uint8_t> &out)
{
    const std::size_t start = out.size();
    const double garbagePerByte =
        m_config.garbageRate > 0.0 ? m_config.garbageRate / (1.0 - m_config.garbageRate) : 0.0;
    std::size_t pos = 0;
    while (pos < frames.size()) {
        std::size_t length = frames.size() - pos;
        if (length >= proto::kHeaderBytes && frames[pos] == proto::kSync0 && frames[pos + 1] == proto::kSync1) {
            const std::size_t payload = frames[pos + 2] | static_cast<std::size_t>(frames[pos + 3]) << 8;
            length = std::min(length, proto::kHeaderBytes + payload + proto::kCrcBytes);
        }
        const std::span<const std::uint8_t> frame = frames.subspan(pos, length);
        pos += length;
        ++m_counters.framesIn;

        // Garbage accrues with the frame bytes (garbagePerByte each, so that
        // garbage makes garbageRate of the output); a burst of random length
        // goes in between frames once enough has accrued.
        if (garbagePerByte > 0.0) {
            m_garbageCredit += garbagePerByte * static_cast<double>(frame.size());
            while (m_garbageCredit >= static_cast<double>(m_nextBurstBytes)) {
                m_garbageCredit -= static_cast<double>(m_nextBurstBytes);
                appendGarbageBurst(out, m_nextBurstBytes);
                m_nextBurstBytes = static_cast<std::size_t>(m_rng.integer(1, 2 * kMeanBurstBytes - 1));
            }
        }

        if (m_config.dropRate > 0.0 && m_rng.chance(m_config.dropRate)) {
            ++m_counters.framesDropped;
            continue;
        }
        out.insert(out.end(), frame.begin(), frame.end());
        m_counters.frameBytesOut += frame.size();
    }
    flipBits(out, start);
    m_counters.bytesOut += out.size() - start;
}

void FaultInjector::processHost(std::span<const std::uint8_t> bytes, std::vector<std::uint8_t> &out)
{
    if (m_config.hostDropRate <= 0.0) {
        out.insert(out.end(), bytes.begin(), bytes.end());
        return;
    }
    m_hostPending.insert(m_hostPending.end(), bytes.begin(), bytes.end());
    const std::vector<std::uint8_t> &pending = m_hostPending;
    std::size_t pos = 0;
    while (pos < pending.size()) {
        const std::size_t available = pending.size() - pos;
        const bool syncSoFar = pending[pos] == proto::kSync0 && (available < 2 || pending[pos + 1] == proto::kSync1);
        if (!syncSoFar) {
            out.push_back(pending[pos++]);
            continue;
        }
        if (available < proto::kHeaderBytes)
            break; // the rest of the header is still on its way
        const std::size_t payload = pending[pos + 2] | static_cast<std::size_t>(pending[pos + 3]) << 8;
        if (payload > proto::kMaxPayloadBytes) {
            out.push_back(pending[pos++]); // not a frame: the board's decoder deals with it
            continue;
        }
        const std::size_t length = proto::kHeaderBytes + payload + proto::kCrcBytes;
        if (available < length)
            break;
        ++m_counters.hostFramesIn;
        if (m_hostRng.chance(m_config.hostDropRate))
            ++m_counters.hostFramesDropped;
        else
            out.insert(out.end(), pending.begin() + static_cast<std::ptrdiff_t>(pos),
                       pending.begin() + static_cast<std::ptrdiff_t>(pos + length));
        pos += length;
    }
    m_hostPending.erase(m_hostPending.begin(), m_hostPending.begin() + static_cast<std::ptrdiff_t>(pos));
}

int FaultInjector::rebootsDue(std::uint64_t simTimeUs)
{
    if (m_config.rebootEveryS <= 0.0 || simTimeUs <= m_rebootCheckedUs)
        return 0;
    const std::uint64_t every = std::max<std::uint64_t>(1, toUs(m_config.rebootEveryS));
    const int due = static_cast<int>(simTimeUs / every - m_rebootCheckedUs / every);
    m_rebootCheckedUs = simTimeUs;
    return due;
}

bool FaultInjector::stalled(std::uint64_t simTimeUs) const
{
    if (m_config.stallAfterS <= 0.0 || simTimeUs < toUs(m_config.stallAfterS))
        return false;
    return m_config.stallForS <= 0.0 || simTimeUs < toUs(m_config.stallAfterS + m_config.stallForS);
}

bool FaultInjector::unplugged(std::uint64_t simTimeUs) const
{
    if (m_config.unplugEveryS <= 0.0)
        return false;
    const std::uint64_t every = std::max<std::uint64_t>(1, toUs(m_config.unplugEveryS));
    return simTimeUs >= every && simTimeUs % every < toUs(m_config.unplugForS);
}

std::uint64_t FaultInjector::replugAtUs(std::uint64_t simTimeUs) const
{
    if (!unplugged(simTimeUs))
        return simTimeUs;
    const std::uint64_t every = std::max<std::uint64_t>(1, toUs(m_config.unplugEveryS));
    return simTimeUs / every * every + toUs(m_config.unplugForS);
}

} // namespace reloki::sim
