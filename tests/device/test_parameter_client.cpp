#include "BoardSession.h"
#include "FakeLink.h"
#include "FrameDecoder.h"
#include "ParameterClient.h"
#include "WaitFor.h"

#include <QSignalSpy>
#include <QTest>

#include <gtest/gtest.h>

#include <map>
#include <random>

using namespace reloki;
using reloki::test::FakeLink;

namespace {

/// A board behind the fake link: a parameter table with limits, answering
/// host frames, optionally losing a share of its answers.
class FakeBoard : public QObject {
public:
    FakeBoard(FakeLink &link, double lossRate = 0.0) : m_link(link), m_loss(lossRate)
    {
        values = {{"pdoa.threshold_deg", 165.0},
                  {"radio.channel", std::int32_t{5}},
                  {"report.raw_iq", true},
                  {"node.id", std::int32_t{3}}};
        connect(&m_timer, &QTimer::timeout, this, [this] { poll(); });
        m_timer.start(5);
    }

    std::map<std::string, proto::ParamWireValue> values;
    bool mute = false;
    bool corruptNextStore = false;

private:
    void poll()
    {
        while (m_consumed < m_link.written.size()) {
            const QByteArray bytes = m_link.written[m_consumed++];
            m_decoder.feed(std::span(reinterpret_cast<const std::uint8_t *>(bytes.constData()),
                                     static_cast<std::size_t>(bytes.size())),
                           [&](proto::DecodedFrame &&f) { answer(f); });
        }
    }
    void reply(const proto::Message &m)
    {
        if (mute || std::uniform_real_distribution<double>(0, 1)(m_rng) < m_loss)
            return;
        m_link.deliver(m, m_seq++, m_time += 1000);
    }
    void answer(const proto::DecodedFrame &f)
    {
        const auto type = static_cast<std::uint8_t>(f.type);
        if (std::holds_alternative<proto::ParamListRequest>(f.message)) {
            std::uint16_t index = 0;
            for (const auto &[name, value] : values)
                reply(proto::ParamValue{index++, static_cast<std::uint16_t>(values.size()), name, value});
        } else if (const auto *get = std::get_if<proto::ParamGet>(&f.message)) {
            const auto it = values.find(get->name);
            if (it == values.end())
                reply(proto::Ack{type, f.seq, proto::AckCode::UnknownParameter, get->name});
            else
                reply(proto::ParamValue{0, static_cast<std::uint16_t>(values.size()), it->first, it->second});
        } else if (const auto *set = std::get_if<proto::ParamSet>(&f.message)) {
            const auto it = values.find(set->name);
            if (it == values.end()) {
                reply(proto::Ack{type, f.seq, proto::AckCode::UnknownParameter, set->name});
            } else if (set->name == "node.id") {
                reply(proto::Ack{type, f.seq, proto::AckCode::ReadOnly, "node.id is read-only"});
            } else if (set->value.index() != it->second.index()) {
                reply(proto::Ack{type, f.seq, proto::AckCode::WrongType, ""});
            } else if (set->name == "pdoa.threshold_deg" &&
                       (std::get<double>(set->value) < 90.0 || std::get<double>(set->value) > 180.0)) {
                reply(proto::Ack{type, f.seq, proto::AckCode::OutOfRange, "90..180 deg"});
            } else {
                it->second = set->value;
                if (corruptNextStore) {
                    corruptNextStore = false;
                    it->second = 123.0;
                }
                reply(proto::Ack{type, f.seq, proto::AckCode::Ok, ""});
                reply(proto::ParamValue{0, static_cast<std::uint16_t>(values.size()), it->first, it->second});
            }
        } else if (std::holds_alternative<proto::ParamSave>(f.message) ||
                   std::holds_alternative<proto::ParamReset>(f.message) ||
                   std::holds_alternative<proto::Reboot>(f.message)) {
            reply(proto::Ack{type, f.seq, proto::AckCode::Ok, ""});
        }
    }

