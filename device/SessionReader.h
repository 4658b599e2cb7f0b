#pragma once

// Reading a session recording (device/SessionSchema.h, docs/file-formats.md
// "Session recording"): what `reloki info`, `reloki export`, the replay and
// re-estimation read.

#include "NeighbourSample.h"
#include "Result.h"
#include "SwarmPose.h"

#include <QSqlDatabase>
#include <QSqlQuery>
#include <QString>
#include <QVariantList>

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

class QSqlError;

namespace reloki {

/// A board as it was connected during the session (a boards row).
struct SessionBoard {
    int slot = 0;
    std::optional<int> boardId; ///< unknown when the board never sent its board_info
    QString usbSerial;
    QString link;
    qint64 firstHostUs = 0;
};

/// How a message names a recorded board: by its id ("board 7"), or where
/// the recording never learned it, by its slot ("the board in slot 2, whose
/// board_info was not recorded").
std::string recordedBoardName(std::optional<int> boardId, int slot);

/// What `reloki info` shows.
struct SessionSummary {
    int schemaVersion = 0;
    QString application;
    QString createdUtc;
    QString closedUtc; ///< empty: the file was not closed cleanly
    QString stopReason;
    std::vector<SessionBoard> boards;
    qint64 frames = 0;
    /// By the type's name as docs/protocol.md spells it ("rpp_report");
    /// types this station does not know as "0x42".
    std::map<std::string, qint64> framesByType;
    qint64 firstHostUs = 0; ///< the first and the last frame (0 without frames)
    qint64 lastHostUs = 0;
    double durationS = 0.0; ///< from the first frame to the last
    qint64 estimates = 0;
    std::map<std::string, qint64> estimatesBySource; ///< "board", "station"
    qint64 measurements = 0;                         ///< antenna rows
    qint64 markers = 0;
    std::map<std::string, qint64> markersByKind; ///< "user", "sweep_cell"
    qint64 boardInfoSnapshots = 0;
    qint64 parameterSnapshots = 0;

    /// Closed cleanly; otherwise the file holds everything up to its last
    /// committed batch (the recording was killed or failed).
    bool complete() const { return !closedUtc.isEmpty(); }
};

/// Where a frame stream stands: just after the frame (hostUs, id) in
/// host-time order (frames sorted by host time, then id).
struct FramePosition {
    qint64 hostUs = 0;
    qint64 id = 0;

    /// Before every frame at or after `hostUs`.
    static FramePosition before(qint64 hostUs) { return {hostUs, -1}; }
    bool operator==(const FramePosition &) const = default;
    // NOLINTNEXTLINE(modernize-use-nullptr): clang-tidy 14 misreads a defaulted <=>
    auto operator<=>(const FramePosition &) const = default;
};

/// One recorded frame, exactly as the board sent it (sync to CRC).
struct SessionFrame {
    qint64 id = 0;
    qint64 hostUs = 0;
    qint64 deviceUs = 0;
    int slot = 0;
    std::uint8_t type = 0;
    std::uint16_t seq = 0;
    QByteArray bytes;

    FramePosition position() const { return {hostUs, id}; }
};

/// One estimates row: the board's own estimate of an RPP or the station's.
struct SessionEstimate {
    qint64 frameId = 0;
    std::string source; ///< "board" or "station"
    qint64 hostUs = 0;
    qint64 deviceUs = 0;
    int slot = 0;
    int boardId = 0;
    int neighbourId = 0;
    std::optional<double> rangeM; ///< absent when the ranging failed
    /// Absent without a bearing (the position also without a range).
    std::optional<double> xM, yM, zM, azDeg, elDeg;
    int mask = 0; ///< bit i: pair i used
    std::string status;
};

/// The station's estimates row of a sample, as a recording holds it
/// (the recorder writes the same): range without a failed ranging, the
/// position with a bearing and a range, azimuth and elevation with a
/// bearing. `boardId` stands in while the sample's board is unknown.
SessionEstimate stationEstimateOf(const NeighbourSample &sample, int boardId = 0);
/// The board's own estimates row of a sample (status as the board said
/// it: ok, too_few_rows, rank_deficient, no_measurement).
SessionEstimate boardEstimateOf(const NeighbourSample &sample, int boardId = 0);

/// What one antenna measured for one RPP (a measurements row).
/// The reals are absent where the board sent a non-finite value; the phase
/// also when the board sent no I/Q.
struct SessionAntenna {
    int i = 0;
    int q = 0;
    std::optional<double> sfdAngleRad;
    std::optional<double> phaseRad;
    int firstPathIndex = 0;
    std::optional<double> firstPathPowerDbm;
    std::optional<double> rxPowerDbm;
};

/// The measurements of one RPP report, antennas in order.
struct SessionMeasurement {
    qint64 frameId = 0;
    qint64 hostUs = 0;
    qint64 deviceUs = 0;
    int slot = 0;
    std::optional<int> boardId;     ///< from the RPP's board estimate
    std::optional<int> neighbourId; ///< likewise
    std::optional<double> rangeM;
    std::vector<SessionAntenna> antennas;
};

/// A markers row: a user's note or a sweep cell.
struct SessionMarker {
    qint64 id = 0;
    qint64 hostUs = 0;
    std::optional<int> slot;
    std::optional<int> boardId; ///< the slot's board
    std::string kind;           ///< "user", "sweep_cell", "link_lost", "link_back" (SessionSchema.h)
    std::string note;
    std::optional<qint64> cellIndex;
    std::optional<double> trueRangeM, panDeg, tiltDeg;
};

/// A swarm_poses row: one board's pose in a reference board's frame at one
/// update (the pose's host time is hostUs in seconds).
struct SessionSwarmPose {
    qint64 id = 0;
    qint64 hostUs = 0;
    SwarmPose pose;
};

/// A board_info row: a board's info as the recorder knew it, also when the
/// board sent it before the recording started (then no frame holds it).
struct SessionBoardInfo {
    qint64 hostUs = 0;
    int slot = 0;
    /// Nullopt: the row's JSON is no board_info (boardInfoFromRecordingJson).
    std::optional<proto::BoardInfo> info;
};

/// A gap in one board's frames: its port went away (a link_lost marker)
/// and opened again (link_back). An end is missing when the recording
/// started or stopped inside the gap.
struct SessionLinkGap {
    int slot = 0;
    std::optional<int> boardId;
    std::optional<qint64> lostUs;
    std::optional<qint64> backUs;

