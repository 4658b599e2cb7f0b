// The replay's pacing (device/ReplayLink's ReplayClock) over a damaged
// file's host times: the fuzzer's bytes written to a file and replayed as
// the station window replays one, each board through a BoardSession as
// the pipeline opens it (handshake, decoder): steps, seeks to the start, the middle
// and the end, paced play at 10x for a few ticks after each, then as fast
// as possible. Each step is bounded in wall time, so a replay that stops
// delivering is a slow input, not a hang of the target. Properties: an
// error names the file; the position stays within the recording; between
// two seeks every board's frames come out in host-time order.
#include "BoardSession.h"
#include "FuzzSessionFile.h"
#include "ReplayLink.h"

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QObject>
#include <QString>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace {

/// Links beyond this many boards are not opened (their frames are skipped,
/// as a closed port's are), so a file listing thousands stays quick.
constexpr std::size_t kMaxLinks = 8;
constexpr int kPacedWallMs = 25;  ///< two or three paced ticks
constexpr int kSettleWallMs = 20; ///< for links to open, a step to land
constexpr int kFastTurns = 64;    ///< as fast as possible: this many event-loop turns

/// Aborts naming the line of the property that failed.
void require(bool condition, int line = __builtin_LINE())
{
    if (condition)
        return;
    std::fprintf(stderr, "fuzz_replay_pacing.cpp:%d: property failed\n", line);
    std::abort();
}

QString g_path;

/// Runs the event loop for `ms` of wall time or until `done`.
void runFor(
    int ms, const std::function<bool()> &done = [] { return false; })
{
    QElapsedTimer wall;
    wall.start();
    while (!done() && wall.elapsed() < ms)
        QCoreApplication::processEvents(QEventLoop::AllEvents, 5);
}

struct Replay {
    std::unique_ptr<reloki::ReplayClock> clock;
    std::vector<std::unique_ptr<reloki::BoardSession>> sessions;
    std::vector<reloki::ReplayLink *> links;
    /// The host time of the last bytes delivered since the last seek.
    qint64 lastHostUs = std::numeric_limits<qint64>::min();

    ~Replay()
    {
        for (const auto &session : sessions)
            session->close();
    }

    void requirePositionInRange() const
    {
        require(clock->positionUs() >= clock->startUs() && clock->positionUs() <= clock->endUs());
    }
    void seek(qint64 hostUs)
    {
        // Before the seek: it restores each board's state at the new position.
        lastHostUs = std::numeric_limits<qint64>::min();
        clock->seek(hostUs);
        requirePositionInRange();
    }
};

void replay(Replay &r)
{
    reloki::ReplayClock &clock = *r.clock;
    require(clock.startUs() <= clock.endUs());
    (void)clock.durationUs(); // what the window's slider and `reloki replay` show
    for (const reloki::SessionBoard &board : clock.boards()) {
        if (r.links.size() == kMaxLinks)
            break;
        std::unique_ptr<reloki::ReplayLink> link = clock.createLink(board.slot);
        r.links.push_back(link.get());
        QObject::connect(link.get(), &reloki::Link::bytesReceived, link.get(), [&r](const QByteArray &, qint64 hostUs) {
            require(hostUs >= r.lastHostUs); // in host-time order across every board
            r.lastHostUs = hostUs;
        });
        r.sessions.push_back(std::make_unique<reloki::BoardSession>(std::move(link)));
        r.sessions.back()->start();
    }
    QObject::connect(&clock, &reloki::ReplayClock::errorOccurred, &clock,
                     [](const QString &message) { require(message.contains(g_path)); });
    runFor(kSettleWallMs, [&r] {
        for (const reloki::ReplayLink *link : r.links)
            if (!link->isOpen())
                return false;
        return true;
    });

    for (int step = 0; step < 3; ++step) {
        clock.stepRpp();
        runFor(1);
        r.requirePositionInRange();
    }
    // The middle without overflow, whatever the two ends.
    const qint64 middle = clock.startUs() / 2 + clock.endUs() / 2;
    const qint64 beforeEnd = std::max(clock.startUs(), clock.endUs() - (clock.endUs() > clock.startUs() ? 1 : 0));
    for (const qint64 target : {clock.startUs(), middle, beforeEnd, clock.endUs()}) {
        r.seek(target);
        // Play at the end starts again from the beginning.
        const bool restarts = clock.atEnd();
        clock.setSpeed(reloki::ReplayClock::kMaxSpeed);
        clock.play();
        runFor(kPacedWallMs);
        clock.pause();
        r.requirePositionInRange();
        require(restarts || clock.positionUs() >= std::clamp(target, clock.startUs(), clock.endUs()));
    }
    r.seek(clock.startUs());
    clock.setAsFastAsPossible(true);
    clock.play();
    for (int turn = 0; turn < kFastTurns && clock.isPlaying(); ++turn)
        QCoreApplication::processEvents();
    clock.pause();
    r.requirePositionInRange();
}

} // namespace

extern "C" int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    reloki::fuzz::initializeSessionFile(argc, argv);
    g_path = reloki::fuzz::sessionFilePath();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    reloki::fuzz::writeSessionFile(data, size);
    reloki::Result<std::unique_ptr<reloki::ReplayClock>> opened = reloki::ReplayClock::open(g_path);
    if (!opened) {
        require(opened.error().find(g_path.toStdString()) != std::string::npos);
        return 0;
    }
    Replay r;
    r.clock = std::move(opened).value();
    replay(r);
    return 0;
}