    FakeLink &m_link;
    double m_loss;
    std::mt19937 m_rng{7};
    proto::FrameDecoder m_decoder;
    QTimer m_timer;
    qsizetype m_consumed = 0;
    std::uint16_t m_seq = 100;
    std::uint64_t m_time = 1000;
};

struct Fixture {
    explicit Fixture(double loss = 0.0, ParameterClientOptions options = {200, 2})
    {
        auto owned = std::make_unique<FakeLink>();
        link = owned.get();
        session = std::make_unique<BoardSession>(std::move(owned));
        session->start();
        board = std::make_unique<FakeBoard>(*link, loss);
        client = std::make_unique<ParameterClient>(*session, options);
    }
    FakeLink *link;
    std::unique_ptr<BoardSession> session;
    std::unique_ptr<FakeBoard> board;
    std::unique_ptr<ParameterClient> client;
};

} // namespace

TEST(ParameterClient, ReadsAllWithProgress)
{
    Fixture f;
    QSignalSpy progress(f.client.get(), &ParameterClient::readProgress);
    QSignalSpy done(f.client.get(), &ParameterClient::readAllFinished);
    f.client->readAll();
    ASSERT_TRUE(done.wait(3000));
    EXPECT_TRUE(done.at(0).at(0).toBool()) << done.at(0).at(1).toString().toStdString();
    EXPECT_EQ(progress.count(), 4);
    EXPECT_EQ(progress.last().at(1).toInt(), 4);
    EXPECT_EQ(f.client->values().size(), 4u);
}

TEST(ParameterClient, AReadAllOverALossyLinkAsksAgainWhileRequestsBringLostParameters)
{
    // Half of the answers lost: three requests would leave about one in
    // eight of 40 parameters missing; requests that bring new ones do not
    // count as retries, so the read completes.
    Fixture f(0.5, {100, 2});
    for (int i = 0; i < 36; ++i)
        f.board->values["extra." + std::to_string(i)] = std::int32_t{i};
    QSignalSpy done(f.client.get(), &ParameterClient::readAllFinished);
    f.client->readAll();
    ASSERT_TRUE(reloki::test::waitFor([&] { return done.count() == 1; }, 30000));
    EXPECT_TRUE(done.at(0).at(0).toBool()) << done.at(0).at(1).toString().toStdString();
    EXPECT_EQ(f.client->values().size(), 40u);
    EXPECT_GT(f.link->written.size(), 4); // the handshake and more than three read requests
}

TEST(ParameterClient, AReadAllOfABoardThatStopsAnsweringGivesUpAfterTheRetries)
{
    Fixture f;
    f.board->mute = true;
    QSignalSpy done(f.client.get(), &ParameterClient::readAllFinished);
    f.client->readAll();
    ASSERT_TRUE(done.wait(3000));
    EXPECT_FALSE(done.at(0).at(0).toBool());
    EXPECT_EQ(done.at(0).at(1).toString(), QStringLiteral("no parameters from the board after 3 requests"));
    EXPECT_EQ(f.link->written.size(), 4); // 1 handshake request + 3 read requests
}

TEST(ParameterClient, SetIsVerifiedByReadBack)
{
    Fixture f;
    QSignalSpy done(f.client.get(), &ParameterClient::setFinished);
    f.client->set("pdoa.threshold_deg", 150.0);
    ASSERT_TRUE(done.wait(3000));
    EXPECT_EQ(done.at(0).at(0).toString(), QStringLiteral("pdoa.threshold_deg"));
    EXPECT_TRUE(done.at(0).at(1).toBool()) << done.at(0).at(2).toString().toStdString();
    EXPECT_EQ(std::get<double>(f.board->values["pdoa.threshold_deg"]), 150.0);
}

