// StationOptions::parse: the reloki-station command line.

#include "ScenarioConfig.h"
#include "StationOptions.h"

#include <QCoreApplication>
#include <QTemporaryFile>
#include <QTest>

using namespace reloki;

namespace {

StationOptions::Parsed parse(QStringList arguments)
{
    arguments.prepend(QStringLiteral("reloki-station"));
    return StationOptions::parse(arguments);
}

void addBadBenchArgumentRows()
{
    const QString bench = QStringLiteral("--bench");
    QTest::newRow("neighbours without bench") << QStringList{QStringLiteral("--neighbours"), QStringLiteral("4")}
                                              << QStringLiteral("--neighbours is a --bench option");
    QTest::newRow("json without bench") << QStringList{QStringLiteral("--json")}
                                        << QStringLiteral("--json is a --bench option");
    QTest::newRow("duration without bench") << QStringList{QStringLiteral("--duration"), QStringLiteral("3")}
                                            << QStringLiteral("--duration is a --bench option");
    QTest::newRow("zero neighbours") << QStringList{bench, QStringLiteral("--neighbours"), QStringLiteral("0")}
                                     << QStringLiteral("--neighbours");
    QTest::newRow("too many neighbours") << QStringList{bench, QStringLiteral("--neighbours"),
                                                        QString::number(sim::BenchLoad::kMaxAgents + 1)}
                                         << QStringLiteral("--neighbours");
    QTest::newRow("fractional neighbours")
        << QStringList{bench, QStringLiteral("--neighbours"), QStringLiteral("2.5")} << QStringLiteral("2.5");
    QTest::newRow("rate text") << QStringList{bench, QStringLiteral("--rate"), QStringLiteral("fast")}
                               << QStringLiteral("fast");
    QTest::newRow("rate zero") << QStringList{bench, QStringLiteral("--rate"), QStringLiteral("0")}
                               << QStringLiteral("--rate");
    QTest::newRow("rate inf") << QStringList{bench, QStringLiteral("--rate"), QStringLiteral("inf")}
                              << QStringLiteral("--rate");
    QTest::newRow("rate too high") << QStringList{bench, QStringLiteral("--rate"), QStringLiteral("10000")}
                                   << QStringLiteral("--rate");
    QTest::newRow("zero boards") << QStringList{bench, QStringLiteral("--boards"), QStringLiteral("0")}
                                 << QStringLiteral("--boards");
    QTest::newRow("too many boards") << QStringList{bench, QStringLiteral("--boards"),
                                                    QString::number(sim::BenchLoad::kMaxListeners + 1)}
                                     << QStringLiteral("--boards");
    QTest::newRow("negative duration") << QStringList{bench, QStringLiteral("--duration"), QStringLiteral("-3")}
                                       << QStringLiteral("--duration");
    QTest::newRow("nan duration") << QStringList{bench, QStringLiteral("--duration"), QStringLiteral("nan")}
                                  << QStringLiteral("--duration");
    QTest::newRow("trail without bench") << QStringList{QStringLiteral("--trail"), QStringLiteral("5")}
                                         << QStringLiteral("--trail is a --bench option");
    QTest::newRow("trail too short") << QStringList{bench, QStringLiteral("--trail"), QStringLiteral("0.5")}
                                     << QStringLiteral("--trail");
    QTest::newRow("trail too long") << QStringList{bench, QStringLiteral("--trail"), QStringLiteral("121")}
                                    << QStringLiteral("--trail");
    QTest::newRow("trail text") << QStringList{bench, QStringLiteral("--trail"), QStringLiteral("long")}
                                << QStringLiteral("long");
    QTest::newRow("bench with a port") << QStringList{bench, QStringLiteral("--port"), QStringLiteral("/dev/ttyACM0")}
                                       << QStringLiteral("--port");
    QTest::newRow("bench with quit-after")
        << QStringList{bench, QStringLiteral("--quit-after"), QStringLiteral("3")} << QStringLiteral("--quit-after");
    QTest::newRow("bench with a screenshot")
        << QStringList{bench, QStringLiteral("--screenshot"), QStringLiteral("/tmp/x.png")}
        << QStringLiteral("--screenshot");
}

} // namespace