    /// From link_lost to link_back; nullopt without both ends.
    std::optional<double> durationS() const
    {
        if (!lostUs || !backUs)
            return std::nullopt;
        return (static_cast<double>(*backUs) - static_cast<double>(*lostUs)) / 1e6;
    }
};

/// A session recording opened read-only and validated: an SQLite file with
/// the schema-1 tables and a schema version this station knows. Every
/// error names the file and what is wrong with it (missing, empty, not
/// SQLite, truncated, damaged, foreign, another schema version, more than
/// session::kMaxBoards boards, locked by another process), and no input
/// crashes it. Reads stream: frames come in chunks, rows through a
/// visitor, so a long session never sits in memory whole.
///
/// A reader holds its own database connection: use it in the thread that
/// opened it.
class SessionReader {
public:
    static Result<std::unique_ptr<SessionReader>> open(const QString &path);
    /// The first check open() makes: nullopt when `path` names a readable
    /// file (a program may treat a wrong path unlike a wrong file).
    static std::optional<Error> checkPath(const QString &path);
    ~SessionReader();
    SessionReader(const SessionReader &) = delete;
    SessionReader &operator=(const SessionReader &) = delete;

    const QString &path() const { return m_path; }
    int schemaVersion() const { return m_schemaVersion; }

    Result<SessionSummary> summary();
    Result<std::vector<SessionBoard>> boards();
    /// The host times of the first and the last frame (nullopt without frames).
    Result<std::optional<std::pair<qint64, qint64>>> frameTimeRange();

    /// Up to `maxFrames` frames after `after`, in host-time order across
    /// every board (or of one slot); empty at the end. Indexed: a seek is
    /// a read from FramePosition::before(time).
    Result<std::vector<SessionFrame>> readFrames(FramePosition after, int maxFrames, std::optional<int> slot = {});
    /// Every frame of the given message types, in host-time order (the
    /// few board_info and param_value frames a replay restores on a seek).
    Result<std::vector<SessionFrame>> framesOfTypes(const std::vector<std::uint8_t> &types);

    /// Visitors return false to stop early. Rows in host-time order
    /// (estimates: board before station for the same RPP). Nullopt when
    /// every row was read.
    std::optional<Error> forEachEstimate(const std::function<bool(const SessionEstimate &)> &visit,
                                         std::optional<std::string> source = {});
    std::optional<Error> forEachMeasurement(const std::function<bool(const SessionMeasurement &)> &visit);
    std::optional<Error> forEachMarker(const std::function<bool(const SessionMarker &)> &visit,
                                       std::optional<std::string> kind = {});
    /// Every swarm pose in host-time order; none in a file older than
    /// version 3. A row whose status is no known word is an error.
    std::optional<Error> forEachSwarmPose(const std::function<bool(const SessionSwarmPose &)> &visit);

    /// Every board_info row, in host-time order.
    Result<std::vector<SessionBoardInfo>> boardInfos();

    /// The link_lost / link_back markers paired per slot, in host-time
    /// order of their first end.
    Result<std::vector<SessionLinkGap>> linkGaps();

    /// SQLite's quick_check over the whole file: nullopt when it passes.
    /// The error is one line, the first problem found and how many more;
    /// `details`, when given, receives every problem (at most 100), one a
    /// line, for a user who asks for them.
    std::optional<Error> checkIntegrity(std::vector<std::string> *details = nullptr);

private:
    SessionReader(QString path, QString connectionName, QSqlDatabase db);
    std::optional<Error> validate();
    /// Runs one SELECT and hands each row to `row` (false stops).
    std::optional<Error> streamRows(const QString &sql, const QVariantList &values, const QString &what,
                                    const std::function<bool(const QSqlQuery &)> &row);
    Error queryError(const QString &what, const QSqlQuery &query) const;
    /// "the file is locked by process 1234 (sqlite3) (database is locked)"
    /// when `error` is another connection's lock; else nullopt.
    std::optional<std::string> lockedBy(const QSqlError &error) const;
    Error fileError(const std::string &problem) const;

    QString m_path;
    QString m_connectionName;
    QSqlDatabase m_db;
    int m_schemaVersion = 0;
    std::optional<QSqlQuery> m_frameQuery;
    std::optional<QSqlQuery> m_slotFrameQuery;
};

} // namespace reloki
