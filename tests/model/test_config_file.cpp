#include "ArrayFile.h"
#include "ConfigFile.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

using namespace reloki;

namespace {

ParameterValues defaults()
{
    ParameterValues values;
    const ParameterSchema &schema = ParameterSchema::board();
    for (const ParameterSpec &spec : schema.parameters())
        values[spec.name] = spec.defaultValue;
    return values;
}

std::string minimal(const std::string &parameters)
{
    return R"({"schema_version": 1, "parameters": {)" + parameters + "}}";
}

std::string errorOf(const std::string &text)
{
    const Result<ConfigFile> file = parseConfigJson(text);
    EXPECT_FALSE(file) << text;
    return file ? std::string() : file.error();
}

} // namespace

TEST(ConfigFile, RoundTripIsExact)
{
    ParameterValues values = defaults();
    values["pdoa.threshold_deg"] = 150.25;
    values["pdoa.bias_21_deg"] = 0.1 + 0.2; // no short decimal: needs 17 digits
    values["twr.antenna_delay"] = std::int32_t{16385};
    values["twr.range_offset_m"] = -0.037;
    values["pdoa.sfd_correction"] = false;
    values["radio.channel"] = std::int32_t{1};
    values["vendor.extra"] = std::int32_t{7}; // a newer firmware's parameter
    const ConfigFile file = makeConfigFile(values, 3, "1.2.0");
    EXPECT_EQ(file.arrayKind, "rta");
    ASSERT_TRUE(file.array);
    EXPECT_EQ(file.unknownParameters.at("vendor.extra"), "7");

    const std::string text = formatConfigJson(file);
    EXPECT_NE(text.find("\"pdoa.threshold_deg\": 150.25"), std::string::npos) << text;
    EXPECT_NE(text.find("\"radio.channel\": \"9\""), std::string::npos) << text;
    EXPECT_NE(text.find("\"pdoa.sfd_correction\": false"), std::string::npos) << text;
    EXPECT_NE(text.find("\"twr.antenna_delay\": 16385"), std::string::npos) << text;
    EXPECT_NE(text.find("\"pdoa.bias_21_deg\": 0.30000000000000004"), std::string::npos) << text;
    EXPECT_NE(text.find("\"positions_m\""), std::string::npos);
    // Keys sorted: top level and parameters.
    EXPECT_LT(text.find("\"array\""), text.find("\"board_id\""));
    EXPECT_LT(text.find("\"board_id\""), text.find("\"parameters\""));
    EXPECT_LT(text.find("\"parameters\""), text.find("\"schema_version\""));
    EXPECT_LT(text.find("\"array.kind\""), text.find("\"pdoa.threshold_deg\""));

    const Result<ConfigFile> loaded = parseConfigJson(text);
    ASSERT_TRUE(loaded) << loaded.error();
    EXPECT_EQ(loaded->parameters, file.parameters); // bit-exact, not within a tolerance
    EXPECT_EQ(loaded->boardId, 3);
    EXPECT_EQ(loaded->firmware, "1.2.0");
    EXPECT_EQ(loaded->arrayKind, "rta");
    EXPECT_EQ(loaded->unknownParameters, file.unknownParameters);
    ASSERT_TRUE(loaded->array);
    EXPECT_EQ(*loaded->array, *file.array);
    ASSERT_EQ(loaded->warnings.size(), 1u);
    EXPECT_NE(loaded->warnings[0].find("1 parameter(s) not in the schema"), std::string::npos);
    EXPECT_NE(loaded->warnings[0].find("vendor.extra"), std::string::npos);
    EXPECT_EQ(formatConfigJson(*loaded), text); // stable: save, load, save
}

TEST(ConfigFile, SavesAndLoadsThroughAFile)
{
    const std::string path = (std::filesystem::temp_directory_path() / "reloki_test_config.json").string();
    const ConfigFile file = makeConfigFile(defaults(), std::nullopt, "");
    ASSERT_FALSE(saveConfigFile(file, path));
    const Result<ConfigFile> loaded = loadConfigFile(path);
    ASSERT_TRUE(loaded) << loaded.error();
    EXPECT_FALSE(loaded->boardId);
    EXPECT_EQ(loaded->parameters, file.parameters);
    std::remove(path.c_str());

    const Result<ConfigFile> missing = loadConfigFile(path);
    ASSERT_FALSE(missing);
    EXPECT_NE(missing.error().find("cannot open"), std::string::npos);
}

