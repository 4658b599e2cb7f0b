#include "BoardParameters.h"

#include "Angles.h"
#include "Carrier.h"

#include <cstdlib>
#include <stdexcept>

namespace reloki::sim {

namespace {

int enumNumber(const std::string &name)
{
    // "110k", "850k", "6.8M", "64", "9": numbers with an SI suffix.
    const double value = std::strtod(name.c_str(), nullptr);
    if (!name.empty() && name.back() == 'M')
        return static_cast<int>(value * 1000.0);
    return static_cast<int>(value);
}

} // namespace

BoardParameters::BoardParameters(std::vector<ParameterValue> factoryDefaults)
    : m_factory(std::move(factoryDefaults)), m_flash(m_factory), m_live(m_factory), m_active(m_factory)
{
    if (m_factory.size() != schema().size())
        throw std::invalid_argument("BoardParameters: one default per schema parameter is needed");
}

std::vector<ParameterValue> BoardParameters::factoryDefaultsFor(std::uint16_t boardId, ArrayKind array)
{
    const ParameterSchema &schema = ParameterSchema::board();
    std::vector<ParameterValue> values = schema.defaultValues();
    values[*schema.indexOf("board.node_id")] = static_cast<std::int32_t>(boardId);
    values[*schema.indexOf("array.kind")] = static_cast<std::int32_t>(array == ArrayKind::Orthogonal ? 1 : 0);
    return values;
}

const ParameterValue &BoardParameters::effective(std::size_t index) const
{
    return schema().at(index).rebootRequired ? m_active[index] : m_live[index];
}

const ParameterValue &BoardParameters::effective(std::string_view name) const
{
    return effective(*schema().indexOf(name));
}

std::optional<ParameterValue> BoardParameters::live(std::string_view name) const
{
    const std::optional<std::size_t> index = schema().indexOf(name);
    if (!index)
        return std::nullopt;
    return m_live[*index];
}

std::optional<ParameterError> BoardParameters::set(std::string_view name, const ParameterValue &value)
{
    if (std::optional<ParameterError> error = schema().validate(name, value))
        return error;
    const std::size_t index = *schema().indexOf(name);
    m_live[index] = value;
    return std::nullopt;
}

void BoardParameters::boot()
{
    m_live = m_flash;
    m_active = m_live;
}

bool BoardParameters::rebootPending() const
{
    for (std::size_t i = 0; i < m_live.size(); ++i) {
        if (schema().at(i).rebootRequired && m_live[i] != m_active[i])
            return true;
    }
    return false;
}

double BoardParameters::real(std::string_view name) const { return std::get<double>(effective(name)); }
std::int32_t BoardParameters::integer(std::string_view name) const { return std::get<std::int32_t>(effective(name)); }
bool BoardParameters::boolean(std::string_view name) const { return std::get<bool>(effective(name)); }

const std::string &BoardParameters::enumName(std::string_view name) const
{
    const ParameterSpec &spec = *schema().find(name);
    return spec.enumValues[static_cast<std::size_t>(std::get<std::int32_t>(effective(name)))];
}

BoardConfig BoardParameters::config() const
{
    BoardConfig c;
    c.nodeId = static_cast<std::uint16_t>(integer("board.node_id"));
    c.healthIntervalMs = integer("board.health_interval_ms");

    c.swarm.channel = enumNumber(enumName("radio.channel"));
    c.swarm.prfMhz = enumNumber(enumName("radio.prf_mhz"));
    c.swarm.dataRateKbps = enumNumber(enumName("radio.data_rate"));
    c.swarm.preambleSymbols = enumNumber(enumName("radio.preamble_length"));
    c.swarm.packetSizeBytes = integer("rpp.packet_size_bytes");
    c.swarm.backoffMinMs = integer("csma.backoff_min_ms");
    c.swarm.backoffMaxMs = integer("csma.backoff_max_ms");

    const Carrier carrier = *Carrier::forChannel(c.swarm.channel);
    c.receiver.carrier = carrier;
    c.receiver.swarm = c.swarm;
    c.receiver.txAntenna = std::get<std::int32_t>(effective("array.tx_antenna"));
    c.receiver.antennaDelayDtu = integer("twr.antenna_delay");
    c.receiver.rangeOffsetM = real("twr.range_offset_m");

    const std::string &kind = enumName("array.kind");
    const double edge = real("array.spacing_factor") * carrier.wavelength() / 2.0;
    if (kind == "rta") {
        c.arrayKind = ArrayKind::Rta;
        c.positionsM = ArrayGeometry::rtaPositions(edge);
    } else if (kind == "orthogonal") {
        c.arrayKind = ArrayKind::Orthogonal;
        c.positionsM = ArrayGeometry::orthogonalPositions(edge);
    } else {
        c.arrayKind = ArrayKind::Custom;
        for (std::size_t n = 0; n < kAntennaCount; ++n)
            for (std::size_t axis = 0; axis < 3; ++axis)
                c.positionsM[n](static_cast<Eigen::Index>(axis)) = real(antennaPositionParameterName(n, axis)) / 1000.0;
    }
    Result<ArrayGeometry> geometry = ArrayGeometry::fromPositions(c.positionsM, carrier, c.arrayKind);
    if (geometry)
        c.geometry = *geometry;
    else
        c.geometryProblem = geometry.error();

    c.estimator.thresholdRad = degToRad(real("pdoa.threshold_deg"));
    for (std::size_t pair = 0; pair < kPairCount; ++pair)
        c.estimator.biasRad[pair] = degToRad(real(biasParameterName(pair)));
    c.estimator.incidence = enumName("pdoa.incidence_model") == "paper" ? IncidenceModel::Paper : IncidenceModel::Exact;
    c.sfdCorrection = boolean("pdoa.sfd_correction");
    c.timeoutMs = integer("rpp.timeout_ms");
    c.rawIq = boolean("report.raw_iq");
    c.cirSnapshots = boolean("report.cir_snapshots");
    c.lowpassAlpha = real("filter.lowpass_alpha");
    return c;
}

} // namespace reloki::sim
