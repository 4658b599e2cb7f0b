#include "ConfigChecks.h"

#include "AntennaPairs.h"
#include "ArrayGeometry.h"
#include "Carrier.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <set>

namespace reloki {

namespace {

// Two antennas closer than this are one point (ArrayGeometry's rule).
constexpr double kSamePointM = 1e-6;

using Names = std::set<std::string, std::less<>>;

class Checker {
public:
    explicit Checker(const ParameterValues &values) : m_values(values) {}

    ConfigCheckResult run()
    {
        checkEachValue();
        checkGeometry();
        checkIncidenceModel();
        checkBackoff();
        checkReporting();
        return std::move(m_result);
    }

private:
    void add(ConfigIssueSeverity severity, std::vector<std::string> parameters, std::string message)
    {
        const ParameterSchema &schema = ParameterSchema::board();
        const auto rank = [&schema](const std::string &name) {
            return schema.indexOf(name).value_or(std::numeric_limits<std::size_t>::max());
        };
        std::stable_sort(parameters.begin(), parameters.end(),
                         [&rank](const std::string &a, const std::string &b) { return rank(a) < rank(b); });
        ConfigIssue issue{severity, std::move(parameters), std::move(message)};
        (severity == ConfigIssueSeverity::Error ? m_result.errors : m_result.warnings).push_back(std::move(issue));
    }

    // A group of checks runs only on values that passed their own: a
    // refused value is reported once, not again as a cross-field finding.
    bool allValid(const std::vector<std::string> &names) const
    {
        return std::none_of(names.begin(), names.end(), [this](const std::string &n) { return m_invalid.contains(n); });
    }

    std::optional<double> number(std::string_view name) const
    {
        const std::optional<ParameterValue> value = parameterOrDefault(m_values, name);
        if (!value || std::holds_alternative<bool>(*value))
            return std::nullopt;
        return std::visit([](auto v) { return static_cast<double>(v); }, *value);
    }

    std::optional<bool> flag(std::string_view name) const
    {
        const std::optional<ParameterValue> value = parameterOrDefault(m_values, name);
        if (const auto *b = value ? std::get_if<bool>(&*value) : nullptr)
            return *b;
        return std::nullopt;
    }

    // The enum's name for its current value ("custom", "9").
    std::optional<std::string> enumName(std::string_view name) const
    {
        const ParameterSpec *spec = ParameterSchema::board().find(name);
        const std::optional<ParameterValue> value = parameterOrDefault(m_values, name);
        const auto *index = value ? std::get_if<std::int32_t>(&*value) : nullptr;
        if (!spec || !index || *index < 0 || static_cast<std::size_t>(*index) >= spec->enumValues.size())
            return std::nullopt;
        return spec->enumValues[static_cast<std::size_t>(*index)];
    }

    void checkEachValue()
    {
        const ParameterSchema &schema = ParameterSchema::board();
        for (const auto &[name, value] : m_values) {
            const ParameterSpec *spec = schema.find(name);
            if (!spec) {
                add(ConfigIssueSeverity::Warning, {name},
                    "unknown parameter '" + name + "': not in parameter schema version " +
                        std::to_string(ParameterSchema::kVersion) + ", so nothing uses it");
                continue;
            }
            if (const std::optional<ParameterError> refused = ParameterSchema::validateValue(*spec, value)) {
                m_invalid.insert(name);
                add(ConfigIssueSeverity::Error, {name}, refused->message);
            }
        }
    }

    static std::vector<std::string> positionNames(std::size_t antenna)
    {
        return {antennaPositionParameterName(antenna, 0), antennaPositionParameterName(antenna, 1),
                antennaPositionParameterName(antenna, 2)};
    }

    static std::vector<std::string> allPositionNames()
    {
        std::vector<std::string> names;
        for (std::size_t antenna = 0; antenna < kAntennaCount; ++antenna) {
            for (std::string &name : positionNames(antenna))
                names.push_back(std::move(name));
        }
        return names;
    }

    static std::string millimetres(double metres)
    {
        char text[32];
        std::snprintf(text, sizeof text, "%.2f", metres * 1000.0);
        return text;
    }

    static std::string pointText(const Eigen::Vector3d &metres)
    {
        return "(" + millimetres(metres.x()) + ", " + millimetres(metres.y()) + ", " + millimetres(metres.z()) + ") mm";
    }

    static std::string pairList(const std::vector<std::size_t> &pairs, const ArrayGeometry &geometry)
    {
        std::string text;
        for (std::size_t i = 0; i < pairs.size(); ++i) {
            text += i == 0 ? "" : i + 1 == pairs.size() ? " and " : ", ";
            text += pairLabel(pairs[i]) + " (" +
                    millimetres(geometry.baselineLengths()(static_cast<Eigen::Index>(pairs[i]))) + " mm)";
        }
        return text;
    }