TEST(ConfigFile, OversizeFilesAreRefused)
{
    const std::string path = (std::filesystem::temp_directory_path() / "reloki_test_big_config.json").string();
    {
        std::ofstream out(path);
        out << minimal("") << std::string(kMaxConfigFileBytes + 1, ' ');
    }
    const Result<ConfigFile> loaded = loadConfigFile(path);
    ASSERT_FALSE(loaded);
    EXPECT_NE(loaded.error().find("larger than"), std::string::npos) << loaded.error();
    std::remove(path.c_str());
}

// Found by fuzzing (tests/fuzz): a file within the size limit nested
// 200,000 lists deep overflowed the stack when its value was printed.
TEST(ConfigFile, DeeplyNestedJsonIsRefusedNotRecursedInto)
{
    const std::size_t depth = 200'000;
    const std::string deep = std::string(depth, '[') + std::string(depth, ']');
    for (const std::string &text : {minimal(R"("radio.future_option": )" + deep),
                                    R"({"schema_version": 1, "parameters": {}, "array": )" + deep + "}"}) {
        ASSERT_LE(text.size(), kMaxConfigFileBytes);
        const std::string error = errorOf(text);
        EXPECT_NE(error.find("nested deeper than"), std::string::npos) << error.substr(0, 200);
    }
    // Nesting a file may reasonably hold still loads (an unknown parameter's list).
    const Result<ConfigFile> shallow = parseConfigJson(minimal(R"("radio.future_option": [[[[1]]]])"));
    ASSERT_TRUE(shallow) << shallow.error();
    EXPECT_EQ(shallow->unknownParameters.at("radio.future_option"), "[[[[1]]]]");
}

// The library keeps the last of two equal keys silently; a file saying
// schema_version twice must not be read as whichever came last.
TEST(ConfigFile, ADuplicateKeyIsRefusedNamingIt)
{
    for (const auto &[text, key] : std::vector<std::pair<std::string, std::string>>{
             {R"({"schema_version": 99, "schema_version": 1, "parameters": {}})", "schema_version"},
             {minimal(R"("pdoa.threshold_deg": 150, "pdoa.threshold_deg": 160)"), "pdoa.threshold_deg"},
         }) {
        const std::string error = errorOf(text);
        EXPECT_NE(error.find("\"" + key + "\" appears twice"), std::string::npos) << error;
    }
    // The same key in two objects is no duplicate.
    ASSERT_TRUE(parseConfigJson(R"({"schema_version": 1, "parameters": {"schema_version": 1}})"));
}

// Found by fuzzing (tests/fuzz): a number beyond a double is not a
// parse_error but an out_of_range exception, which escaped the loader.
TEST(ConfigFile, ANumberBeyondADoubleIsAnErrorNotACrash)
{
    const char crash[] = "777777E777000000000000,\0\0\0001\0\0\0\0\"nb";
    for (const std::string &text : {std::string(crash, sizeof crash - 1), minimal(R"("pdoa.threshold_deg": 1e400)"),
                                    std::string(R"({"schema_version": -1e999, "parameters": {}})")}) {
        const std::string error = errorOf(text);
        EXPECT_NE(error.find("malformed JSON"), std::string::npos) << error;
    }
}

TEST(ConfigFile, APartialFileIsValid)
{
    const Result<ConfigFile> file = parseConfigJson(minimal(R"("pdoa.threshold_deg": 160)"));
    ASSERT_TRUE(file) << file.error();
    ASSERT_EQ(file->parameters.size(), 1u);
    // An integer in the file for a real parameter is that real.
    EXPECT_EQ(std::get<double>(file->parameters.at("pdoa.threshold_deg")), 160.0);
    EXPECT_FALSE(file->array);
    EXPECT_TRUE(file->warnings.empty());
}

