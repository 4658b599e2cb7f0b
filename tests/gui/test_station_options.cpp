// StationOptions::parse: the reloki-station command line.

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

    const auto timed = parse({QStringLiteral("--screenshot"), QStringLiteral("/tmp/x.png"), QStringLiteral("--quit-after"),
                              QStringLiteral("0.5")});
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
    for (const char *option : {"--simulate", "--port", "--layout", "--screenshot", "--quit-after"})
        QVERIFY2(help.text.contains(QLatin1String(option)), option);

    const auto version = parse({QStringLiteral("--version")});
    QCOMPARE(version.action, StationOptions::Action::ShowVersion);
    QCOMPARE(version.text, QStringLiteral("ReLoki Station 9.8.7"));
}

QTEST_GUILESS_MAIN(TestStationOptions)
#include "test_station_options.moc"
