// The board parameter schema: the table itself, validation messages,
// formatting and parsing.
#include "AntennaPairs.h"
#include "ArrayGeometry.h"
#include "Carrier.h"
#include "ParameterSchema.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

using namespace reloki;

namespace {

const ParameterSchema &schema() { return ParameterSchema::board(); }

std::string messageFor(std::string_view name, const ParameterValue &value)
{
    const std::optional<ParameterError> error = schema().validate(name, value);
    return error ? error->message : std::string("(accepted)");
}

} // namespace

TEST(ParameterSchema, NamesAreUniqueDottedAndGroupedByTheirPrefix)
{
    std::set<std::string> names;
    for (const ParameterSpec &spec : schema().parameters()) {
        EXPECT_TRUE(names.insert(spec.name).second) << spec.name;
        const std::size_t dot = spec.name.find('.');
        ASSERT_NE(dot, std::string::npos) << spec.name;
        EXPECT_EQ(spec.group, spec.name.substr(0, dot));
        EXPECT_FALSE(spec.description.empty()) << spec.name;
        EXPECT_EQ(schema().find(spec.name), &spec);
    }
    EXPECT_EQ(schema().find("no.such_parameter"), nullptr);
}

TEST(ParameterSchema, EveryDefaultIsValidAndOfTheWireTypeOfItsParameter)
{
    for (const ParameterSpec &spec : schema().parameters()) {
        EXPECT_EQ(spec.defaultValue.index(), spec.wireIndex()) << spec.name;
        EXPECT_FALSE(ParameterSchema::validateValue(spec, spec.defaultValue)) << spec.name;
        if (spec.type == ParameterType::Enum) {
            EXPECT_GE(spec.enumValues.size(), 2u) << spec.name;
        } else {
            EXPECT_TRUE(spec.enumValues.empty()) << spec.name;
        }
    }
    EXPECT_EQ(schema().defaultValues().size(), schema().size());
}

TEST(ParameterSchema, HoldsTheBoardsParameters)
{
    struct Expected {
        const char *name;
        ParameterType type;
    };
    for (const Expected &e :
         {Expected{"board.node_id", ParameterType::Int},  {"radio.channel", ParameterType::Enum},
          {"radio.prf_mhz", ParameterType::Enum},         {"radio.data_rate", ParameterType::Enum},
          {"radio.preamble_length", ParameterType::Enum}, {"array.kind", ParameterType::Enum},
          {"array.spacing_factor", ParameterType::Real},  {"array.tx_antenna", ParameterType::Enum},
          {"pdoa.threshold_deg", ParameterType::Real},    {"pdoa.incidence_model", ParameterType::Enum},
          {"pdoa.sfd_correction", ParameterType::Bool},   {"twr.antenna_delay", ParameterType::Int},
          {"twr.range_offset_m", ParameterType::Real},    {"rpp.packet_size_bytes", ParameterType::Int},
          {"rpp.timeout_ms", ParameterType::Int},         {"csma.backoff_min_ms", ParameterType::Int},
          {"csma.backoff_max_ms", ParameterType::Int},    {"report.raw_iq", ParameterType::Bool},
          {"report.cir_snapshots", ParameterType::Bool},  {"filter.lowpass_alpha", ParameterType::Real}}) {
        const ParameterSpec *spec = schema().find(e.name);
        ASSERT_NE(spec, nullptr) << e.name;
        EXPECT_EQ(spec->type, e.type) << e.name;
    }
    const ParameterSpec &channel = *schema().find("radio.channel");
    EXPECT_EQ(channel.enumValues, (std::vector<std::string>{"5", "9"}));
    EXPECT_TRUE(channel.rebootRequired);
    EXPECT_EQ(schema().find("rpp.packet_size_bytes")->maximum, 120.0);
    EXPECT_EQ(std::get<std::int32_t>(schema().find("rpp.packet_size_bytes")->defaultValue), 120);
    EXPECT_TRUE(schema().find("board.schema_version")->readOnly);
    EXPECT_EQ(schema().find("twr.antenna_delay")->displayUnit, "ns");
    EXPECT_EQ(schema().find("twr.range_offset_m")->displayUnit, "cm");
}

