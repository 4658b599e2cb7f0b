#include "BoardEstimator.h"
#include "BoardInfo.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace reloki;

namespace {

proto::BoardInfo sampleInfo()
{
    proto::BoardInfo info;
    info.boardId = 3;
    info.usbSerial = "RLK-\"000123\"\xc3\xa9";
    info.firmwareVersion = {1, 4, 2};
    info.arrayKind = proto::ArrayKindCode::Rta;
    info.antennaPositionsMm = {
        {{12.67f, 0.0f, -4.48f}, {-6.33f, 10.97f, -4.48f}, {-6.33f, -10.97f, -4.48f}, {0.0f, 0.0f, 13.43f}}};
    info.channel = 9;
    return info;
}

} // namespace

TEST(BoardInfo, FirmwareIsMajorMinorPatch)
{
    proto::BoardInfo info;
    info.firmwareVersion = {1, 4, 12};
    EXPECT_EQ(firmwareText(info), "1.4.12");
}

TEST(BoardInfo, KindsMapBothWays)
{
    for (const ArrayKind kind : {ArrayKind::Rta, ArrayKind::Orthogonal, ArrayKind::Custom})
        EXPECT_EQ(arrayKindOf(arrayKindCodeOf(kind)), kind);
    EXPECT_EQ(arrayKindCodeOf(ArrayKind::Orthogonal), proto::ArrayKindCode::Orthogonal);
}

TEST(BoardInfo, ChannelsFiveAndNineAreTheRadioChannelIndices)
{
    proto::BoardInfo info;
    info.channel = 5;
    EXPECT_EQ(*radioChannelIndex(info), 0);
    info.channel = 9;
    EXPECT_EQ(*radioChannelIndex(info), 1);
    EXPECT_DOUBLE_EQ(boardCarrier(info)->frequencyHz, 7987.2e6);
}

TEST(BoardInfo, TheArrayIsInMetresOnTheChannelsCarrier)
{
    const Result<ArrayGeometry> array = boardArray(sampleInfo());
    ASSERT_TRUE(array) << array.error();
    EXPECT_EQ(array->carrier().channel, 9);
    EXPECT_EQ(array->kind(), ArrayKind::Rta);
    EXPECT_NEAR(array->positions()[0].x(), 0.01267, 1e-9);
    EXPECT_NEAR(array->positions()[3].z(), 0.01343, 1e-9);
}

TEST(BoardInfo, AnUnknownChannelGivesNoArray)
{
    proto::BoardInfo info = sampleInfo();
    info.channel = 7;
    EXPECT_FALSE(boardCarrier(info));
    EXPECT_FALSE(radioChannelIndex(info));
    const Result<ArrayGeometry> array = boardArray(info);
    ASSERT_FALSE(array);
    EXPECT_EQ(array.error(), "channel 7 is not a UWB channel the station knows");
}

// The window refuses to draw such an array; the estimator refuses it the
// same way, keeping the carrier it had rather than assuming channel 5.
TEST(BoardInfo, TheEstimatorRefusesAnUnknownChannel)
{
    BoardEstimator estimator;
    estimator.setBoardInfo(sampleInfo());
    ASSERT_TRUE(estimator.lastError().empty()) << estimator.lastError();
    ASSERT_EQ(estimator.settings().geometry.carrier().channel, 9);

    proto::BoardInfo unknown = sampleInfo();
    unknown.channel = 7;
    estimator.setBoardInfo(unknown);
    EXPECT_EQ(estimator.lastError(), "board_info: channel 7 is not a UWB channel the station knows");
    EXPECT_EQ(estimator.settings().geometry.carrier().channel, 9);
}