class TestStationOptions : public QObject {
    Q_OBJECT
private slots:
    void initTestCase();
    void defaultsToSimulatedBoards();
    void collectsPorts();
    void simulateWithPortsStaysSimulated();
    void screenshotDefaultsItsDelay();
    void acceptsQuitAfterAlone();
    void rejectsBadArguments_data();
    void rejectsBadArguments();
    void acceptsAnExistingLayout();
    void answersHelpAndVersion();
    void benchDefaultsToTheBudgetCase();
    void benchTakesItsLoad();
    void benchAcceptsItsLimits();
    void replayTakesAnExistingRecording();
    void benchWithReplayMeasuresTheReplay();
    void replayRejectsWhatItCannotPlay_data();
    void replayRejectsWhatItCannotPlay();
    void replayTakesAReestimationConfigAndMethod();
    void foxgloveServesOnLoopbackUnlessAnAddressIsGiven();
};

void TestStationOptions::initTestCase()
{
    QCoreApplication::setApplicationName(QStringLiteral("ReLoki Station"));
    QCoreApplication::setApplicationVersion(QStringLiteral("9.8.7"));
}

void TestStationOptions::defaultsToSimulatedBoards()
{
    const auto parsed = parse({});
    QCOMPARE(parsed.action, StationOptions::Action::Run);
    QVERIFY(parsed.options.simulated());
    QVERIFY(!parsed.options.simulate);
    QVERIFY(parsed.options.ports.isEmpty());
    QVERIFY(!parsed.options.quitAfterSeconds);
    QVERIFY(parsed.options.screenshotFile.isEmpty());
    QVERIFY(!parsed.options.bench);
}

void TestStationOptions::collectsPorts()
{
    const auto parsed = parse({QStringLiteral("--port"), QStringLiteral("/dev/ttyACM0"), QStringLiteral("--port"),
                               QStringLiteral("/dev/ttyACM1")});
    QCOMPARE(parsed.action, StationOptions::Action::Run);
    QCOMPARE(parsed.options.ports, (QStringList{QStringLiteral("/dev/ttyACM0"), QStringLiteral("/dev/ttyACM1")}));
    QVERIFY(!parsed.options.simulated());
}

void TestStationOptions::simulateWithPortsStaysSimulated()
{
    const auto parsed = parse({QStringLiteral("--simulate"), QStringLiteral("--port"), QStringLiteral("/dev/ttyUSB0")});
    QCOMPARE(parsed.action, StationOptions::Action::Run);
    QVERIFY(parsed.options.simulated());
}

void TestStationOptions::screenshotDefaultsItsDelay()
{
    const auto parsed = parse({QStringLiteral("--screenshot"), QStringLiteral("/tmp/x.png")});
    QCOMPARE(parsed.action, StationOptions::Action::Run);
    QCOMPARE(parsed.options.screenshotFile, QStringLiteral("/tmp/x.png"));
    QVERIFY(parsed.options.quitAfterSeconds);
    QCOMPARE(*parsed.options.quitAfterSeconds, StationOptions::kDefaultScreenshotDelayS);

    const auto timed = parse({QStringLiteral("--screenshot"), QStringLiteral("/tmp/x.png"),
                              QStringLiteral("--quit-after"), QStringLiteral("0.5")});
    QCOMPARE(*timed.options.quitAfterSeconds, 0.5);
}

void TestStationOptions::acceptsQuitAfterAlone()
{
    const auto parsed = parse({QStringLiteral("--quit-after"), QStringLiteral("3")});
    QCOMPARE(parsed.action, StationOptions::Action::Run);
    QCOMPARE(*parsed.options.quitAfterSeconds, 3.0);
    QVERIFY(parsed.options.screenshotFile.isEmpty());
}