    // The twelve custom positions as a geometry on `carrier`, or the
    // findings that prevent one. `used`: array.kind is custom, so a bad
    // set is an error; otherwise a warning that says they are not used.
    std::optional<ArrayGeometry> customGeometry(const Carrier &carrier, bool used, const std::string &kindName)
    {
        std::vector<std::string> names = allPositionNames();
        names.push_back("array.kind");
        if (!allValid(names))
            return std::nullopt;
        ArrayGeometry::Positions positions;
        for (std::size_t antenna = 0; antenna < kAntennaCount; ++antenna) {
            for (std::size_t axis = 0; axis < 3; ++axis) {
                const std::optional<double> mm = number(antennaPositionParameterName(antenna, axis));
                if (!mm)
                    return std::nullopt;
                positions[antenna](static_cast<Eigen::Index>(axis)) = *mm / 1000.0;
            }
        }
        const ConfigIssueSeverity severity = used ? ConfigIssueSeverity::Error : ConfigIssueSeverity::Warning;
        const std::string context = used ? "" : " (not used while array.kind is " + kindName + ")";
        bool distinct = true;
        for (std::size_t i = 0; i < kAntennaCount; ++i) {
            for (std::size_t j = i + 1; j < kAntennaCount; ++j) {
                if ((positions[i] - positions[j]).norm() >= kSamePointM)
                    continue;
                distinct = false;
                std::vector<std::string> involved = positionNames(i);
                for (std::string &name : positionNames(j))
                    involved.push_back(std::move(name));
                involved.push_back("array.kind");
                const std::string a = std::to_string(i + 1);
                const std::string b = std::to_string(j + 1);
                add(severity, std::move(involved),
                    "array.a" + a + "_*_mm and array.a" + b + "_*_mm: antennas A" + a + " and A" + b + " coincide at " +
                        pointText(positions[i]) + "; the four antennas must be distinct" + context);
            }
        }
        if (!distinct)
            return std::nullopt;
        Result<ArrayGeometry> geometry = ArrayGeometry::fromPositions(positions, carrier);
        if (!geometry) {
            add(severity, std::move(names), "array.a1_x_mm .. array.a4_z_mm: " + geometry.error() + context);
            return std::nullopt;
        }
        return std::move(geometry).value();
    }

    void checkGeometry()
    {
        const std::vector<std::string> basics{"radio.channel", "array.kind", "array.spacing_factor"};
        if (!allValid(basics))
            return;
        const std::optional<std::string> channelName = enumName("radio.channel");
        const std::optional<std::string> kind = enumName("array.kind");
        const std::optional<double> spacing = number("array.spacing_factor");
        if (!channelName || !kind || !spacing)
            return;
        const std::optional<Carrier> carrier = Carrier::forChannel(std::stoi(*channelName));
        if (!carrier)
            return;

        std::vector<std::string> involved{"radio.channel", "array.kind"};
        std::optional<ArrayGeometry> geometry;
        if (*kind == "custom") {
            geometry = customGeometry(*carrier, true, *kind);
            for (std::string &name : allPositionNames())
                involved.push_back(std::move(name));
        } else {
            customGeometry(*carrier, false, *kind);
            Result<ArrayGeometry> derived =
                *kind == "rta" ? ArrayGeometry::rta(*carrier, *spacing) : ArrayGeometry::orthogonal(*carrier, *spacing);
            if (derived)
                geometry = std::move(derived).value();
            involved.push_back("array.spacing_factor");
        }
        if (!geometry)
            return;

        std::vector<std::size_t> ambiguous;
        std::vector<std::size_t> usable;
        ArrayGeometry::PairMatrix usableRows = ArrayGeometry::PairMatrix::Zero();
        for (std::size_t pair = 0; pair < kPairCount; ++pair) {
            if (geometry->isAmbiguous(pair)) {
                ambiguous.push_back(pair);
            } else {
                usable.push_back(pair);
                usableRows.row(static_cast<Eigen::Index>(pair)) = geometry->rows().row(static_cast<Eigen::Index>(pair));
            }
        }
        const std::string halfWavelength =
            "lambda/2 = " + millimetres(carrier->wavelength() / 2.0) + " mm on channel " + *channelName;
        if (!ambiguous.empty()) {
            add(ConfigIssueSeverity::Warning, involved,
                std::string(ambiguous.size() == 1 ? "pair " : "pairs ") + pairList(ambiguous, *geometry) +
                    (ambiguous.size() == 1 ? " is" : " are") + " longer than " + halfWavelength +
                    ": ambiguous (the phase difference wraps), so the board never uses " +
                    (ambiguous.size() == 1 ? "it" : "them") + " (array.kind " + *kind + ")");
        }
        if (numericalRank(usableRows) < 3) {
            const std::string which =
                usable.empty() ? std::string("no pair is")
                               : "only " + pairList(usable, *geometry) + (usable.size() == 1 ? " is" : " are");
            add(ConfigIssueSeverity::Error, std::move(involved),
                which + " shorter than " + halfWavelength +
                    ", and the unambiguous pairs must span 3D: the board could never compute a bearing (array.kind " +
                    *kind + ")");
        }
    }