TEST(ParameterClient, RequestsQueuedFromAFinishedSlotAllComplete)
{
    Fixture f;
    QSignalSpy done(f.client.get(), &ParameterClient::setFinished);
    // A command that writes once the read is done: the sets are queued
    // while the read is still being finished.
    QObject::connect(f.client.get(), &ParameterClient::readAllFinished, f.client.get(), [&f] {
        f.client->set("pdoa.threshold_deg", 150.0);
        f.client->set("radio.channel", std::int32_t{1});
    });
    f.client->readAll();
    while (done.count() < 2 && done.wait(3000)) {
    }
    ASSERT_EQ(done.count(), 2);
    EXPECT_EQ(done.at(0).at(0).toString(), QStringLiteral("pdoa.threshold_deg"));
    EXPECT_TRUE(done.at(0).at(1).toBool()) << done.at(0).at(2).toString().toStdString();
    EXPECT_EQ(done.at(1).at(0).toString(), QStringLiteral("radio.channel"));
    EXPECT_TRUE(done.at(1).at(1).toBool()) << done.at(1).at(2).toString().toStdString();
}

TEST(ParameterClient, NacksAreFailuresWithTheBoardsReason)
{
    Fixture f;
    QSignalSpy done(f.client.get(), &ParameterClient::setFinished);
    f.client->set("pdoa.threshold_deg", 200.0);
    f.client->set("node.id", std::int32_t{9});
    f.client->set("no.such", std::int32_t{1});
    f.client->set("radio.channel", true);
    ASSERT_TRUE(reloki::test::waitFor([&] { return done.count() == 4; }, 3000));
    const QStringList reasons{QStringLiteral("out of range: 90..180 deg"),
                              QStringLiteral("read-only: node.id is read-only"),
                              QStringLiteral("unknown parameter: no.such"), QStringLiteral("wrong type")};
    for (int i = 0; i < 4; ++i) {
        EXPECT_FALSE(done.at(i).at(1).toBool());
        EXPECT_EQ(done.at(i).at(2).toString(), reasons[i]);
    }
}

TEST(ParameterClient, AReadBackThatDisagreesIsAFailure)
{
    Fixture f;
    f.board->corruptNextStore = true;
    QSignalSpy done(f.client.get(), &ParameterClient::setFinished);
    f.client->set("pdoa.threshold_deg", 150.0);
    ASSERT_TRUE(done.wait(3000));
    EXPECT_FALSE(done.at(0).at(1).toBool());
    EXPECT_TRUE(done.at(0).at(2).toString().contains(QStringLiteral("holds 123")))
        << done.at(0).at(2).toString().toStdString();
}

TEST(ParameterClient, ASilentBoardTimesOutAfterTheRetries)
{
    Fixture f;
    f.board->mute = true;
    QSignalSpy done(f.client.get(), &ParameterClient::commandFinished);
    f.client->save();
    ASSERT_TRUE(done.wait(3000));
    EXPECT_EQ(done.at(0).at(0).toString(), QStringLiteral("param_save"));
    EXPECT_FALSE(done.at(0).at(1).toBool());
    EXPECT_TRUE(done.at(0).at(2).toString().contains(QStringLiteral("after 3 attempts")));
    // 1 handshake request + 3 save attempts.
    EXPECT_EQ(f.link->written.size(), 4);
}

TEST(ParameterClient, UnderLossEveryWriteEndsVerifiedOrFailedAndNoneSilentlyWrong)
{
    Fixture f(0.3, {100, 2});
    QSignalSpy done(f.client.get(), &ParameterClient::setFinished);
    std::vector<double> written;
    for (int i = 0; i < 40; ++i) {
        written.push_back(100.0 + i);
        f.client->set("pdoa.threshold_deg", written.back());
    }
    ASSERT_TRUE(reloki::test::waitFor([&] { return done.count() == 40; }, 30000));
    int verified = 0;
    for (int i = 0; i < done.count(); ++i)
        verified += done.at(i).at(1).toBool() ? 1 : 0;
    EXPECT_GT(verified, 20);
    // The last verified write is what the board holds, unless a later
    // write reached the board but failed its read-back: the client then
    // says failed, never verified.
    for (int i = done.count() - 1; i >= 0; --i) {
        if (done.at(i).at(1).toBool()) {
            const double held = std::get<double>(f.board->values["pdoa.threshold_deg"]);
            EXPECT_GE(held, written[static_cast<std::size_t>(i)]);
            break;
        }
    }
}
