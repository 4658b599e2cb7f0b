// The firmware library's parameter catalogue (firmware/src/reloki_param_table.c)
// against model/'s ParameterSchema: the committed table is exactly what the
// generator prints from the schema now, and the board's checks give the
// ack codes the station's validation maps to.
#include "FirmwareStructs.h"
#include "ParamTableSource.h"

#include "ParameterSchema.h"

#include "reloki_params.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

using namespace reloki;
using reloki::sim::firmwareValue;
using reloki::sim::stationValue;

namespace {

std::uint8_t ackCodeOf(const std::optional<ParameterError> &error)
{
    if (!error)
        return RELOKI_ACK_OK;
    switch (error->kind) {
    case ParameterErrorKind::UnknownParameter:
        return RELOKI_ACK_UNKNOWN_PARAMETER;
    case ParameterErrorKind::WrongType:
        return RELOKI_ACK_WRONG_TYPE;
    case ParameterErrorKind::OutOfRange:
        return RELOKI_ACK_OUT_OF_RANGE;
    case ParameterErrorKind::ReadOnly:
        break;
    }
    return RELOKI_ACK_READ_ONLY;
}

} // namespace

TEST(FirmwareParams, CommittedTableIsWhatTheGeneratorPrintsFromTheSchema)
{
    std::ifstream file(RELOKI_PARAM_TABLE_FILE, std::ios::binary);
    ASSERT_TRUE(file) << RELOKI_PARAM_TABLE_FILE;
    std::stringstream committed;
    committed << file.rdbuf();
    EXPECT_EQ(committed.str(), parameterTableSource(ParameterSchema::board()))
        << "firmware/src/reloki_param_table.c is out of date with model/ParameterSchema.cpp; regenerate it with\n"
           "  build/dev/firmware/gen/reloki-param-table > firmware/src/reloki_param_table.c";
}

TEST(FirmwareParams, TableHoldsEverySchemaFieldInSchemaOrder)
{
    const ParameterSchema &schema = ParameterSchema::board();
    ASSERT_EQ(reloki_param_count, schema.size());
    EXPECT_EQ(reloki_param_schema_version, ParameterSchema::kVersion);
    for (std::size_t n = 0; n < schema.size(); ++n) {
        const ParameterSpec &spec = schema.at(n);
        const reloki_param_spec &c = reloki_param_table[n];
        SCOPED_TRACE(spec.name);
        EXPECT_STREQ(c.name, spec.name.c_str());
        EXPECT_EQ(c.type, static_cast<std::uint8_t>(spec.type));
        EXPECT_STREQ(c.unit, spec.unit.c_str());
        EXPECT_EQ(c.default_value.tag, spec.wireIndex());
        EXPECT_EQ(stationValue(c.default_value), spec.defaultValue);
        EXPECT_EQ(c.read_only != 0, spec.readOnly);
        EXPECT_EQ(c.reboot_required != 0, spec.rebootRequired);
        ASSERT_EQ(c.enum_count, spec.enumValues.size());
        for (std::size_t e = 0; e < spec.enumValues.size(); ++e)
            EXPECT_STREQ(c.enum_values[e], spec.enumValues[e].c_str());
        if (spec.type == ParameterType::Real) {
            EXPECT_EQ(c.minimum.as.f64, spec.minimum);
            EXPECT_EQ(c.maximum.as.f64, spec.maximum);
            EXPECT_EQ(c.step.as.f64, spec.step);
        } else if (spec.type != ParameterType::Bool) {
            EXPECT_EQ(c.minimum.as.i32, spec.minimum);
            EXPECT_EQ(c.maximum.as.i32, spec.maximum);
            EXPECT_EQ(c.step.as.i32, spec.step);
        }
        EXPECT_EQ(reloki_param_validate_value(&c, &c.default_value), RELOKI_ACK_OK);
    }
}

TEST(FirmwareParams, FindsEveryNameByItsBytesOnly)
{
    const ParameterSchema &schema = ParameterSchema::board();
    for (std::size_t n = 0; n < schema.size(); ++n) {
        const std::string &name = schema.at(n).name;
        EXPECT_EQ(reloki_param_find(name.data(), name.size()), static_cast<int>(n));
        EXPECT_EQ(reloki_param_find(name.data(), name.size() - 1), -1) << "a prefix is no match";
        const std::string longer = name + "x";
        EXPECT_EQ(reloki_param_find(longer.data(), longer.size()), -1);
    }
    EXPECT_EQ(reloki_param_find("", 0), -1);
    const std::string withNul("board.node_id\0", 14);
    EXPECT_EQ(reloki_param_find(withNul.data(), withNul.size()), -1);
}

TEST(FirmwareParams, ValidationGivesTheStationsAckCodes)
{
    const ParameterSchema &schema = ParameterSchema::board();
    std::mt19937 rng(31);
    const double inf = std::numeric_limits<double>::infinity();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t n = 0; n < schema.size(); ++n) {
        const ParameterSpec &spec = schema.at(n);
        SCOPED_TRACE(spec.name);
        std::vector<ParameterValue> values{true,
                                           false,
                                           std::int32_t{0},
                                           std::int32_t{-1},
                                           std::numeric_limits<std::int32_t>::min(),
                                           std::numeric_limits<std::int32_t>::max(),
                                           0.0,
                                           -0.0,
                                           inf,
                                           -inf,
                                           nan};
        for (const double edge : {spec.minimum, spec.maximum}) {
            values.push_back(edge);
            values.push_back(std::nextafter(edge, inf));
            values.push_back(std::nextafter(edge, -inf));
            values.push_back(static_cast<std::int32_t>(edge));
            values.push_back(static_cast<std::int32_t>(edge) + 1);
            values.push_back(static_cast<std::int32_t>(edge) - 1);
        }
        std::uniform_real_distribution<double> around(spec.minimum - 10.0, spec.maximum + 10.0);
        for (int r = 0; r < 200; ++r) {
            const double v = around(rng);
            values.push_back(v);
            values.push_back(static_cast<std::int32_t>(std::floor(v)));
        }
        for (const ParameterValue &value : values) {
            const reloki_value c = firmwareValue(value);
            EXPECT_EQ(reloki_param_validate_set(static_cast<int>(n), &c), ackCodeOf(schema.validate(spec.name, value)))
                << ParameterSchema::formatValue(spec, value) << " (wire index " << value.index() << ")";
            EXPECT_EQ(reloki_param_validate_value(&reloki_param_table[n], &c),
                      ackCodeOf(ParameterSchema::validateValue(spec, value)));
        }
    }
    const reloki_value any = firmwareValue(std::int32_t{1});
    EXPECT_EQ(reloki_param_validate_set(-1, &any), RELOKI_ACK_UNKNOWN_PARAMETER);
    EXPECT_EQ(reloki_param_validate_set(reloki_param_count, &any), RELOKI_ACK_UNKNOWN_PARAMETER);
}
