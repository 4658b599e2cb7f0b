#include "SimOptions.h"

#include "CliCommon.h"

#include <optional>
#include <string>

namespace reloki::cli {

namespace {

struct Range3 {
    double lo, hi, step;
};

std::optional<Range3> parseRange(const QString &text)
{
    const QStringList parts = text.split(QLatin1Char(':'));
    if (parts.size() != 3)
        return std::nullopt;
    const std::optional<double> lo = parseFiniteNumber(parts[0]);
    const std::optional<double> hi = parseFiniteNumber(parts[1]);
    const std::optional<double> step = parseFiniteNumber(parts[2]);
    if (!lo || !hi || !step)
        return std::nullopt;
    return Range3{*lo, *hi, *step};
}

QString misbehaviourNames()
{
    QStringList names;
    for (const sim::Misbehaviour misbehaviour : sim::allMisbehaviours())
        names.append(QString::fromUtf8(sim::misbehaviourName(misbehaviour).data(),
                                       static_cast<qsizetype>(sim::misbehaviourName(misbehaviour).size())));
    return names.join(QStringLiteral(", "));
}

} // namespace

QCommandLineOption SimOptions::seedOption()
{
    return QCommandLineOption(QStringLiteral("seed"), QStringLiteral("Seed of the whole simulation (default 1)."),
                              QStringLiteral("N"), QStringLiteral("1"));
}

QCommandLineOption SimOptions::agentsOption()
{
    return QCommandLineOption(QStringLiteral("agents"),
                              QStringLiteral("Boards in the paper scenario, the static receiver included (default 3)."),
                              QStringLiteral("N"), QStringLiteral("3"));
}

QCommandLineOption SimOptions::arrayOption()
{
    return QCommandLineOption(QStringLiteral("array"), QStringLiteral("The boards' antenna array (default rta)."),
                              QStringLiteral("rta|orthogonal"), QStringLiteral("rta"));
}

SimOptions::SimOptions()
    : m_scenario(QStringLiteral("scenario"), QStringLiteral("paper-3agents (default) or sweep."),
                 QStringLiteral("paper-3agents|sweep"), QStringLiteral("paper-3agents")),
      m_agents(agentsOption()), m_array(arrayOption()), m_seed(seedOption()),
      m_boardSeed(QStringLiteral("board-seed"),
                  QStringLiteral("Seed of the boards themselves: their distortion field and cable delays (default: the "
                                 "--seed). Runs with another --seed and the same --board-seed are the same boards."),
                  QStringLiteral("N")),
      m_readings(QStringLiteral("readings"), QStringLiteral("Sweep: readings per cell (default 50)."),
                 QStringLiteral("N")),
      m_pan(QStringLiteral("pan"), QStringLiteral("Sweep: pan grid in deg (default -180:180:15)."),
            QStringLiteral("MIN:MAX:STEP")),
      m_tilt(QStringLiteral("tilt"), QStringLiteral("Sweep: tilt grid in deg (default -90:90:15)."),
             QStringLiteral("MIN:MAX:STEP")),
      m_range(QStringLiteral("range"), QStringLiteral("Sweep: range grid in m (default 1.5:7.5:1)."),
              QStringLiteral("MIN:MAX:STEP")),
      m_rigBoard(
          QStringLiteral("rig-board"),
          QStringLiteral("Sweep: the rig carries board N's hardware (distortion field, cable and antenna delays) "
                         "as the paper scenario with the same --board-seed has it; the rig still answers as "
                         "board 1 (default: its own)."),
          QStringLiteral("N")),
      m_garbageRate(QStringLiteral("garbage-rate"),
                    QStringLiteral("Share of the bytes sent that are random garbage bursts."), QStringLiteral("R"),
                    QStringLiteral("0")),
      m_bitflipRate(QStringLiteral("bitflip-rate"), QStringLiteral("Probability that any one bit sent is flipped."),
                    QStringLiteral("R"), QStringLiteral("0")),
      m_dropRate(QStringLiteral("drop-rate"), QStringLiteral("Share of frames never sent."), QStringLiteral("R"),
                 QStringLiteral("0")),
      m_hostDropRate(QStringLiteral("host-drop-rate"),
                     QStringLiteral("Share of the host's frames the board never receives."), QStringLiteral("R"),
                     QStringLiteral("0")),
      m_rebootEvery(QStringLiteral("reboot-every"), QStringLiteral("Watchdog reset every S seconds."),
                    QStringLiteral("S")),
      m_unplugEvery(QStringLiteral("unplug-every"),
                    QStringLiteral("Unplug the port every S seconds (with --unplug-for)."), QStringLiteral("S")),
      m_unplugFor(QStringLiteral("unplug-for"),
                  QStringLiteral("Keep it unplugged S seconds; it comes back as a new tty."), QStringLiteral("S")),
      m_stallAfter(QStringLiteral("stall-after"), QStringLiteral("Stop reading host writes after S seconds."),
                   QStringLiteral("S")),
      m_stallFor(QStringLiteral("stall-for"),
                 QStringLiteral("Resume reading after S seconds of stall (default: never)."), QStringLiteral("S")),
      m_misbehave(
          QStringLiteral("misbehave"),
          QStringLiteral("Break a rule of docs/protocol.md on purpose (repeatable): %1.").arg(misbehaviourNames()),
          QStringLiteral("NAME"))
{}

std::array<const QCommandLineOption *, 19> SimOptions::all() const
{
    return {&m_scenario, &m_agents,       &m_array,       &m_seed,        &m_boardSeed, &m_garbageRate, &m_bitflipRate,
            &m_dropRate, &m_hostDropRate, &m_rebootEvery, &m_unplugEvery, &m_unplugFor, &m_stallAfter,  &m_stallFor,
            &m_readings, &m_pan,          &m_tilt,        &m_range,       &m_rigBoard};
}

void SimOptions::addTo(QCommandLineParser &parser) const
{
    for (const QCommandLineOption *option : all())
        parser.addOption(*option);
}

std::optional<std::string> SimOptions::firstGiven(const QCommandLineParser &parser) const
{
    for (const QCommandLineOption *option : all()) {
        if (parser.isSet(*option))
            return "--" + option->names().first().toStdString();
    }
    return std::nullopt;
}

Result<sim::ScenarioConfig> SimOptions::scenario(const QCommandLineParser &parser) const
{
    sim::ScenarioConfig scenario;
    const QString scenarioName = parser.value(m_scenario).trimmed();
    const std::optional<sim::ScenarioKind> kind = sim::scenarioFromName(scenarioName.toStdString());
    if (!kind)
        return Error{"--scenario must be paper-3agents or sweep, got '" + scenarioName.toStdString() + "'"};
    scenario.kind = *kind;

    if (parser.isSet(m_agents)) {
        if (scenario.kind != sim::ScenarioKind::PaperAgents)
            return Error{std::string(
                "--agents applies to the paper-3agents scenario only (a sweep has one rig and one source)")};
        bool ok = false;
        const int agents = parser.value(m_agents).trimmed().toInt(&ok);
        if (!ok || agents < 2 || agents > sim::ScenarioConfig::kMaxAgents)
            return Error{"--agents must be a whole number within 2.." +
                         std::to_string(sim::ScenarioConfig::kMaxAgents) + ", got '" +
                         parser.value(m_agents).toStdString() + "'"};
        scenario.agents = agents;
    }

    const QString array = parser.value(m_array).trimmed();
    const std::optional<ArrayKind> arrayKind = builtInArrayKind(array.toStdString());
    if (!arrayKind)
        return Error{"--array must be rta or orthogonal, got '" + array.toStdString() + "'"};
    scenario.array = *arrayKind;

    bool seedOk = false;
    scenario.seed = parser.value(m_seed).trimmed().toULongLong(&seedOk);
    if (!seedOk)
        return Error{"--seed must be a whole number >= 0, got '" + parser.value(m_seed).toStdString() + "'"};
    if (parser.isSet(m_boardSeed)) {
        bool boardSeedOk = false;
        scenario.boardSeed = parser.value(m_boardSeed).trimmed().toULongLong(&boardSeedOk);
        if (!boardSeedOk)
            return Error{"--board-seed must be a whole number >= 0, got '" + parser.value(m_boardSeed).toStdString() +
                         "'"};
    }

    const bool sweep = scenario.kind == sim::ScenarioKind::Sweep;
    for (const QCommandLineOption *option : {&m_readings, &m_pan, &m_tilt, &m_range, &m_rigBoard}) {
        if (parser.isSet(*option) && !sweep)
            return Error{"--" + option->names().first().toStdString() + " applies to the sweep scenario only"};
    }
    if (parser.isSet(m_readings)) {
        bool ok = false;
        scenario.sweep.readingsPerCell = parser.value(m_readings).trimmed().toInt(&ok);
        if (!ok || scenario.sweep.readingsPerCell < 1 || scenario.sweep.readingsPerCell > 65535)
            return Error{"--readings must be a whole number within 1..65535, got '" +
                         parser.value(m_readings).toStdString() + "'"};
    }
    if (parser.isSet(m_rigBoard)) {
        bool ok = false;
        const int board = parser.value(m_rigBoard).trimmed().toInt(&ok);
        if (!ok || board < 1 || board > sim::ScenarioConfig::kMaxAgents)
            return Error{"--rig-board must be a whole number within 1.." +
                         std::to_string(sim::ScenarioConfig::kMaxAgents) + ", got '" +
                         parser.value(m_rigBoard).toStdString() + "'"};
        scenario.rigHardwareOf = static_cast<std::uint16_t>(board);
    }
    auto grid = [&](const QCommandLineOption &option, double &lo, double &hi,
                    double &step) -> std::optional<std::string> {
        if (!parser.isSet(option))
            return std::nullopt;
        const std::optional<Range3> range = parseRange(parser.value(option));
        if (!range || !(range->step > 0.0) || range->hi < range->lo)
            return "--" + option.names().first().toStdString() +
                   " takes MIN:MAX:STEP with MIN <= MAX and STEP > 0, got '" + parser.value(option).toStdString() + "'";
        lo = range->lo;
        hi = range->hi;
        step = range->step;
        return std::nullopt;
    };
    sim::SweepGrid &g = scenario.sweep;
    if (auto e = grid(m_pan, g.panMinDeg, g.panMaxDeg, g.panStepDeg))
        return Error{*e};
    if (auto e = grid(m_tilt, g.tiltMinDeg, g.tiltMaxDeg, g.tiltStepDeg))
        return Error{*e};
    if (g.tiltMinDeg < -90.0 || g.tiltMaxDeg > 90.0)
        return Error{std::string("--tilt must stay within -90..90 deg")};
    if (auto e = grid(m_range, g.rangeMinM, g.rangeMaxM, g.rangeStepM))
        return Error{*e};
    if (g.rangeMinM <= 0.0)
        return Error{std::string("--range must be positive")};
    if (const std::optional<std::string> problem = scenario.problem())
        return Error{*problem};
    return scenario;
}

Result<sim::ScenarioConfig> SimOptions::scenarioOf(const QStringList &options)
{
    QCommandLineParser parser;
    const SimOptions simOptions;
    simOptions.addTo(parser);
    if (!parser.parse(QStringList{QStringLiteral("reloki")} + options))
        return Error{parser.errorText().toStdString()};
    return simOptions.scenario(parser);
}

Result<sim::FaultConfig> SimOptions::faults(const QCommandLineParser &parser) const
{
    struct NumberOption {
        const QCommandLineOption *option;
        double *target;
        bool positive;
    };
    sim::FaultConfig faults;
    for (const NumberOption &n :
         {NumberOption{&m_garbageRate, &faults.garbageRate, false},
          NumberOption{&m_bitflipRate, &faults.bitflipRate, false}, NumberOption{&m_dropRate, &faults.dropRate, false},
          NumberOption{&m_hostDropRate, &faults.hostDropRate, false},
          NumberOption{&m_rebootEvery, &faults.rebootEveryS, true},
          NumberOption{&m_unplugEvery, &faults.unplugEveryS, true},
          NumberOption{&m_unplugFor, &faults.unplugForS, true}, NumberOption{&m_stallAfter, &faults.stallAfterS, true},
          NumberOption{&m_stallFor, &faults.stallForS, true}}) {
        if (!parser.isSet(*n.option))
            continue;
        const Result<double> value = readNumberOption(parser, *n.option, n.positive);
        if (!value)
            return Error{value.error()};
        *n.target = *value;
    }
    if (const std::optional<std::string> problem = faults.problem())
        return Error{*problem};
    return faults;
}

void SimOptions::addMisbehaviourOptionTo(QCommandLineParser &parser) const { parser.addOption(m_misbehave); }

Result<std::vector<sim::Misbehaviour>> SimOptions::misbehaviours(const QCommandLineParser &parser) const
{
    std::vector<sim::Misbehaviour> misbehaviours;
    for (const QString &name : parser.values(m_misbehave)) {
        const std::optional<sim::Misbehaviour> misbehaviour = sim::misbehaviourFromName(name.trimmed().toStdString());
        if (!misbehaviour)
            return Error{"--misbehave must be one of " + misbehaviourNames().toStdString() + ", got '" +
                         name.toStdString() + "'"};
        misbehaviours.push_back(*misbehaviour);
    }
    return misbehaviours;
}

} // namespace reloki::cli