void TestStationOptions::rejectsBadArguments_data()
{
    QTest::addColumn<QStringList>("arguments");
    QTest::addColumn<QString>("messagePart");
    QTest::newRow("unknown option") << QStringList{QStringLiteral("--bogus")} << QStringLiteral("bogus");
    QTest::newRow("positional") << QStringList{QStringLiteral("stray")} << QStringLiteral("stray");
    QTest::newRow("port without value") << QStringList{QStringLiteral("--port")} << QStringLiteral("port");
    QTest::newRow("empty port") << QStringList{QStringLiteral("--port"), QString()} << QStringLiteral("--port");
    QTest::newRow("foxglove port 0") << QStringList{QStringLiteral("--foxglove"), QStringLiteral("0")}
                                     << QStringLiteral("--foxglove");
    QTest::newRow("foxglove host name") << QStringList{QStringLiteral("--foxglove"), QStringLiteral("laptop:8765")}
                                        << QStringLiteral("not an IP address");
    QTest::newRow("port twice") << QStringList{QStringLiteral("--port"), QStringLiteral("a"), QStringLiteral("--port"),
                                               QStringLiteral("a")}
                                << QStringLiteral("twice");
    QTest::newRow("quit-after text") << QStringList{QStringLiteral("--quit-after"), QStringLiteral("soon")}
                                     << QStringLiteral("soon");
    QTest::newRow("quit-after zero") << QStringList{QStringLiteral("--quit-after"), QStringLiteral("0")}
                                     << QStringLiteral("--quit-after");
    QTest::newRow("quit-after negative") << QStringList{QStringLiteral("--quit-after"), QStringLiteral("-1")}
                                         << QStringLiteral("--quit-after");
    QTest::newRow("quit-after nan") << QStringList{QStringLiteral("--quit-after"), QStringLiteral("nan")}
                                    << QStringLiteral("--quit-after");
    QTest::newRow("missing layout") << QStringList{QStringLiteral("--layout"), QStringLiteral("/nonexistent/x.ini")}
                                    << QStringLiteral("does not exist");
    QTest::newRow("empty screenshot") << QStringList{QStringLiteral("--screenshot"), QString()}
                                      << QStringLiteral("--screenshot");
    addBadBenchArgumentRows();
}

void TestStationOptions::rejectsBadArguments()
{
    QFETCH(QStringList, arguments);
    QFETCH(QString, messagePart);
    const auto parsed = parse(arguments);
    QCOMPARE(parsed.action, StationOptions::Action::Fail);
    QVERIFY2(parsed.text.contains(messagePart), qPrintable(parsed.text));
}

void TestStationOptions::acceptsAnExistingLayout()
{
    QTemporaryFile file;
    QVERIFY(file.open());
    const auto parsed = parse({QStringLiteral("--layout"), file.fileName()});
    QCOMPARE(parsed.action, StationOptions::Action::Run);
    QCOMPARE(parsed.options.layoutFile, file.fileName());
}

void TestStationOptions::answersHelpAndVersion()
{
    const auto help = parse({QStringLiteral("--help")});
    QCOMPARE(help.action, StationOptions::Action::ShowHelp);
    for (const char *option : {"--simulate", "--port", "--layout", "--screenshot", "--quit-after", "--bench",
                               "--neighbours", "--rate", "--boards", "--duration", "--json"})
        QVERIFY2(help.text.contains(QLatin1String(option)), option);

    const auto version = parse({QStringLiteral("--version")});
    QCOMPARE(version.action, StationOptions::Action::ShowVersion);
    QCOMPARE(version.text, QStringLiteral("ReLoki Station 9.8.7"));
}

void TestStationOptions::benchDefaultsToTheBudgetCase()
{
    const auto parsed = parse({QStringLiteral("--bench")});
    QCOMPARE(parsed.action, StationOptions::Action::Run);
    QVERIFY(parsed.options.bench);
    QVERIFY(parsed.options.simulated());
    QCOMPARE(parsed.options.bench->neighbours, 16);
    QCOMPARE(parsed.options.bench->rateHz, 50.0);
    QCOMPARE(parsed.options.bench->boards, 1);
    QCOMPARE(parsed.options.bench->durationS, 20.0);
    QCOMPARE(parsed.options.bench->trailS, 60.0);
    QVERIFY(!parsed.options.bench->json);
    QVERIFY(!parsed.options.quitAfterSeconds);
}