TEST(ConfigFile, MalformedAndTruncatedJsonNameThePosition)
{
    const std::string full = formatConfigJson(makeConfigFile(defaults(), 3, "1.2.0"));
    const std::string truncated = errorOf(full.substr(0, full.size() / 2));
    EXPECT_NE(truncated.find("truncated JSON"), std::string::npos) << truncated;
    EXPECT_NE(truncated.find("byte " + std::to_string(full.size() / 2)), std::string::npos) << truncated;

    const std::string malformed = errorOf("{\"schema_version\": 1,\n \"parameters\": {\"a\" 1}}");
    EXPECT_NE(malformed.find("malformed JSON at byte"), std::string::npos) << malformed;
    EXPECT_NE(malformed.find("line 2"), std::string::npos) << malformed;

    EXPECT_NE(errorOf("").find("truncated JSON"), std::string::npos);
    EXPECT_NE(errorOf("[1, 2]").find("expected a JSON object"), std::string::npos);
}

TEST(ConfigFile, AnotherSchemaVersionIsRefused)
{
    EXPECT_NE(
        errorOf(R"({"schema_version": 2, "parameters": {}})").find("schema version 2; this station reads version 1"),
        std::string::npos);
    EXPECT_NE(errorOf(R"({"parameters": {}})").find("missing \"schema_version\""), std::string::npos);
    EXPECT_NE(errorOf(R"({"schema_version": "1", "parameters": {}})").find("must be an integer"), std::string::npos);
}

TEST(ConfigFile, WrongTypesAreNamed)
{
    struct Case {
        const char *parameters;
        const char *reason;
    };
    for (const Case &c : {
             Case{R"("pdoa.threshold_deg": "165")",
                  "pdoa.threshold_deg: wrong type: takes a number in deg, got a string"},
             Case{R"("pdoa.threshold_deg": true)", "pdoa.threshold_deg: wrong type"},
             Case{R"("pdoa.sfd_correction": 1)",
                  "pdoa.sfd_correction: wrong type: takes true or false, got an integer"},
             Case{R"("rpp.timeout_ms": 50.5)", "rpp.timeout_ms: wrong type: takes an integer, got a real number"},
             Case{R"("radio.channel": 1)", R"(radio.channel: wrong type: takes one of "5", "9", got an integer)"},
             Case{R"("board.node_id": null)", "board.node_id: wrong type"},
             Case{R"("board.node_id": [3])", "board.node_id: wrong type"},
         }) {
        const std::string error = errorOf(minimal(c.parameters));
        EXPECT_NE(error.find(c.reason), std::string::npos) << c.parameters << " -> " << error;
    }
}

TEST(ConfigFile, OutOfRangeNamesTheParameterLimitsAndValue)
{
    struct Case {
        const char *parameters;
        const char *reason;
    };
    for (const Case &c : {
             Case{R"("pdoa.threshold_deg": 200)",
                  "pdoa.threshold_deg: out of range: must be within 90..180 deg, got 200 deg"},
             Case{R"("rpp.packet_size_bytes": 121)",
                  "rpp.packet_size_bytes: out of range: must be within 16..120 bytes, got 121"},
             Case{R"("board.node_id": 4294967296)",
                  "board.node_id: out of range: must be within 1..65534, got 4294967296"},
             Case{R"("radio.channel": "7")", R"(radio.channel: out of range: must be one of "5", "9", got "7")"},
         }) {
        const std::string error = errorOf(minimal(c.parameters));
        EXPECT_NE(error.find(c.reason), std::string::npos) << c.parameters << " -> " << error;
    }
    // Every problem is reported, one per line, not only the first.
    const std::string both = errorOf(minimal(R"("pdoa.threshold_deg": 200, "rpp.timeout_ms": 0)"));
    EXPECT_NE(both.find("pdoa.threshold_deg"), std::string::npos);
    EXPECT_NE(both.find("\nrpp.timeout_ms"), std::string::npos) << both;
}