TEST(ParameterSchema, ThresholdIsInDegreesFrom90To180WithThePapersDefault)
{
    const ParameterSpec &threshold = *schema().find("pdoa.threshold_deg");
    EXPECT_EQ(threshold.unit, "deg");
    EXPECT_EQ(threshold.minimum, 90.0);
    EXPECT_EQ(threshold.maximum, 180.0);
    EXPECT_EQ(std::get<double>(threshold.defaultValue), 165.0);
}

TEST(ParameterSchema, TheSixBiasesFollowThePairOrder)
{
    const char *expected[kPairCount] = {"pdoa.bias_21_deg", "pdoa.bias_32_deg", "pdoa.bias_13_deg",
                                        "pdoa.bias_41_deg", "pdoa.bias_42_deg", "pdoa.bias_43_deg"};
    std::size_t previous = 0;
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        EXPECT_EQ(biasParameterName(pair), expected[pair]);
        const std::optional<std::size_t> index = schema().indexOf(expected[pair]);
        ASSERT_TRUE(index) << expected[pair];
        if (pair > 0) {
            EXPECT_EQ(*index, previous + 1); // listed in pair order, one after another
        }
        previous = *index;
        EXPECT_NE(schema().at(*index).description.find(pairLabel(pair)), std::string::npos);
    }
}

TEST(ParameterSchema, AntennaPositionsDefaultToTheChannel5Rta)
{
    const Carrier channel5 = *Carrier::forChannel(5);
    const ArrayGeometry::Positions rta = ArrayGeometry::rtaPositions(0.95 * channel5.wavelength() / 2.0);
    for (std::size_t n = 0; n < kAntennaCount; ++n) {
        for (std::size_t axis = 0; axis < 3; ++axis) {
            const std::string name = antennaPositionParameterName(n, axis);
            const ParameterSpec *spec = schema().find(name);
            ASSERT_NE(spec, nullptr) << name;
            EXPECT_EQ(spec->unit, "mm");
            EXPECT_NEAR(std::get<double>(spec->defaultValue), rta[n](static_cast<Eigen::Index>(axis)) * 1000.0, 1e-9);
        }
    }
    EXPECT_EQ(antennaPositionParameterName(0, 0), "array.a1_x_mm");
    EXPECT_EQ(antennaPositionParameterName(3, 2), "array.a4_z_mm");
}

TEST(ParameterSchema, OutOfRangeNamesTheParameterItsLimitsAndTheValue)
{
    EXPECT_EQ(messageFor("pdoa.threshold_deg", 200.0), "pdoa.threshold_deg must be within 90..180 deg, got 200 deg");
    EXPECT_EQ(messageFor("pdoa.threshold_deg", 89.5), "pdoa.threshold_deg must be within 90..180 deg, got 89.5 deg");
    EXPECT_EQ(messageFor("rpp.packet_size_bytes", std::int32_t{121}),
              "rpp.packet_size_bytes must be within 16..120 bytes, got 121 bytes");
    EXPECT_EQ(messageFor("filter.lowpass_alpha", 0.0), "filter.lowpass_alpha must be within 0.01..1, got 0");
    EXPECT_EQ(messageFor("pdoa.threshold_deg", std::nan("")),
              "pdoa.threshold_deg must be within 90..180 deg, got nan deg");
    EXPECT_EQ(schema().validate("pdoa.threshold_deg", 200.0)->kind, ParameterErrorKind::OutOfRange);
}

TEST(ParameterSchema, EnumsRefuseIndicesOutsideTheirValuesAndListThem)
{
    EXPECT_EQ(messageFor("radio.channel", std::int32_t{2}), "radio.channel must be one of 0=5, 1=9, got 2");
    EXPECT_EQ(messageFor("pdoa.incidence_model", std::int32_t{-1}),
              "pdoa.incidence_model must be one of 0=exact, 1=paper, got -1");
    EXPECT_FALSE(schema().validate("radio.channel", std::int32_t{1}));
}

