#pragma once

#include "ArrayGeometry.h"
#include "BearingEstimator.h"
#include "ParameterSchema.h"
#include "RadioPhysics.h"
#include "RppTiming.h"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace reloki::sim {

/// What the board's parameters mean for its behaviour, derived from the
/// effective values (reboot-required ones as they were at boot).
struct BoardConfig {
    std::uint16_t nodeId = 0;
    SwarmSettings swarm;
    ReceiverSettings receiver;
    ArrayKind arrayKind = ArrayKind::Rta;
    /// The positions the board computes with and reports (metres).
    ArrayGeometry::Positions positionsM{};
    /// Nullopt when the configured positions do not make a valid array.
    std::optional<ArrayGeometry> geometry;
    std::string geometryProblem;
    EstimatorConfig estimator;
    bool sfdCorrection = true;
    int timeoutMs = 50;
    bool rawIq = true;
    bool cirSnapshots = true;
    double lowpassAlpha = 1.0;
    int healthIntervalMs = 1000;
};

/// A board's parameter store, as firmware keeps it: live values (what a
/// get returns), flash (what survives a reboot, written by save) and the
/// values in force since boot for parameters that need a reboot.
class BoardParameters {
public:
    explicit BoardParameters(std::vector<ParameterValue> factoryDefaults);

    /// Schema defaults with this board's id and the array it carries.
    static std::vector<ParameterValue> factoryDefaultsFor(std::uint16_t boardId, ArrayKind array);

    const ParameterSchema &schema() const { return ParameterSchema::board(); }
    std::size_t size() const { return m_live.size(); }
    const ParameterValue &live(std::size_t index) const { return m_live[index]; }
    /// Live, except for reboot-required parameters: the value at boot.
    const ParameterValue &effective(std::size_t index) const;
    std::optional<ParameterValue> live(std::string_view name) const;

    /// Validates with the schema and stores the live value.
    std::optional<ParameterError> set(std::string_view name, const ParameterValue &value);
    /// Stores the live value without validating it: what a faulty board does.
    void setUnchecked(std::size_t index, const ParameterValue &value) { m_live[index] = value; }
    void save() { m_flash = m_live; }
    void resetToDefaults() { m_live = m_factory; }
    /// What a reset does: live values from flash, all in force.
    void boot();
    /// Some reboot-required parameter differs from the value in force.
    bool rebootPending() const;

    BoardConfig config() const;

private:
    const ParameterValue &effective(std::string_view name) const;
    double real(std::string_view name) const;
    std::int32_t integer(std::string_view name) const;
    bool boolean(std::string_view name) const;
    const std::string &enumName(std::string_view name) const;

    std::vector<ParameterValue> m_factory;
    std::vector<ParameterValue> m_flash;
    std::vector<ParameterValue> m_live;
    std::vector<ParameterValue> m_active;
};

} // namespace reloki::sim