void TestStationOptions::benchTakesItsLoad()
{
    const auto parsed =
        parse({QStringLiteral("--bench"), QStringLiteral("--neighbours"), QStringLiteral("4"), QStringLiteral("--rate"),
               QStringLiteral("12.5"), QStringLiteral("--boards"), QStringLiteral("3"), QStringLiteral("--duration"),
               QStringLiteral("2.5"), QStringLiteral("--trail"), QStringLiteral("5"), QStringLiteral("--json")});
    QCOMPARE(parsed.action, StationOptions::Action::Run);
    QVERIFY(parsed.options.bench);
    QCOMPARE(parsed.options.bench->neighbours, 4);
    QCOMPARE(parsed.options.bench->rateHz, 12.5);
    QCOMPARE(parsed.options.bench->boards, 3);
    QCOMPARE(parsed.options.bench->durationS, 2.5);
    QCOMPARE(parsed.options.bench->trailS, 5.0);
    QVERIFY(parsed.options.bench->json);
}

void TestStationOptions::benchAcceptsItsLimits()
{
    const auto parsed =
        parse({QStringLiteral("--bench"), QStringLiteral("--neighbours"), QString::number(sim::BenchLoad::kMaxAgents),
               QStringLiteral("--rate"), QString::number(sim::BenchLoad::kMaxRateHz), QStringLiteral("--boards"),
               QString::number(sim::BenchLoad::kMaxListeners)});
    QCOMPARE(parsed.action, StationOptions::Action::Run);
    QCOMPARE(parsed.options.bench->neighbours, sim::BenchLoad::kMaxAgents);
    QCOMPARE(parsed.options.bench->rateHz, sim::BenchLoad::kMaxRateHz);
    QCOMPARE(parsed.options.bench->boards, sim::BenchLoad::kMaxListeners);
}

void TestStationOptions::replayTakesAnExistingRecording()
{
    QTemporaryFile file;
    QVERIFY(file.open());
    const auto parsed = parse({QStringLiteral("--replay"), file.fileName()});
    QCOMPARE(parsed.action, StationOptions::Action::Run);
    QCOMPARE(parsed.options.replayFile, file.fileName());
    QVERIFY(parsed.options.replaying());
    QVERIFY(!parsed.options.simulated());

    const auto help = parse({QStringLiteral("--help")});
    QVERIFY(help.text.contains(QLatin1String("--replay")));
    QVERIFY(!parsed.options.replayBench);
}

void TestStationOptions::benchWithReplayMeasuresTheReplay()
{
    QTemporaryFile file;
    QVERIFY(file.open());
    const auto once = parse({QStringLiteral("--bench"), QStringLiteral("--replay"), file.fileName()});
    QCOMPARE(once.action, StationOptions::Action::Run);
    QVERIFY(once.options.replaying());
    QVERIFY(!once.options.bench); // no simulated load
    QVERIFY(once.options.replayBench);
    QCOMPARE(once.options.replayBench->passes, 1);
    QVERIFY(!once.options.replayBench->json);

    const auto thrice = parse({QStringLiteral("--bench"), QStringLiteral("--replay"), file.fileName(),
                               QStringLiteral("--passes"), QStringLiteral("3"), QStringLiteral("--json")});
    QCOMPARE(thrice.action, StationOptions::Action::Run);
    QCOMPARE(thrice.options.replayBench->passes, 3);
    QVERIFY(thrice.options.replayBench->json);

    for (const QStringList &bad : {QStringList{QStringLiteral("--duration"), QStringLiteral("5")},
                                   QStringList{QStringLiteral("--passes"), QStringLiteral("101")},
                                   QStringList{QStringLiteral("--passes"), QStringLiteral("two")},
                                   QStringList{QStringLiteral("--quit-after"), QStringLiteral("5")}}) {
        const auto parsed =
            parse(QStringList{QStringLiteral("--bench"), QStringLiteral("--replay"), file.fileName()} + bad);
        QCOMPARE(parsed.action, StationOptions::Action::Fail);
        QVERIFY2(parsed.text.contains(bad.constFirst()) || parsed.text.contains(QLatin1String("--quit-after")),
                 qPrintable(parsed.text));
    }
}

