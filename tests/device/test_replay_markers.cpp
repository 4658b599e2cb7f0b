// A recording's markers as a replay names and passes them.
#include "ReplayMarkers.h"
#include "SessionSchema.h"

#include <gtest/gtest.h>

using namespace reloki;

namespace {

SessionMarker marker(qint64 hostUs, const char *kind, std::string note = {}, std::optional<int> boardId = {})
{
    SessionMarker m;
    m.hostUs = hostUs;
    m.kind = kind;
    m.note = std::move(note);
    m.boardId = boardId;
    if (boardId)
        m.slot = 0; // a slot is never what a user reads
    return m;
}

std::string title(const SessionMarker &m) { return markerTitle(m).toStdString(); }

std::vector<qint64> timesOf(const std::vector<const SessionMarker *> &markers)
{
    std::vector<qint64> times;
    for (const SessionMarker *m : markers)
        times.push_back(m->hostUs);
    return times;
}

} // namespace

TEST(ReplayMarkers, EachKindIsNamedInWordsWithItsBoardId)
{
    EXPECT_EQ(title(marker(0, session::kMarkerUser, "board turned")), "board turned");
    EXPECT_EQ(title(marker(0, session::kMarkerUser, "", 3)), "a marker without a note (board 3)");
    SessionMarker cell = marker(0, session::kMarkerSweepCell, {}, 3);
    cell.cellIndex = 12;
    cell.panDeg = 15.0;
    cell.tiltDeg = -30.0;
    cell.trueRangeM = 2.5;
    EXPECT_EQ(title(cell), "board 3 at sweep cell 12: pan 15\u00b0, tilt -30\u00b0, 2.50 m");
    cell.kind = session::kMarkerRigCell;
    EXPECT_EQ(title(cell), "rig set for board 3, cell 12: pan 15\u00b0, tilt -30\u00b0, 2.50 m");
    cell.kind = session::kMarkerSweepCellEnd;
    EXPECT_EQ(title(cell), "board 3 done with cell 12: pan 15\u00b0, tilt -30\u00b0, 2.50 m");
    EXPECT_EQ(title(marker(0, session::kMarkerSweepPlan, "{}", 3)), "sweep plan of board 3");
    EXPECT_EQ(title(marker(0, session::kMarkerLinkLost, "ttyACM0", 3)), "board 3's link lost (ttyACM0)");
    EXPECT_EQ(title(marker(0, session::kMarkerLinkBack, "ttyACM0")), "a board's link back (ttyACM0)");
    EXPECT_EQ(title(marker(0, "bookmark", "x")), "bookmark marker: x");
    for (const SessionMarker &m : {marker(0, session::kMarkerLinkLost, "", 3), marker(0, session::kMarkerUser, "n", 3)})
        EXPECT_EQ(title(m).find("slot"), std::string::npos);
}

TEST(ReplayMarkers, KindsAreCountedInWords)
{
    EXPECT_EQ(markerKindCounts({marker(0, session::kMarkerUser), marker(1, session::kMarkerUser),
                                marker(2, session::kMarkerSweepCell)})
                  .toStdString(),
              "1 sweep cell, 2 notes");
    EXPECT_EQ(recordingSecondsText(7'995'000).toStdString(), "8.0");
}

TEST(ReplayMarkers, PlayingPassesEachOnceAndASeekPassesNoneOnItsWay)
{
    MarkerCursor cursor({marker(10, session::kMarkerUser), marker(20, session::kMarkerUser),
                         marker(20, session::kMarkerUser), marker(30, session::kMarkerUser)});
    cursor.jumpTo(0);
    EXPECT_TRUE(cursor.advanceTo(9).empty());
    EXPECT_EQ(timesOf(cursor.advanceTo(20)), (std::vector<qint64>{10, 20, 20}));
    EXPECT_TRUE(cursor.advanceTo(25).empty());
    // A seek back plays them again from there; a seek onto one passes it there.
    cursor.jumpTo(20);
    EXPECT_EQ(timesOf(cursor.advanceTo(20)), (std::vector<qint64>{20, 20}));
    // A seek forward skips what lies between.
    cursor.jumpTo(5);
    cursor.jumpTo(25);
    EXPECT_EQ(timesOf(cursor.advanceTo(40)), (std::vector<qint64>{30}));
    EXPECT_TRUE(cursor.advanceTo(50).empty());
}
