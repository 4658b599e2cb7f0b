#pragma once

#include <cstdint>
#include <initializer_list>

namespace reloki::sim {

/// A small deterministic random generator (xoshiro256**, seeded through
/// splitmix64) with its own uniform and normal draws. The standard
/// library's distributions are implementation-defined, so the simulator
/// uses only these: the same seed gives the same stream on every platform.
class Rng {
public:
    explicit Rng(std::uint64_t seed = 0);

    /// A seed derived from several values (seed, board, sender, sequence...):
    /// lets each event draw from its own stream, so what one event sees does
    /// not depend on how many numbers earlier events consumed.
    static std::uint64_t mix(std::initializer_list<std::uint64_t> values);

    std::uint64_t next();
    /// Uniform in [0, 1).
    double uniform();
    /// Uniform in [lo, hi).
    double uniform(double lo, double hi);
    /// Uniform integer in [lo, hi] (inclusive).
    std::int64_t integer(std::int64_t lo, std::int64_t hi);
    /// Standard normal (Box-Muller, the spare value kept).
    double normal();
    double normal(double mean, double sigma) { return mean + sigma * normal(); }
    bool chance(double probability) { return uniform() < probability; }

private:
    std::uint64_t m_state[4];
    double m_spare = 0.0;
    bool m_haveSpare = false;
};

} // namespace reloki::sim