void TestStationOptions::replayRejectsWhatItCannotPlay_data()
{
    QTest::addColumn<QStringList>("extra");
    QTest::addColumn<QString>("messagePart");
    QTest::newRow("missing file") << QStringList{QStringLiteral("--replay"), QStringLiteral("/nonexistent/s.db")}
                                  << QStringLiteral("does not exist");
    QTest::newRow("empty name") << QStringList{QStringLiteral("--replay"), QString()} << QStringLiteral("--replay");
    QTest::newRow("a folder") << QStringList{QStringLiteral("--replay"), QStringLiteral("/tmp")}
                              << QStringLiteral("not a readable file");
    QTest::newRow("with a port") << QStringList{QStringLiteral("--port"), QStringLiteral("/dev/ttyACM0"),
                                                QStringLiteral("--replay"), QStringLiteral("@file")}
                                 << QStringLiteral("--port");
    QTest::newRow("with simulate") << QStringList{QStringLiteral("--simulate"), QStringLiteral("--replay"),
                                                  QStringLiteral("@file")}
                                   << QStringLiteral("--simulate");
}

void TestStationOptions::replayRejectsWhatItCannotPlay()
{
    QFETCH(QStringList, extra);
    QFETCH(QString, messagePart);
    QTemporaryFile file;
    QVERIFY(file.open());
    extra.replaceInStrings(QStringLiteral("@file"), file.fileName());
    const auto parsed = parse(extra);
    QCOMPARE(parsed.action, StationOptions::Action::Fail);
    QVERIFY2(parsed.text.contains(messagePart), qPrintable(parsed.text));
}

void TestStationOptions::replayTakesAReestimationConfigAndMethod()
{
    QTemporaryFile file;
    QVERIFY(file.open());
    const auto parsed = parse({QStringLiteral("--replay"), file.fileName(), QStringLiteral("--config"),
                               QStringLiteral("other.json"), QStringLiteral("--method"), QStringLiteral("paper")});
    QCOMPARE(parsed.action, StationOptions::Action::Run);
    QCOMPARE(parsed.options.reestimateConfig, QStringLiteral("other.json"));
    QCOMPARE(parsed.options.reestimateMethod, QStringLiteral("paper"));

    // Both re-estimate a recording: without --replay they are refused, and
    // a method must be one of the two.
    const auto live = parse({QStringLiteral("--config"), QStringLiteral("other.json")});
    QCOMPARE(live.action, StationOptions::Action::Fail);
    QVERIFY2(live.text.contains(QStringLiteral("need --replay")), qPrintable(live.text));
    const auto method =
        parse({QStringLiteral("--replay"), file.fileName(), QStringLiteral("--method"), QStringLiteral("fast")});
    QCOMPARE(method.action, StationOptions::Action::Fail);
    QVERIFY2(method.text.contains(QStringLiteral("exact or paper, got 'fast'")), qPrintable(method.text));
}

void TestStationOptions::foxgloveServesOnLoopbackUnlessAnAddressIsGiven()
{
    QVERIFY(!parse({}).options.foxglove);
    const auto loopback = parse({QStringLiteral("--simulate"), QStringLiteral("--foxglove"), QStringLiteral("8765")});
    QCOMPARE(loopback.action, StationOptions::Action::Run);
    QVERIFY(loopback.options.foxglove);
    QCOMPARE(loopback.options.foxglove->text(), QStringLiteral("127.0.0.1:8765"));
    QVERIFY(loopback.options.foxglove->exposureWarning().isEmpty());
    const auto everywhere = parse({QStringLiteral("--foxglove"), QStringLiteral("0.0.0.0:9000")});
    QCOMPARE(everywhere.action, StationOptions::Action::Run);
    QCOMPARE(everywhere.options.foxglove->port, quint16(9000));
    QVERIFY(everywhere.options.foxglove->exposureWarning().contains(QStringLiteral("anyone on that network")));
}

QTEST_GUILESS_MAIN(TestStationOptions)
#include "test_station_options.moc"
