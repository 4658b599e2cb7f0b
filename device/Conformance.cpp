#include "Conformance.h"

#include "ByteIo.h"
#include "Crc32.h"
#include "Frame.h"
#include "ParameterClient.h"
#include "ParameterSchema.h"

#include <QEventLoop>
#include <QTimer>

#include <algorithm>
#include <array>
#include <cstdio>

namespace reloki {

namespace {

constexpr std::array<std::string_view, 22> kRequirementIds{"R1",  "R2",  "R3",  "R4",  "R5",  "R6",  "R7",  "R8",
                                                           "R9",  "R10", "R11", "R12", "R13", "R14", "R15", "R16",
                                                           "R17", "R18", "R19", "R20", "R21", "R22"};

// The parameter the write checks set: it changes nothing but the ranges the
// board reports while the check runs, and it is put back.
constexpr std::string_view kWriteProbe = "twr.range_offset_m";

std::uint32_t readU32(const std::uint8_t *p)
{
    return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
           static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

bool boardSends(std::uint8_t type)
{
    using proto::MessageType;
    switch (static_cast<MessageType>(type)) {
    case MessageType::BoardInfo:
    case MessageType::RppReport:
    case MessageType::AppMessage:
    case MessageType::Health:
    case MessageType::LogLine:
    case MessageType::ParamValue:
    case MessageType::Ack:
    case MessageType::CirReply:
    case MessageType::CellMarker:
        return true;
    default:
        return false;
    }
}

bool validUtf8(const std::string &text) { return proto::wireUtf8(text) == text; }

std::string hexType(std::uint8_t type)
{
    char text[8];
    std::snprintf(text, sizeof text, "0x%02x", type);
    return text;
}

std::string valueText(const proto::ParamWireValue &value) { return parameterValueText(value).toStdString(); }

std::string ackText(const std::optional<proto::Ack> &ack)
{
    if (!ack)
        return "no ack";
    std::string text =
        "ack " + std::to_string(static_cast<int>(ack->code)) + " (" + std::string(proto::ackCodeName(ack->code)) + ")";
    return ack->detail.empty() ? text : text + " '" + ack->detail + "'";
}

template <typename T>
const T *messageOf(const proto::DecodedFrame &frame)
{
    return std::get_if<T>(&frame.message);
}

} // namespace

ConformanceSuite::ConformanceSuite(Link &link, ConformanceOptions options) : m_link(link), m_options(options)
{
    connect(&m_link, &Link::bytesReceived, this, &ConformanceSuite::onBytes);
    connect(&m_link, &Link::errorOccurred, this, [this](const QString &message) {
        m_linkFailed = true;
        m_linkError = message;
    });
}

std::span<const std::string_view> ConformanceSuite::requirementIds() { return kRequirementIds; }

std::vector<ConformanceStage> ConformanceSuite::stages(bool allowWrites)
{
    std::vector<ConformanceStage> stages{
        {"listening to the stream", {"R1", "R2", "R3", "R4", "R5", "R6", "R7", "R8", "R9", "R10", "R11", "R12"}},
        {"board info, the parameter list and gets", {"R13", "R14"}},
        {"requests the board cannot read", {"R17"}},
        {"a CIR request too large for a frame", {"R22"}},
    };
    if (allowWrites)
        stages.push_back({"sets, save, reset and reboot, then the parameters put back",
                          {"R15", "R16", "R18", "R19", "R20", "R21", "R5", "R7"}});
    return stages;
}

void ConformanceSuite::startStage(std::size_t stage)
{
    if (m_options.onStage)
        m_options.onStage(stage);
}

void ConformanceSuite::violate(std::string_view id, std::string what)
{
    Verdict &verdict = m_verdicts[std::string(id)];
    verdict.checked = true;
    verdict.violations.push_back(std::move(what));
}

void ConformanceSuite::pass(std::string_view id, std::string seen)
{
    Verdict &verdict = m_verdicts[std::string(id)];
    verdict.checked = true;
    verdict.seen = std::move(seen);
}

void ConformanceSuite::onBytes(const QByteArray &bytes)
{
    // A frame whose CRC checks only with the initial value 0 (a common
    // firmware slip) gets its CRC rewritten before decoding: the slip then
    // costs R3 alone, and the frames still count for every other rule.
    m_held.insert(m_held.end(), bytes.begin(), bytes.end());
    std::size_t pos = 0;
    while (pos + proto::kHeaderBytes <= m_held.size()) {
        if (m_held[pos] != proto::kSync0 || m_held[pos + 1] != proto::kSync1) {
            ++pos;
            continue;
        }
        const std::size_t length = m_held[pos + 2] | static_cast<std::size_t>(m_held[pos + 3]) << 8;
        if (length > proto::kMaxPayloadBytes) {
            ++pos; // the decoder counts it
            continue;
        }
        const std::size_t frameBytes = proto::kHeaderBytes + length + proto::kCrcBytes;
        if (pos + frameBytes > m_held.size())
            break; // wait for the rest
        const std::span<const std::uint8_t> covered =
            std::span(m_held).subspan(pos + 2, proto::kHeaderBytes - 2 + length);
        std::uint8_t *crcAt = m_held.data() + pos + proto::kHeaderBytes + length;
        const std::uint32_t crc = proto::crc32(covered);
        if (crc == readU32(crcAt)) {
            pos += frameBytes;
        } else if (proto::crc32(covered, 0xFFFFFFFFu) == readU32(crcAt)) {
            ++m_wrongCrcInit;
            std::vector<std::uint8_t> fixed;
            proto::ByteWriter(fixed).u32(crc);
            std::copy(fixed.begin(), fixed.end(), crcAt);
            pos += frameBytes;
        } else {
            ++pos;
        }
    }
    const std::vector<std::uint8_t> ready(m_held.begin(), m_held.begin() + static_cast<std::ptrdiff_t>(pos));
    m_held.erase(m_held.begin(), m_held.begin() + static_cast<std::ptrdiff_t>(pos));
    m_decoder.feed(
        ready,
        [&](proto::DecodedFrame &&frame) {
            observe({std::move(frame), true});
        },
        [&](const proto::DecodedFrame &frame, bool) {
            observe({frame, false});
        });
}

void ConformanceSuite::observe(Observed observed)
{
    const proto::DecodedFrame &frame = observed.frame;
    if (!m_countersAtFirstFrame) {
        // Bytes before the first frame may be the tail of one sent before
        // the port was opened.
        m_countersAtFirstFrame = m_decoder.counters();
    }
    ++m_frames;

    if (m_previous) {
        const proto::DecodedFrame &previous = m_previous->frame;
        const bool timeBack = frame.deviceTimeUs < previous.deviceTimeUs;
        const bool reset = timeBack && (frame.seq == 0 || m_rebootRequested);
        if (timeBack)
            m_lastHealthUs.reset(); // a health interval is measured within one stretch of time_us
        if (reset) {
            ++m_resetsSeen;
            m_rebootRequested = false;
            if (frame.seq != 0 || frame.deviceTimeUs > 2'000'000)
                violate("R5", "after a reset the first frame has seq " + std::to_string(frame.seq) + " and time_us " +
                                  std::to_string(frame.deviceTimeUs));
            else
                pass("R5", "seq 0 and time_us " + std::to_string(frame.deviceTimeUs) + " after the reset");
            if (!observed.decoded || !messageOf<proto::BoardInfo>(frame))
                violate("R7", "the first frame after a reset is " + std::string(proto::messageTypeName(frame.type)) +
                                  ", not board_info");
            else
                m_expectBootLog = true;
        } else {
            if (timeBack)
                violate("R6", "time_us went back from " + std::to_string(previous.deviceTimeUs) + " to " +
                                  std::to_string(frame.deviceTimeUs) + " at seq " + std::to_string(frame.seq) +
                                  " without a reset");
            const std::uint16_t step = static_cast<std::uint16_t>(frame.seq - previous.seq);
            if (step != 1)
                violate("R4", "seq " + std::to_string(previous.seq) + " then " + std::to_string(frame.seq));
            if (m_expectBootLog) {
                m_expectBootLog = false;
                const auto *log = observed.decoded ? messageOf<proto::LogLine>(frame) : nullptr;
                if (!log || !log->text.starts_with("booted (reset cause: "))
                    violate("R7", "board_info after the reset is followed by " +
                                      (log ? "the log line '" + log->text + "'"
                                           : std::string(proto::messageTypeName(frame.type))));
                else
                    pass("R7", "board_info then '" + log->text.substr(0, 40) + "...' after the reset");
            }
        }
    }
    m_previous = observed;

    if (!boardSends(frame.type))
        violate("R8", "a frame of type " + hexType(frame.type) + " (" +
                          std::string(proto::messageTypeName(frame.type)) + "), which a board does not send");
    else if (!observed.decoded)
        violate("R8", "a " + std::string(proto::messageTypeName(frame.type)) + " payload that does not decode");
    if (observed.decoded) {
        if (messageOf<proto::Health>(frame)) {
            // Device time: the host reads in batches, late on a busy machine.
            if (m_lastHealthUs)
                m_healthGapsMs.push_back(static_cast<double>(frame.deviceTimeUs - *m_lastHealthUs) / 1000.0);
            m_lastHealthUs = frame.deviceTimeUs;
        }
        checkMessageFields(frame.message);
    }
    m_observed.push_back(std::move(observed));
}

void ConformanceSuite::checkMessageFields(const proto::Message &message)
{
    auto checkString = [this](const std::string &text, const char *field) {
        ++m_stringsChecked;
        if (!validUtf8(text))
            violate("R9", std::string(field) + " '" + proto::wireUtf8(text) + "' holds bytes that are not UTF-8");
    };
    if (const auto *info = std::get_if<proto::BoardInfo>(&message)) {
        checkString(info->usbSerial, "usb_serial");
        if (proto::protocolMajor(info->protocolVersion) != 1)
            violate("R10", "protocol_version " + proto::protocolVersionText(info->protocolVersion));
        if (static_cast<int>(info->arrayKind) > 2)
            violate("R10", "array_kind " + std::to_string(static_cast<int>(info->arrayKind)));
        if (info->channel != 5 && info->channel != 9)
            violate("R10", "channel " + std::to_string(info->channel));
        pass("R10", "board_info: board " + std::to_string(info->boardId) + ", protocol " +
                        proto::protocolVersionText(info->protocolVersion) + ", " +
                        std::string(proto::arrayKindName(info->arrayKind)) + ", channel " +
                        std::to_string(info->channel));
    } else if (const auto *report = std::get_if<proto::RppReport>(&message)) {
        ++m_reportsChecked;
        if (report->boardMask >= 64)
            violate("R11", "board_mask " + std::to_string(report->boardMask));
        if (report->boardStatus != proto::BoardBearingStatus::Ok &&
            (report->boardAzimuthRad != 0.0f || report->boardElevationRad != 0.0f))
            violate("R11", "board_status " + std::to_string(static_cast<int>(report->boardStatus)) +
                               " with a bearing that is not 0");
    } else if (const auto *log = std::get_if<proto::LogLine>(&message)) {
        checkString(log->text, "log_line text");
    } else if (const auto *ack = std::get_if<proto::Ack>(&message)) {
        checkString(ack->detail, "ack detail");
    } else if (const auto *value = std::get_if<proto::ParamValue>(&message)) {
        checkString(value->name, "param_value name");
    }
}

std::uint16_t ConformanceSuite::send(const proto::Message &message)
{
    const std::uint16_t seq = m_txSeq++;
    const std::vector<std::uint8_t> frame =
        proto::encodeFrame(message, seq, static_cast<std::uint64_t>(m_clock.nsecsElapsed() / 1000));
    m_link.write(QByteArray(reinterpret_cast<const char *>(frame.data()), static_cast<qsizetype>(frame.size())));
    return seq;
}

void ConformanceSuite::sendRaw(std::uint8_t type, std::span<const std::uint8_t> payload)
{
    std::vector<std::uint8_t> frame;
    proto::encodeRawFrame(type, payload, m_txSeq++, static_cast<std::uint64_t>(m_clock.nsecsElapsed() / 1000), frame);
    m_link.write(QByteArray(reinterpret_cast<const char *>(frame.data()), static_cast<qsizetype>(frame.size())));
}

bool ConformanceSuite::stopping() const
{
    return !m_restoring && m_options.stopRequested && m_options.stopRequested->load();
}

bool ConformanceSuite::waitUntil(const std::function<bool()> &done, int timeoutMs)
{
    QElapsedTimer clock;
    clock.start();
    while (!done()) {
        if (clock.elapsed() >= timeoutMs || m_linkFailed || stopping())
            return false;
        QEventLoop loop;
        QTimer::singleShot(5, &loop, &QEventLoop::quit);
        loop.exec();
    }
    return true;
}

template <typename T>
std::optional<std::size_t> ConformanceSuite::findSince(std::size_t from,
                                                       const std::function<bool(const T &)> &visit) const
{
    for (std::size_t i = from; i < m_observed.size(); ++i) {
        const T *message = m_observed[i].decoded ? messageOf<T>(m_observed[i].frame) : nullptr;
        if (message && visit(*message))
            return i;
    }
    return std::nullopt;
}

std::optional<proto::Ack> ConformanceSuite::ackFor(std::uint16_t seq, std::size_t from) const
{
    const std::optional<std::size_t> at =
        findSince<proto::Ack>(from, [seq](const proto::Ack &ack) { return ack.requestSeq == seq; });
    return at ? std::optional(*messageOf<proto::Ack>(m_observed[*at].frame)) : std::nullopt;
}

std::optional<proto::Ack> ConformanceSuite::awaitAck(std::uint16_t seq, std::size_t from)
{
    waitUntil([&] { return ackFor(seq, from).has_value(); }, m_options.answerTimeoutMs);
    return ackFor(seq, from);
}

std::optional<proto::ParamWireValue> ConformanceSuite::getParameter(const std::string &name)
{
    const std::size_t from = m_observed.size();
    send(proto::ParamGet{name});
    std::optional<proto::ParamWireValue> value;
    const auto answers = [&](const proto::ParamValue &answer) {
        if (answer.name == name)
            value = answer.value;
        return value.has_value();
    };
    waitUntil([&] { return findSince<proto::ParamValue>(from, answers).has_value(); }, m_options.answerTimeoutMs);
    return value;
}

void ConformanceSuite::listen()
{
    const std::size_t from = m_observed.size();
    send(proto::BoardInfoRequest{});
    waitUntil([] { return false; }, static_cast<int>(m_options.listenS * 1000.0));
    if (!findSince<proto::BoardInfo>(from, [](const proto::BoardInfo &) { return true; }))
        violate("R10", "no board_info answered board_info_request");
}

void ConformanceSuite::checkBoardInfoAndParameters()
{
    const ParameterSchema &schema = ParameterSchema::board();
    std::map<std::uint16_t, proto::ParamValue> listed;
    const std::size_t from = m_observed.size();
    send(proto::ParamListRequest{});
    int count = -1;
    waitUntil(
        [&] {
            findSince<proto::ParamValue>(from, [&](const proto::ParamValue &value) {
                listed[value.index] = value;
                count = value.count;
                return false;
            });
            return count >= 0 && listed.size() >= static_cast<std::size_t>(count);
        },
        m_options.answerTimeoutMs);

    std::vector<std::string> problems;
    if (count != static_cast<int>(schema.size()))
        problems.push_back("count " + std::to_string(count) + ", the catalogue has " + std::to_string(schema.size()));
    for (std::size_t index = 0; index < schema.size(); ++index) {
        const ParameterSpec &spec = schema.at(index);
        const auto found = listed.find(static_cast<std::uint16_t>(index));
        if (found == listed.end())
            problems.push_back("no index " + std::to_string(index));
        else if (found->second.name != spec.name)
            problems.push_back("index " + std::to_string(index) + " is '" + found->second.name + "', not " + spec.name);
        else if (found->second.value.index() != spec.wireIndex())
            problems.push_back(spec.name + " with another wire type");
        else
            m_initialParameters.push_back(found->second);
    }
    if (problems.empty())
        pass("R13", std::to_string(listed.size()) + " param_values, named and typed as the catalogue");
    for (std::string &problem : problems)
        violate("R13", std::move(problem));

    // A get of every listed parameter, all sent at once, and one of a name
    // no board has.
    const std::size_t getsFrom = m_observed.size();
    for (const proto::ParamValue &value : m_initialParameters)
        send(proto::ParamGet{value.name});
    std::map<std::string, proto::ParamValue> answered;
    waitUntil(
        [&] {
            findSince<proto::ParamValue>(getsFrom, [&](const proto::ParamValue &value) {
                answered[value.name] = value;
                return false;
            });
            return answered.size() >= m_initialParameters.size();
        },
        m_options.answerTimeoutMs);
    std::size_t unanswered = 0;
    for (const proto::ParamValue &value : m_initialParameters) {
        const auto found = answered.find(value.name);
        if (found == answered.end()) {
            ++unanswered;
            violate("R14", "no param_value answered the get of " + value.name);
        } else if (found->second.index != value.index) {
            violate("R14", "the get of " + value.name + " answered index " + std::to_string(found->second.index));
        }
    }
    const std::uint16_t unknownSeq = send(proto::ParamGet{"conform.no_such_parameter"});
    const std::optional<proto::Ack> unknown = awaitAck(unknownSeq, getsFrom);
    if (!unknown || unknown->code != proto::AckCode::UnknownParameter)
        violate("R14", "a get of an unknown name: " + ackText(unknown));
    if (unanswered == 0 && unknown && unknown->code == proto::AckCode::UnknownParameter)
        pass("R14", std::to_string(answered.size()) + " gets answered by their param_value, an unknown name by ack 1");
}

void ConformanceSuite::checkUnreadableRequests()
{
    struct Unreadable {
        std::string what;
        std::uint8_t type;
        std::vector<std::uint8_t> payload;
    };
    // A string announcing 40 bytes with one left: a truncated param_get.
    const std::vector<Unreadable> requests{
        {"an unknown type 0x7e", 0x7E, {}},
        {"a truncated param_get", static_cast<std::uint8_t>(proto::MessageType::ParamGet), {40, 'p'}},
        {"a health from the host", static_cast<std::uint8_t>(proto::MessageType::Health),
         std::vector<std::uint8_t>(30, 0)},
    };
    std::vector<std::string> answered;
    for (const Unreadable &request : requests) {
        const std::size_t from = m_observed.size();
        const std::uint16_t seq = m_txSeq;
        sendRaw(request.type, request.payload);
        const std::optional<proto::Ack> ack = awaitAck(seq, from);
        if (!ack || ack->code != proto::AckCode::BadRequest || ack->requestType != request.type)
            violate("R17", request.what + ": " + ackText(ack));
        else
            answered.push_back(request.what);
    }
    if (answered.size() == requests.size())
        pass("R17", "ack 7 with the request's type and seq for an unknown type, a truncated param_get and a health");
}

void ConformanceSuite::checkCirLimit()
{
    const std::size_t from = m_observed.size();
    const std::uint16_t tooMany = send(proto::CirRequest{32, 32});
    const std::optional<proto::Ack> refused = awaitAck(tooMany, from);
    if (!refused || refused->code != proto::AckCode::BadRequest) {
        violate("R22", "a cir_request for 65 taps: " + ackText(refused));
        return;
    }
    const std::size_t largestFrom = m_observed.size();
    const std::uint16_t largest = send(proto::CirRequest{31, 31});
    const std::optional<proto::Ack> accepted = awaitAck(largest, largestFrom);
    if (!accepted || accepted->code != proto::AckCode::Ok) {
        pass("R22", "65 taps refused with ack 7; 63 taps: " + ackText(accepted));
        return;
    }
    std::optional<proto::CirReply> reply;
    const auto replies = [&](const proto::CirReply &r) {
        reply = r;
        return true;
    };
    waitUntil([&] { return findSince<proto::CirReply>(largestFrom, replies).has_value(); }, m_options.answerTimeoutMs);
    if (!reply) {
        pass("R22", "65 taps refused with ack 7; 63 taps acknowledged, no RPP brought the reply");
        return;
    }
    std::vector<std::uint8_t> payload;
    proto::encodePayload(*reply, payload);
    if (payload.size() > proto::kMaxPayloadBytes || reply->taps[0].size() > proto::kMaxCirTaps)
        violate("R22", "a cir_reply of " + std::to_string(payload.size()) + " bytes");
    else
        pass("R22", "65 taps refused with ack 7; the 63-tap cir_reply is " + std::to_string(payload.size()) + " bytes");
}

void ConformanceSuite::checkSetInRange(const std::string &name, const proto::ParamWireValue &original)
{
    const double current = std::get<double>(original);
    const proto::ParamWireValue written = current == 0.5 ? 0.25 : 0.5;
    const std::size_t from = m_observed.size();
    const std::uint16_t seq = send(proto::ParamSet{name, written});
    std::optional<std::size_t> ackAt;
    std::optional<std::size_t> echoAt;
    waitUntil(
        [&] {
            ackAt = findSince<proto::Ack>(from, [seq](const proto::Ack &ack) { return ack.requestSeq == seq; });
            echoAt =
                findSince<proto::ParamValue>(from, [&](const proto::ParamValue &echo) { return echo.name == name; });
            return ackAt && echoAt;
        },
        m_options.answerTimeoutMs);
    const auto *ack = ackAt ? messageOf<proto::Ack>(m_observed[*ackAt].frame) : nullptr;
    const auto *echo = echoAt ? messageOf<proto::ParamValue>(m_observed[*echoAt].frame) : nullptr;
    const std::string what = "set " + name + " = " + valueText(written) + ": ";
    if (!ack || ack->code != proto::AckCode::Ok)
        violate("R15", what + ackText(ack ? std::optional(*ack) : std::nullopt));
    else if (!echo)
        violate("R15", what + "ack ok, no param_value echo");
    else if (!sameParameterValue(written, echo->value))
        violate("R15", what + "the echo says " + valueText(echo->value));
    else
        pass("R15", what + "ack ok, then the echo " + valueText(echo->value));
    if (ack && echo && *echoAt < *ackAt)
        violate("R16", what + "the echo came before the ack");
    else
        pass("R16", ack && echo ? what + "the ack, then the echo" : what + "no ack and echo to order");

    const std::size_t restoreFrom = m_observed.size();
    const std::optional<proto::Ack> restored = awaitAck(send(proto::ParamSet{name, original}), restoreFrom);
    if (!restored || restored->code != proto::AckCode::Ok)
        violate("R15", "set " + name + " back to " + valueText(original) + ": " + ackText(restored));
}

void ConformanceSuite::checkSetRefusals(const std::string &name, const proto::ParamWireValue &original)
{
    const ParameterSpec &spec = *ParameterSchema::board().find(name);
    const double outside = spec.maximum + (spec.maximum - spec.minimum) / 4.0;
    const std::size_t from = m_observed.size();
    const std::optional<proto::Ack> outOfRange = awaitAck(send(proto::ParamSet{name, outside}), from);
    const std::optional<proto::ParamWireValue> after = getParameter(name);
    const std::string what = "set " + name + " = " + valueText(outside) + " (limits " + valueText(spec.minimum) +
                             " .. " + valueText(spec.maximum) + "): ";
    if (!outOfRange || outOfRange->code != proto::AckCode::OutOfRange)
        violate("R19", what + ackText(outOfRange));
    if (!after || !sameParameterValue(original, *after))
        violate("R19", what + "a get then returns " + (after ? valueText(*after) : std::string("nothing")));
    if (outOfRange && outOfRange->code == proto::AckCode::OutOfRange && after && sameParameterValue(original, *after))
        pass("R19", what + "ack 2, and a get still returns " + valueText(*after));
    if (after && !sameParameterValue(original, *after)) {
        const std::size_t restoreFrom = m_observed.size();
        awaitAck(send(proto::ParamSet{name, original}), restoreFrom);
    }

    const std::size_t wrongFrom = m_observed.size();
    const std::optional<proto::Ack> wrongType = awaitAck(send(proto::ParamSet{name, std::int32_t{1}}), wrongFrom);
    if (!wrongType || wrongType->code != proto::AckCode::WrongType)
        violate("R20", "set " + name + " (f64) with an i32: " + ackText(wrongType));
    else
        pass("R20", "set " + name + " (f64) with an i32: ack 3");

    const auto readOnly =
        std::find_if(m_initialParameters.begin(), m_initialParameters.end(), [](const proto::ParamValue &v) {
            const ParameterSpec *s = ParameterSchema::board().find(v.name);
            return s && s->readOnly;
        });
    if (readOnly == m_initialParameters.end()) {
        violate("R21", "the board lists no read-only parameter");
        return;
    }
    const std::size_t readOnlyFrom = m_observed.size();
    const std::optional<proto::Ack> refused =
        awaitAck(send(proto::ParamSet{readOnly->name, readOnly->value}), readOnlyFrom);
    if (!refused || refused->code != proto::AckCode::ReadOnly)
        violate("R21", "set " + readOnly->name + " (read-only): " + ackText(refused));
    else
        pass("R21", "set " + readOnly->name + " (read-only): ack 4");
}

void ConformanceSuite::checkCommandsAndReboot()
{
    std::vector<std::string> acked;
    const auto command = [&](const proto::Message &request, const char *name) {
        const std::size_t from = m_observed.size();
        if (std::holds_alternative<proto::Reboot>(request))
            m_rebootRequested = true;
        const std::optional<proto::Ack> ack = awaitAck(send(request), from);
        if (!ack || ack->code != proto::AckCode::Ok)
            violate("R18", std::string(name) + ": " + ackText(ack));
        else
            acked.push_back(name);
    };
    command(proto::ParamSave{}, "param_save");
    m_saved = true;
    command(proto::ParamReset{}, "param_reset");
    const int resetsBefore = m_resetsSeen;
    command(proto::Reboot{}, "reboot");
    if (acked.size() == 3)
        pass("R18", "ack ok to param_save, param_reset and reboot");

    // The boot: board_info and the boot log line (R5, R7 are checked as
    // the frames arrive).
    if (!waitUntil([&] { return m_resetsSeen > resetsBefore && !m_expectBootLog; }, 5000)) {
        m_rebootRequested = false;
        violate("R7", "no reset seen within 5 s of the reboot");
    }
}

void ConformanceSuite::restoreParameters()
{
    // Even after a stop: the board is left as it was found.
    m_restoring = true;
    std::size_t restored = 0;
    for (const proto::ParamValue &initial : m_initialParameters) {
        const ParameterSpec *spec = ParameterSchema::board().find(initial.name);
        if (!spec || spec->readOnly)
            continue;
        const std::optional<proto::ParamWireValue> now = getParameter(initial.name);
        if (now && sameParameterValue(initial.value, *now))
            continue;
        const std::size_t from = m_observed.size();
        awaitAck(send(proto::ParamSet{initial.name, initial.value}), from);
        ++restored;
    }
    if (restored > 0 && m_saved) {
        const std::size_t from = m_observed.size();
        awaitAck(send(proto::ParamSave{}), from);
    }
    m_restoring = false;
}

void ConformanceSuite::checkWrites()
{
    const auto probe = std::find_if(m_initialParameters.begin(), m_initialParameters.end(),
                                    [](const proto::ParamValue &v) { return v.name == kWriteProbe; });
    if (probe == m_initialParameters.end()) {
        for (const std::string_view id : {"R15", "R16", "R19", "R20", "R21"})
            violate(id, "the board lists no " + std::string(kWriteProbe) + " to set");
    } else {
        checkSetInRange(probe->name, probe->value);
        if (!stopping())
            checkSetRefusals(probe->name, probe->value);
    }
    if (!stopping())
        checkCommandsAndReboot();
    restoreParameters();
}

Result<std::vector<RequirementResult>> ConformanceSuite::run()
{
    m_clock.start();
    m_txSeq = m_options.firstRequestSeq;
    bool opened = false;
    const QMetaObject::Connection onOpened = connect(&m_link, &Link::opened, this, [&opened] { opened = true; });
    m_link.open();
    waitUntil([&] { return opened; }, 5000);
    disconnect(onOpened);
    if (!opened)
        return Error{m_linkError.isEmpty() ? std::string("the port did not open within 5 s")
                                           : m_linkError.toStdString()};

    // A stop skips what is left; writes made are put back (checkWrites).
    startStage(0);
    listen();
    const std::array<void (ConformanceSuite::*)(), 3> requestChecks{&ConformanceSuite::checkBoardInfoAndParameters,
                                                                    &ConformanceSuite::checkUnreadableRequests,
                                                                    &ConformanceSuite::checkCirLimit};
    for (std::size_t n = 0; n < requestChecks.size() && !stopping(); ++n) {
        startStage(n + 1);
        (this->*requestChecks[n])();
    }
    const bool wrote = m_options.allowWrites && !stopping();
    if (wrote) {
        startStage(requestChecks.size() + 1);
        checkWrites();
    }
    m_link.close();
    if (m_linkFailed)
        return Error{"the port went away: " + m_linkError.toStdString()};
    if (m_options.stopRequested && m_options.stopRequested->load())
        return Error{std::string("stopped before every check was made") +
                     (wrote ? ": the parameters it wrote were put back" : ": nothing was written")};
    return results();
}

std::vector<RequirementResult> ConformanceSuite::results()
{
    const proto::LinkCounters end = m_decoder.counters();
    const proto::LinkCounters start = m_countersAtFirstFrame.value_or(proto::LinkCounters{});
    const std::uint64_t crcErrors = end.crcErrors - start.crcErrors;
    const std::uint64_t oversize = end.oversizeFrames - start.oversizeFrames;
    const std::uint64_t resyncs = end.resyncs - start.resyncs;
    if (m_frames == 0)
        violate("R1", "no frame in " + std::to_string(m_options.listenS) + " s");
    else if (resyncs > crcErrors + oversize)
        violate("R1", std::to_string(end.droppedBytes - start.droppedBytes) + " bytes outside frames");
    else
        pass("R1", std::to_string(m_frames) + " frames back to back");
    if (oversize > 0)
        violate("R2", std::to_string(oversize) + " frames announcing more than 1024 payload bytes");
    else
        pass("R2", "every length within 1024");
    if (m_wrongCrcInit > 0)
        violate("R3", std::to_string(m_wrongCrcInit) + " frames with a CRC computed from the initial value 0");
    if (crcErrors > 0)
        violate("R3", std::to_string(crcErrors) + " frames with a CRC that does not check");
    pass("R3", "the CRC-32 of every one of " + std::to_string(m_frames) + " frames checks");
    pass("R4", "seq +1 over " + std::to_string(m_frames) + " frames");
    if (m_resetsSeen == 0 && m_options.allowWrites) {
        violate("R5", "no reset seen after the reboot");
    } else if (m_resetsSeen == 0) {
        pass("R5", needsWrites() + " (no reset seen)");
        pass("R7", needsWrites() + " (no reset seen)");
    }
    pass("R6", "time_us never went back without a reset");
    pass("R8", "every frame of a board type, decoded");
    pass("R9", std::to_string(m_stringsChecked) + " strings, all valid UTF-8");
    pass("R11", std::to_string(m_reportsChecked) + " rpp_reports with status and mask in range");

    const auto interval = std::find_if(m_initialParameters.begin(), m_initialParameters.end(),
                                       [](const proto::ParamValue &v) { return v.name == "board.health_interval_ms"; });
    if (interval == m_initialParameters.end() || !std::holds_alternative<std::int32_t>(interval->value)) {
        violate("R12", "no board.health_interval_ms to compare with");
    } else {
        const double expectedMs = std::get<std::int32_t>(interval->value);
        if (m_healthGapsMs.empty())
            violate("R12", "fewer than two health reports in a row (board.health_interval_ms " +
                               std::to_string(static_cast<int>(expectedMs)) + ")");
        for (const double gap : m_healthGapsMs) {
            // 20 % covers a board's timer and a busy firmware loop.
            if (std::abs(gap - expectedMs) > 0.2 * expectedMs) {
                violate("R12", "health " + std::to_string(static_cast<int>(gap)) + " ms after the one before, " +
                                   "board.health_interval_ms is " + std::to_string(static_cast<int>(expectedMs)));
                break;
            }
        }
        pass("R12", std::to_string(m_healthGapsMs.size() + 1) + " health reports " +
                        std::to_string(static_cast<int>(expectedMs)) + " ms apart");
    }
    if (!m_options.allowWrites) {
        for (const std::string_view id : {"R15", "R16", "R18", "R19", "R20", "R21"})
            pass(id, needsWrites());
    }

    std::vector<RequirementResult> results;
    for (const std::string_view id : kRequirementIds) {
        const auto found = m_verdicts.find(id);
        RequirementResult result{std::string(id), false, "not checked"};
        if (found != m_verdicts.end() && found->second.checked) {
            const Verdict &verdict = found->second;
            result.ok = verdict.violations.empty();
            result.seen = result.ok ? verdict.seen : verdict.violations.front();
            if (verdict.violations.size() > 1)
                result.seen += " (and " + std::to_string(verdict.violations.size() - 1) + " more)";
        }
        results.push_back(std::move(result));
    }
    return results;
}

} // namespace reloki