TEST(ConfigFile, BadMetadataAndArrayAreReported)
{
    EXPECT_NE(errorOf(R"({"schema_version": 1, "board_id": "three", "parameters": {}})").find("\"board_id\""),
              std::string::npos);
    EXPECT_NE(errorOf(R"({"schema_version": 1, "firmware": 120, "parameters": {}})").find("\"firmware\""),
              std::string::npos);
    EXPECT_NE(errorOf(R"({"schema_version": 1})").find("missing \"parameters\""), std::string::npos);
    EXPECT_NE(
        errorOf(R"({"schema_version": 1, "parameters": [], "array": {}})").find("\"parameters\" must be an object"),
        std::string::npos);
    const std::string array =
        errorOf(R"({"schema_version": 1, "parameters": {}, "array": {"positions_m": [[0,0,0]]}})");
    EXPECT_NE(array.find("\"array\": \"positions_m\" must be a list of 4"), std::string::npos) << array;

    const Result<ConfigFile> odd = parseConfigJson(
        R"({"schema_version": 1, "comment": "x", "array_kind": "custom", "parameters": {"array.kind": "rta"}})");
    ASSERT_TRUE(odd) << odd.error();
    ASSERT_EQ(odd->warnings.size(), 2u);
    EXPECT_NE(odd->warnings[0].find("unknown key \"comment\""), std::string::npos);
    EXPECT_NE(odd->warnings[1].find("array.kind is \"rta\""), std::string::npos);
}