    void checkIncidenceModel()
    {
        const std::vector<std::string> names{"pdoa.incidence_model", "array.kind", "array.spacing_factor"};
        if (!allValid(names) || enumName("pdoa.incidence_model") != "paper")
            return;
        const std::optional<std::string> kind = enumName("array.kind");
        const std::optional<double> spacing = number("array.spacing_factor");
        if (kind == "custom") {
            add(ConfigIssueSeverity::Warning, {"pdoa.incidence_model", "array.kind"},
                "pdoa.incidence_model paper assumes an rta or orthogonal array with spacing 0.95; array.kind is "
                "custom: exact is the model for any array");
        } else if (spacing && std::abs(*spacing - kDefaultSpacingFactor) > 1e-9) {
            char text[32];
            std::snprintf(text, sizeof text, "%g", *spacing);
            add(ConfigIssueSeverity::Warning, {"pdoa.incidence_model", "array.spacing_factor"},
                std::string("pdoa.incidence_model paper assumes array.spacing_factor 0.95, not ") + text +
                    ": its incidence angles will be off; exact is the model for any spacing");
        }
    }

    void checkBackoff()
    {
        const std::vector<std::string> names{"csma.backoff_min_ms", "csma.backoff_max_ms"};
        const std::optional<double> minimum = number(names[0]);
        const std::optional<double> maximum = number(names[1]);
        if (!allValid(names) || !minimum || !maximum || *minimum <= *maximum)
            return;
        add(ConfigIssueSeverity::Warning, names,
            "csma.backoff_min_ms (" + std::to_string(static_cast<int>(*minimum)) +
                " ms) is above csma.backoff_max_ms (" + std::to_string(static_cast<int>(*maximum)) +
                " ms): the board takes the two in either order");
    }

    void checkReporting()
    {
        if (allValid({"pdoa.sfd_correction"}) && flag("pdoa.sfd_correction") == false)
            add(ConfigIssueSeverity::Warning, {"pdoa.sfd_correction"},
                "pdoa.sfd_correction is off: the board's own bearings use phases still rotated by the SFD angle, "
                "which scrambles them (the station's recomputation is not affected)");
        if (allValid({"report.raw_iq"}) && flag("report.raw_iq") == false)
            add(ConfigIssueSeverity::Warning, {"report.raw_iq"},
                "report.raw_iq is off: the board sends no I/Q, so the station can neither recompute its bearings "
                "nor calibrate it");
    }

    const ParameterValues &m_values;
    Names m_invalid;
    ConfigCheckResult m_result;
};

} // namespace

bool ConfigIssue::involves(std::string_view name) const
{
    return std::find(parameters.begin(), parameters.end(), name) != parameters.end();
}

ConfigCheckResult checkConfig(const ParameterValues &values) { return Checker(values).run(); }

bool ConfigRequestCheck::refused() const
{
    return std::any_of(issues.begin(), issues.end(),
                       [](const ConfigRequestIssue &issue) { return issue.finding == ConfigRequestFinding::Refusing; });
}

ConfigRequestCheck checkConfigRequest(const ParameterValues &board, const ParameterValues &requested)
{
    ParameterValues merged = board;
    for (const auto &[name, value] : requested)
        merged[name] = value;
    ConfigCheckResult result = checkConfig(merged);
    const auto touched = [&requested](const ConfigIssue &issue) {
        return std::any_of(requested.begin(), requested.end(),
                           [&issue](const auto &write) { return issue.involves(write.first); });
    };
    ConfigRequestCheck check;
    for (ConfigIssue &issue : result.errors) {
        const ConfigRequestFinding finding =
            touched(issue) ? ConfigRequestFinding::Refusing : ConfigRequestFinding::PreExisting;
        check.issues.push_back({finding, std::move(issue)});
    }
    for (ConfigIssue &issue : result.warnings) {
        if (touched(issue))
            check.issues.push_back({ConfigRequestFinding::Warning, std::move(issue)});
    }
    return check;
}

} // namespace reloki