// Recordings hold Qt's compact JSON: keys sorted, each float's exact value.
TEST(BoardInfo, TheRecordingJsonKeepsItsBytes)
{
    proto::BoardInfo info = sampleInfo();
    info.antennaPositionsMm[2] = {25.0f, -0.0f, 0.1f};
    info.antennaPositionsMm[3] = {1e17f, NAN, 13.43f};
    EXPECT_EQ(boardInfoRecordingJson(info),
              R"({"antenna_positions_mm":[[12.670000076293945,0,-4.480000019073486],)"
              R"([-6.329999923706055,10.970000267028809,-4.480000019073486],[25,0,0.10000000149011612],)"
              R"([99999998430674940,null,13.430000305175781]],"array_kind":"rta","board_id":3,"channel":9,)"
              R"("firmware":"1.4.2","protocol_version":"1.0","usb_serial":"RLK-\"000123\"é"})");
}

// MCAP messages: the times first, the schema's order, the shortest decimals.
TEST(BoardInfo, TheMcapMessageKeepsItsBytes)
{
    proto::BoardInfo info = sampleInfo();
    info.antennaPositionsMm[2] = {25.0f, -0.0f, 0.1f};
    info.antennaPositionsMm[3] = {1e17f, NAN, 13.43f};
    EXPECT_EQ(boardInfoMessageJson(info, 1700000000123456, 987654321),
              R"({"host_time_us":1700000000123456,"device_time_us":987654321,"board_id":3,)"
              R"("usb_serial":"RLK-\"000123\"é","firmware":"1.4.2","protocol_version":"1.0","array_kind":"rta",)"
              R"("antenna_positions_mm":[[12.67,0.0,-4.48],[-6.33,10.97,-4.48],[25.0,-0.0,0.1],[1e+17,null,13.43]],)"
              R"("channel":9})");
}

// A recording's row reads back as the board_info it was written from.
TEST(BoardInfo, TheRecordingJsonReadsBack)
{
    proto::BoardInfo info = sampleInfo();
    info.protocolVersion = 0x0102;
    info.arrayKind = proto::ArrayKindCode::Custom;
    Result<proto::BoardInfo> read = boardInfoFromRecordingJson(boardInfoRecordingJson(info));
    ASSERT_TRUE(read) << read.error();
    EXPECT_EQ(*read, info);

    info.antennaPositionsMm[3][1] = NAN; // written as null
    read = boardInfoFromRecordingJson(boardInfoRecordingJson(info));
    ASSERT_TRUE(read) << read.error();
    EXPECT_TRUE(std::isnan(read->antennaPositionsMm[3][1]));
    EXPECT_EQ(read->antennaPositionsMm[3][2], info.antennaPositionsMm[3][2]);
}

TEST(BoardInfo, ARowThatIsNoBoardInfoIsAnErrorNamingTheKey)
{
    const std::string good = boardInfoRecordingJson(sampleInfo());
    const auto without = [&](const std::string &from, const std::string &to) {
        std::string json = good;
        json.replace(json.find(from), from.size(), to);
        return json;
    };
    EXPECT_FALSE(boardInfoFromRecordingJson("not json"));
    EXPECT_FALSE(boardInfoFromRecordingJson("[1,2]"));
    const std::vector<std::pair<std::string, std::string>> cases{
        {without("\"board_id\":3", "\"board_id\":70000"), "board_id"},
        {without("\"channel\":9", "\"channel\":\"9\""), "channel"},
        {without("\"firmware\":\"1.4.2\"", "\"firmware\":\"1.4\""), "firmware"},
        {without("\"protocol_version\":\"1.0\"", "\"protocol_version\":\"one\""), "protocol_version"},
        {without("\"array_kind\":\"rta\"", "\"array_kind\":\"ring\""), "array_kind"},
        {without("[12.670000076293945,0,-4.480000019073486],", ""), "antenna_positions_mm"},
        {without("\"usb_serial\":", "\"serial\":"), "usb_serial"},
    };
    for (const auto &[json, key] : cases) {
        const Result<proto::BoardInfo> read = boardInfoFromRecordingJson(json);
        ASSERT_FALSE(read) << json;
        EXPECT_NE(read.error().find(key), std::string::npos) << read.error();
    }
}