TEST(ConfigFile, DiffAgainstTheBoardCountsEachState)
{
    const ParameterValues board = defaults();
    const Result<ConfigFile> file = parseConfigJson(minimal(R"(
        "pdoa.threshold_deg": 150, "pdoa.bias_21_deg": 0, "board.schema_version": 1,
        "radio.channel": "9", "vendor.extra": 7)"));
    ASSERT_TRUE(file) << file.error();
    const ConfigDiff diff = diffConfig(board, *file);
    EXPECT_EQ(diff.changed, 2u);   // threshold, channel
    EXPECT_EQ(diff.unchanged, 2u); // bias, schema version (read-only but equal)
    EXPECT_EQ(diff.unknown, 1u);
    EXPECT_EQ(diff.readOnly, 0u);
    EXPECT_EQ(diff.missing, board.size() - 4);
    EXPECT_TRUE(diff.anyDifference());
    EXPECT_EQ(diff.entries.size(), board.size() + 1);

    for (const ConfigDiffEntry &entry : diff.entries) {
        if (entry.name == "pdoa.threshold_deg") {
            EXPECT_EQ(entry.state, ConfigDiffState::Changed);
            EXPECT_EQ(entry.currentText, "165 deg");
            EXPECT_EQ(entry.targetText, "150 deg");
            ASSERT_TRUE(entry.target);
            EXPECT_EQ(std::get<double>(*entry.target), 150.0);
        } else if (entry.name == "radio.channel") {
            EXPECT_EQ(entry.targetText, "9");
        } else if (entry.name == "vendor.extra") {
            EXPECT_EQ(entry.state, ConfigDiffState::Unknown);
            EXPECT_EQ(entry.targetText, "7");
            EXPECT_FALSE(entry.target);
        }
    }

    // A read-only value that differs is reported, never to be written. The
    // schema pins board.schema_version, so a board holding another value
    // stands in for it.
    ParameterValues other = board;
    other["board.schema_version"] = std::int32_t{7};
    const ConfigDiff readOnly = diffConfig(other, *file);
    EXPECT_EQ(readOnly.readOnly, 1u);
    EXPECT_EQ(readOnly.unchanged, 1u);

    // A schema parameter the board does not report is unknown to the board.
    ParameterValues older = board;
    older.erase("pdoa.threshold_deg");
    const ConfigDiff unknown = diffConfig(older, *file);
    EXPECT_EQ(unknown.unknown, 2u);
    EXPECT_EQ(unknown.changed, 1u);

    // A file of the board's own values differs in nothing but reals within
    // float precision count as the same (boards may store float32).
    ParameterValues close = board;
    close["pdoa.threshold_deg"] = 165.0 + 1e-5;
    const ConfigDiff same = diffConfig(close, makeConfigFile(board, 3, "1.2.0"));
    EXPECT_EQ(same.changed, 0u);
    EXPECT_EQ(same.unchanged, board.size());
    EXPECT_FALSE(same.anyDifference());
}

TEST(ConfigFile, DiffOfTwoFilesGoesBothWays)
{
    const Result<ConfigFile> a =
        parseConfigJson(minimal(R"("pdoa.threshold_deg": 150, "rpp.timeout_ms": 50, "x.old": 1)"));
    const Result<ConfigFile> b =
        parseConfigJson(minimal(R"("pdoa.threshold_deg": 150, "csma.backoff_min_ms": 3, "x.old": 2)"));
    ASSERT_TRUE(a && b);
    const ConfigDiff diff = diffConfigFiles(*a, *b);
    EXPECT_EQ(diff.unchanged, 1u);
    EXPECT_EQ(diff.changed, 1u); // only in B
    EXPECT_EQ(diff.missing, 1u); // only in A
    EXPECT_EQ(diff.unknown, 1u);
    ASSERT_EQ(diff.entries.size(), 4u);
    EXPECT_EQ(diff.entries[3].name, "x.old");
    EXPECT_TRUE(diff.entries[3].differs);
    EXPECT_EQ(diff.entries[3].currentText, "1");
    EXPECT_EQ(diff.entries[3].targetText, "2");
    EXPECT_TRUE(diff.anyDifference());

    EXPECT_FALSE(diffConfigFiles(*a, *a).anyDifference());
    EXPECT_EQ(diffConfigFiles(*a, *a).unchanged, 2u);
}

TEST(ConfigFile, ABoardsValuesThatTheSchemaRefusesAreNamed)
{
    ParameterValues values = defaults();
    EXPECT_TRUE(schemaMisfits(values).empty());
    values["pdoa.threshold_deg"] = 10.0;
    values["x.future"] = 1.0; // not the schema's: no misfit
    const std::vector<std::string> misfits = schemaMisfits(values);
    ASSERT_EQ(misfits.size(), 1U);
    EXPECT_NE(misfits[0].find("pdoa.threshold_deg"), std::string::npos) << misfits[0];
}

TEST(ConfigFile, AFileOfAnotherBoardFirmwareOrSchemaIsToldApart)
{
    ConfigFile file;
    file.boardId = 3;
    file.firmware = "1.2.0";
    ParameterValues board{{"board.schema_version", std::int32_t{ParameterSchema::kVersion}}};
    EXPECT_TRUE(configFileMismatches(file, "a.json", 3, std::string("1.2.0"), board).empty());
    // A board that did not say, or a file written offline, is no mismatch.
    EXPECT_TRUE(configFileMismatches(file, "a.json", std::nullopt, std::nullopt, {}).empty());

    board["board.schema_version"] = std::int32_t{ParameterSchema::kVersion + 1};
    EXPECT_EQ(configFileMismatches(file, "a.json", 4, std::string("1.3.0"), board),
              (std::vector<std::string>{"a.json is for board 3; this is board 4",
                                        "a.json is from firmware 1.2.0; the board runs 1.3.0",
                                        "the board reports another parameter schema version than the file's 1"}));

    ConfigFile other;
    EXPECT_TRUE(configFilesMismatches(file, file).empty());
    EXPECT_EQ(configFilesMismatches(file, other),
              (std::vector<std::string>{"the files are for different boards (3 and none)",
                                        "the files are from different firmware (1.2.0 and (absent))"}));
}

TEST(ConfigFile, NegativeZeroWritesAsZeroSoASavedFileLoadsToTheSameText)
{
    // Found by fuzz_config_file: "-0" in the array section was written as
    // -0 and read back as 0, so a second save differed from the first.
    const std::string text = R"({"array": {"positions_m": [[0.0126, 0, -0.0044], [-0.0063, 0.0109, -0.0044],
        [-0.0063, -0.0109, -0.0e44], [0, 0, 0.0134]]}, "board_id": 3,
        "parameters": {"pdoa.bias_21_deg": -0.0}, "schema_version": 1})";
    const Result<ConfigFile> file = parseConfigJson(text);
    ASSERT_TRUE(file.ok()) << file.error();
    const std::string written = formatConfigJson(*file);
    EXPECT_EQ(written.find("-0,"), std::string::npos) << written;
    EXPECT_EQ(written.find("-0]"), std::string::npos) << written;
    const Result<ConfigFile> again = parseConfigJson(written);
    ASSERT_TRUE(again.ok()) << again.error();
    EXPECT_EQ(formatConfigJson(*again), written);
}