TEST(ParameterSchema, WrongTypesAndReadOnlyAndUnknownNamesAreRefused)
{
    EXPECT_EQ(messageFor("pdoa.threshold_deg", std::int32_t{165}),
              "pdoa.threshold_deg takes a real number, got int32 165");
    EXPECT_EQ(messageFor("pdoa.sfd_correction", 1.0), "pdoa.sfd_correction takes a boolean, got real 1");
    EXPECT_EQ(messageFor("radio.channel", true), "radio.channel takes an enum index (int32), got bool true");
    EXPECT_EQ(schema().validate("pdoa.threshold_deg", std::int32_t{165})->kind, ParameterErrorKind::WrongType);
    EXPECT_EQ(messageFor("board.schema_version", std::int32_t{ParameterSchema::kVersion}),
              "board.schema_version is read-only");
    EXPECT_EQ(schema().validate("board.schema_version", std::int32_t{1})->kind, ParameterErrorKind::ReadOnly);
    EXPECT_EQ(messageFor("pdoa.treshold_deg", 150.0), "unknown parameter 'pdoa.treshold_deg'");
    EXPECT_EQ(schema().validate("x", 1.0)->kind, ParameterErrorKind::UnknownParameter);
}

TEST(ParameterSchema, ValuesFormatInTheirDisplayUnit)
{
    const ParameterSchema &s = schema();
    EXPECT_EQ(ParameterSchema::formatValue(*s.find("pdoa.threshold_deg"), 165.0), "165 deg");
    EXPECT_EQ(ParameterSchema::formatValue(*s.find("radio.data_rate"), std::int32_t{2}), "6.8M");
    EXPECT_EQ(ParameterSchema::formatValue(*s.find("pdoa.sfd_correction"), false), "false");
    EXPECT_EQ(ParameterSchema::formatValue(*s.find("twr.range_offset_m"), 0.05), "5 cm");
    EXPECT_EQ(ParameterSchema::formatValue(*s.find("twr.antenna_delay"), std::int32_t{16436}), "257.224 ns");
}

TEST(ParameterSchema, ParsingAcceptsWhatUsersTypeInTheDisplayUnit)
{
    const ParameterSchema &s = schema();
    EXPECT_EQ(*ParameterSchema::parseValue(*s.find("pdoa.threshold_deg"), " 150 deg"), ParameterValue{150.0});
    EXPECT_EQ(*ParameterSchema::parseValue(*s.find("pdoa.incidence_model"), "Paper"), ParameterValue{std::int32_t{1}});
    EXPECT_EQ(*ParameterSchema::parseValue(*s.find("pdoa.incidence_model"), "0"), ParameterValue{std::int32_t{0}});
    EXPECT_EQ(*ParameterSchema::parseValue(*s.find("report.raw_iq"), "off"), ParameterValue{false});
    EXPECT_EQ(*ParameterSchema::parseValue(*s.find("rpp.packet_size_bytes"), "64"), ParameterValue{std::int32_t{64}});
    EXPECT_EQ(*ParameterSchema::parseValue(*s.find("twr.range_offset_m"), "-12 cm"), ParameterValue{-0.12});
    EXPECT_EQ(*ParameterSchema::parseValue(*s.find("twr.antenna_delay"), "257.224 ns"),
              ParameterValue{std::int32_t{16436}});

    const Result<ParameterValue> notWhole = ParameterSchema::parseValue(*s.find("rpp.packet_size_bytes"), "64.5");
    ASSERT_FALSE(notWhole);
    EXPECT_EQ(notWhole.error(), "rpp.packet_size_bytes takes a whole number, got '64.5'");
    const Result<ParameterValue> badEnum = ParameterSchema::parseValue(*s.find("radio.channel"), "7");
    ASSERT_FALSE(badEnum);
    EXPECT_EQ(badEnum.error(), "radio.channel must be one of 0=5, 1=9, got '7'");
    EXPECT_FALSE(ParameterSchema::parseValue(*s.find("report.raw_iq"), "maybe"));
    EXPECT_FALSE(ParameterSchema::parseValue(*s.find("pdoa.threshold_deg"), "fast"));
}

TEST(ParameterSchema, FormattedValuesParseBackToTheSameValue)
{
    for (const ParameterSpec &spec : schema().parameters()) {
        if (spec.displayScale != 1.0)
            continue; // six significant digits are not a round trip
        const Result<ParameterValue> parsed =
            ParameterSchema::parseValue(spec, ParameterSchema::formatValue(spec, spec.defaultValue));
        ASSERT_TRUE(parsed) << spec.name << ": " << parsed.error();
        EXPECT_EQ(*parsed, spec.defaultValue) << spec.name;
    }
}
