#pragma once

#include "FrameDecoder.h"
#include "Link.h"
#include "Messages.h"
#include "Result.h"

#include <QElapsedTimer>
#include <QObject>

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace reloki {

struct ConformanceOptions {
    double listenS = 10.0;    ///< how long the stream is watched before the requests
    bool allowWrites = false; ///< also set, save, reset and reboot (everything is restored at the end)
    int answerTimeoutMs = 2000;
    /// Set (from a signal handler): the checks end at once, and whatever
    /// was written is still put back before run() returns.
    const std::atomic<bool> *stopRequested = nullptr;
    /// The seq of the suite's first request. Beside a live session on the
    /// same port (the window's check) it starts far from the session's own
    /// numbers, so that neither takes the other's acks.
    std::uint16_t firstRequestSeq = 0;
    /// What a person turns on to allow the write checks, as a report of
    /// the checks left out names it.
    std::string allowWritesName = "--allow-writes";
    /// Called as each stage of stages() starts, with its index.
    std::function<void(std::size_t stage)> onStage;
};

/// One step of the suite and the requirements it checks; stream rules are
/// settled only when the run ends.
struct ConformanceStage {
    std::string what; ///< "listening to the stream", for a person
    std::vector<std::string> requirements;
};

/// The outcome of one numbered requirement of docs/protocol.md.
struct RequirementResult {
    std::string id; ///< "R7"
    bool ok = false;
    std::string seen; ///< what the board did, for a person
};

/// The station's conformance test of a board against docs/protocol.md:
/// listens to the stream (framing, CRC, sequence and time, rates, field
/// ranges), asks for board info and the parameters, sends requests the
/// board cannot read, and with allowWrites also sets, saves, resets and
/// reboots, putting every parameter back afterwards. One result per
/// requirement id. run() blocks, turning the event loop while it waits.
class ConformanceSuite : public QObject {
public:
    ConformanceSuite(Link &link, ConformanceOptions options);

    /// Every requirement id the suite checks, in order ("R1".."R22"):
    /// the ids docs/protocol.md numbers.
    static std::span<const std::string_view> requirementIds();
    /// The stages run() goes through, in order (the writes only when allowed).
    static std::vector<ConformanceStage> stages(bool allowWrites);

    /// Opens the link and runs every check; the error when the link cannot
    /// be opened.
    Result<std::vector<RequirementResult>> run();

private:
    /// One good-CRC frame from the board; `decoded` false when it carried
    /// no message (an unknown type or a payload that does not decode).
    struct Observed {
        proto::DecodedFrame frame;
        bool decoded = true;
    };
    /// A requirement's verdict so far: ok until a violation is noted.
    struct Verdict {
        bool checked = false;
        std::vector<std::string> violations;
        std::string seen;
    };

    void onBytes(const QByteArray &bytes);
    void observe(Observed observed);
    void checkMessageFields(const proto::Message &message);
    std::uint16_t send(const proto::Message &message);
    void sendRaw(std::uint8_t type, std::span<const std::uint8_t> payload);
    bool waitUntil(const std::function<bool()> &done, int timeoutMs);
    /// Calls `visit` with every T the board sent from m_observed[from] on,
    /// until it returns true; the index of that message.
    template <typename T>
    std::optional<std::size_t> findSince(std::size_t from, const std::function<bool(const T &)> &visit) const;
    /// The acks answering the request sent with `seq`.
    std::optional<proto::Ack> ackFor(std::uint16_t seq, std::size_t from) const;
    /// Waits for the ack of the request sent as `seq` (frames from `from` on).
    std::optional<proto::Ack> awaitAck(std::uint16_t seq, std::size_t from);
    std::optional<proto::ParamWireValue> getParameter(const std::string &name);

    void listen();
    void checkBoardInfoAndParameters();
    void checkUnreadableRequests();
    void checkCirLimit();
    void checkWrites();
    void checkSetInRange(const std::string &name, const proto::ParamWireValue &original);
    void checkSetRefusals(const std::string &name, const proto::ParamWireValue &original);
    void checkCommandsAndReboot();
    void restoreParameters();
    std::vector<RequirementResult> results();

    void violate(std::string_view id, std::string what);
    void pass(std::string_view id, std::string seen);
    void startStage(std::size_t stage);
    std::string needsWrites() const { return "not checked: needs " + m_options.allowWritesName; }

    Link &m_link;
    ConformanceOptions m_options;
    proto::FrameDecoder m_decoder;
    std::vector<std::uint8_t> m_held; ///< bytes waiting for the rest of a frame before the CRC probe
    std::uint64_t m_wrongCrcInit = 0; ///< frames whose CRC checks only with initial value 0
    std::vector<Observed> m_observed;
    std::map<std::string, Verdict, std::less<>> m_verdicts;
    QElapsedTimer m_clock;
    std::uint16_t m_txSeq = 0;
    bool m_linkFailed = false;
    bool m_restoring = false; ///< putting parameters back: a stop waits for it
    /// A stop was asked for and nothing is being put back.
    bool stopping() const;
    QString m_linkError;

    // The stream's history, for the sequence, time and rate rules.
    std::optional<proto::LinkCounters> m_countersAtFirstFrame;
    std::optional<Observed> m_previous;
    bool m_rebootRequested = false;
    int m_resetsSeen = 0;
    bool m_expectBootLog = false;
    std::optional<std::uint64_t> m_lastHealthUs; ///< time_us of the last health report
    std::vector<double> m_healthGapsMs;
    std::uint64_t m_frames = 0;
    std::uint64_t m_stringsChecked = 0;
    std::uint64_t m_reportsChecked = 0;

    // What the board held when the run started, to put it back.
    std::vector<proto::ParamValue> m_initialParameters;
    bool m_saved = false;
};

} // namespace reloki
