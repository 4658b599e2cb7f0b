// The reloki-station program from the outside (offscreen platform): exit
// codes and messages for its options, a placeholder screenshot run, SIGINT
// and SIGTERM, layout files that are too large or ask for too large a
// window, and its boards served to the reference Foxglove client.

#include <QDataStream>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QFileInfo>
#include <QGuiApplication>
#include <QImage>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QProcessEnvironment>
#include <QRect>
#include <QScreen>
#include <QSettings>
#include <QStandardPaths>
#include <QTcpServer>
#include <QTcpSocket>
#include <QTemporaryDir>
#include <QTest>

#include <csignal>
#include <limits>
#include <sys/resource.h>

namespace {

struct Run {
    int exitCode = -1;
    QString out;
    QString err;
};

Run station(const QStringList &arguments,
            const QProcessEnvironment &environment = QProcessEnvironment::systemEnvironment())
{
    QProcess process;
    process.setProcessEnvironment(environment);
    process.start(QStringLiteral(RELOKI_STATION_EXE), arguments);
    Run run;
    if (!process.waitForFinished(60000)) {
        process.kill();
        process.waitForFinished();
        run.err = QStringLiteral("timed out");
        return run;
    }
    run.exitCode = process.exitStatus() == QProcess::NormalExit ? process.exitCode() : -2;
    run.out = QString::fromUtf8(process.readAllStandardOutput());
    run.err = QString::fromUtf8(process.readAllStandardError());
    return run;
}

// A machine with no display (a server, an SSH session) on X11.
QProcessEnvironment withoutADisplay()
{
    QProcessEnvironment environment = QProcessEnvironment::systemEnvironment();
    environment.remove(QStringLiteral("DISPLAY"));
    environment.remove(QStringLiteral("WAYLAND_DISPLAY"));
    environment.insert(QStringLiteral("QT_QPA_PLATFORM"), QStringLiteral("xcb"));
    return environment;
}

// A layout file asking for a window with this frame (Qt 6's saveGeometry
// blob, version 3.0, written by hand: Qt would not make such a window). It
// names the screen width the station will find, else Qt refuses it.
void writeLayoutWithGeometry(const QString &file, const QRect &frame)
{
    const qint32 screenWidth = QGuiApplication::primaryScreen()->geometry().width();
    QByteArray geometry;
    QDataStream stream(&geometry, QIODevice::WriteOnly);
    stream.setVersion(QDataStream::Qt_4_0);
    stream << quint32(0x1D9D0CB) << quint16(3) << quint16(0) << frame << frame << qint32(0) << quint8(0) << quint8(0)
           << screenWidth << frame;
    QSettings layout(file, QSettings::IniFormat);
    layout.setValue(QStringLiteral("layout/format"), 1);
    layout.setValue(QStringLiteral("window/geometry"), geometry);
    layout.sync();
}

} // namespace

class TestStationCli : public QObject {
    Q_OBJECT
private slots:
    void invalidOptionsExitWithTwo_data();
    void invalidOptionsExitWithTwo();
    void printsHelpAndVersion();
    void answersHelpAndVersionWithoutADisplay();
    void withoutADisplayAMistakeOrTheMissingDisplayIsAnError();
    void quitsAfterTheGivenTime();
    void savesAPlaceholderScreenshot();
    void failsWhenTheScreenshotCannotBeWritten();
    void refusesAnInvalidLayoutFile();
    void endsOnAStopSignal_data();
    void endsOnAStopSignal();
    void refusesALayoutFileOverOneMebibyteBeforeReadingIt();
    void clampsAWindowGeometryBeyondTheScreen_data();
    void clampsAWindowGeometryBeyondTheScreen();
    void servesEveryChannelToFoxglove();
};

void TestStationCli::invalidOptionsExitWithTwo_data()
{
    QTest::addColumn<QStringList>("arguments");
    QTest::addColumn<QString>("messagePart");
    QTest::newRow("unknown") << QStringList{QStringLiteral("--bogus")} << QStringLiteral("bogus");
    QTest::newRow("bad quit-after") << QStringList{QStringLiteral("--quit-after"), QStringLiteral("x")}
                                    << QStringLiteral("--quit-after");
    QTest::newRow("missing layout") << QStringList{QStringLiteral("--layout"), QStringLiteral("/nonexistent.ini")}
                                    << QStringLiteral("does not exist");
}

void TestStationCli::invalidOptionsExitWithTwo()
{
    QFETCH(QStringList, arguments);
    QFETCH(QString, messagePart);
    const Run run = station(arguments);
    QCOMPARE(run.exitCode, 2);
    QVERIFY2(run.err.contains(messagePart), qPrintable(run.err));
    QVERIFY2(run.err.contains(QStringLiteral("--help")), qPrintable(run.err));
}

void TestStationCli::printsHelpAndVersion()
{
    const Run help = station({QStringLiteral("--help")});
    QCOMPARE(help.exitCode, 0);
    QVERIFY2(help.out.contains(QStringLiteral("--screenshot")), qPrintable(help.out));
    const Run version = station({QStringLiteral("--version")});
    QCOMPARE(version.exitCode, 0);
    QCOMPARE(version.out.trimmed(), QStringLiteral("ReLoki Station " RELOKI_VERSION));
}

void TestStationCli::answersHelpAndVersionWithoutADisplay()
{
    // On a machine with no display (a server, an SSH session), asking for
    // the options must not need one.
    const QProcessEnvironment noDisplay = withoutADisplay();
    const Run help = station({QStringLiteral("--help")}, noDisplay);
    QCOMPARE(help.exitCode, 0);
    QVERIFY2(help.out.contains(QStringLiteral("--screenshot")), qPrintable(help.out + help.err));
    const Run version = station({QStringLiteral("--version")}, noDisplay);
    QCOMPARE(version.exitCode, 0);
    QCOMPARE(version.out.trimmed(), QStringLiteral("ReLoki Station " RELOKI_VERSION));
}

void TestStationCli::withoutADisplayAMistakeOrTheMissingDisplayIsAnError()
{
    // Qt aborts (a core dump) when it cannot open a display; the station
    // says what is wrong and exits instead.
    const QProcessEnvironment noDisplay = withoutADisplay();
    const Run mistaken = station({QStringLiteral("--bogus")}, noDisplay);
    QCOMPARE(mistaken.exitCode, 2);
    QVERIFY2(mistaken.err.contains(QStringLiteral("bogus")), qPrintable(mistaken.err));
    QVERIFY2(mistaken.err.contains(QStringLiteral("--help")), qPrintable(mistaken.err));
    const Run run = station({QStringLiteral("--quit-after"), QStringLiteral("1")}, noDisplay);
    QCOMPARE(run.exitCode, 1);
    QVERIFY2(run.err.contains(QStringLiteral("no display")) && run.err.contains(QStringLiteral("xvfb-run")),
             qPrintable(run.err));
}

void TestStationCli::quitsAfterTheGivenTime()
{
    const Run run = station({QStringLiteral("--quit-after"), QStringLiteral("0.5")});
    QVERIFY2(run.exitCode == 0, qPrintable(run.err));
    // Offscreen has no usable OpenGL view, and the program says so.
    QVERIFY2(run.err.contains(QStringLiteral("3D view disabled")), qPrintable(run.err));
}

void TestStationCli::savesAPlaceholderScreenshot()
{
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const QString file = dir.filePath(QStringLiteral("shot.png"));
    const Run run =
        station({QStringLiteral("--screenshot"), file, QStringLiteral("--quit-after"), QStringLiteral("0.5")});
    QVERIFY2(run.exitCode == 0, qPrintable(run.err));
    const QImage image(file);
    QVERIFY(!image.isNull());
    QVERIFY(image.width() > 400 && image.height() > 300);
}

void TestStationCli::failsWhenTheScreenshotCannotBeWritten()
{
    const Run run = station({QStringLiteral("--screenshot"), QStringLiteral("/nonexistent-dir/shot.png"),
                             QStringLiteral("--quit-after"), QStringLiteral("0.5")});
    QCOMPARE(run.exitCode, 1);
    QVERIFY2(run.err.contains(QStringLiteral("cannot write screenshot")), qPrintable(run.err));
}

void TestStationCli::refusesAnInvalidLayoutFile()
{
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const QString file = dir.filePath(QStringLiteral("bad.ini"));
    QFile bad(file);
    QVERIFY(bad.open(QIODevice::WriteOnly));
    bad.write("[layout]\nformat=42\n");
    bad.close();
    const Run run = station({QStringLiteral("--layout"), file, QStringLiteral("--quit-after"), QStringLiteral("0.5")});
    QCOMPARE(run.exitCode, 2);
    QVERIFY2(run.err.contains(QStringLiteral("format 42")), qPrintable(run.err));
}

void TestStationCli::endsOnAStopSignal_data()
{
    QTest::addColumn<int>("signal");
    QTest::newRow("SIGINT") << SIGINT;
    QTest::newRow("SIGTERM") << SIGTERM;
}

void TestStationCli::endsOnAStopSignal()
{
    QFETCH(int, signal);
    QProcess process;
    process.start(QStringLiteral(RELOKI_STATION_EXE), {QStringLiteral("--simulate")});
    QVERIFY(process.waitForStarted(5000));
    QTest::qWait(3000); // the window is up and the simulated boards are talking
    QCOMPARE(process.state(), QProcess::Running);
    QElapsedTimer clock;
    clock.start();
    ::kill(static_cast<pid_t>(process.processId()), signal);
    const bool ended = process.waitForFinished(2000);
    const qint64 tookMs = clock.elapsed();
    if (!ended) {
        process.kill();
        process.waitForFinished(5000);
    }
    const QString err = QString::fromUtf8(process.readAllStandardError());
    QVERIFY2(ended, qPrintable(QStringLiteral("still running 2 s after the signal\n") + err));
    QCOMPARE(process.exitStatus(), QProcess::NormalExit);
    QVERIFY2(process.exitCode() == 0, qPrintable(err));
    qInfo("ended %lld ms after the signal", static_cast<long long>(tookMs));
}

void TestStationCli::refusesALayoutFileOverOneMebibyteBeforeReadingIt()
{
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const QString file = dir.filePath(QStringLiteral("huge.ini"));
    QFile huge(file);
    QVERIFY(huge.open(QIODevice::WriteOnly));
    huge.write("[layout]\nformat=1\n[padding]\n");
    const QByteArray line = "k=" + QByteArray(1000, 'x') + "\n";
    for (int i = 0; i < 2100; ++i)
        huge.write(line);
    huge.close();
    const Run run = station({QStringLiteral("--layout"), file, QStringLiteral("--quit-after"), QStringLiteral("0.5")});
    QCOMPARE(run.exitCode, 2);
    QVERIFY2(run.err.contains(QString::number(QFileInfo(file).size())) && run.err.contains(QStringLiteral("1048576")),
             qPrintable(run.err));
}

void TestStationCli::clampsAWindowGeometryBeyondTheScreen_data()
{
    constexpr int kMax = std::numeric_limits<int>::max();
    QTest::addColumn<QRect>("frame");
    QTest::newRow("2^31 x 2^31") << QRect(QPoint(0, 0), QPoint(kMax - 1, kMax - 1));
    QTest::newRow("100000 x 80000 far off the screen") << QRect(-50000, 70000, 100000, 80000);
}

void TestStationCli::clampsAWindowGeometryBeyondTheScreen()
{
    QFETCH(QRect, frame);
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const QString layout = dir.filePath(QStringLiteral("layout.ini"));
    writeLayoutWithGeometry(layout, frame);
    // The window the station opens by default fits the screen (or is held
    // at its minimum size, which may be beyond the offscreen 800 x 600).
    const QString defaultShot = dir.filePath(QStringLiteral("default.png"));
    const Run defaultRun =
        station({QStringLiteral("--screenshot"), defaultShot, QStringLiteral("--quit-after"), QStringLiteral("1")});
    QVERIFY2(defaultRun.exitCode == 0, qPrintable(defaultRun.err));
    const QSize defaultSize = QImage(defaultShot).size();
    QVERIFY(!defaultSize.isEmpty());

    const QString shot = dir.filePath(QStringLiteral("shot.png"));
    QElapsedTimer clock;
    clock.start();
    const Run run = station({QStringLiteral("--layout"), layout, QStringLiteral("--screenshot"), shot,
                             QStringLiteral("--quit-after"), QStringLiteral("1")});
    QVERIFY2(run.exitCode == 0, qPrintable(run.err));
    QVERIFY2(clock.elapsed() < 30000, qPrintable(QStringLiteral("took %1 ms").arg(clock.elapsed())));
    // The screenshot is the whole window.
    const QImage image(shot);
    QVERIFY(!image.isNull());
    QVERIFY2(image.width() <= defaultSize.width() && image.height() <= defaultSize.height(),
             qPrintable(QStringLiteral("%1 x %2, by default %3 x %4")
                            .arg(image.width())
                            .arg(image.height())
                            .arg(defaultSize.width())
                            .arg(defaultSize.height())));
    rusage usage{};
    getrusage(RUSAGE_CHILDREN, &usage);
    QVERIFY2(usage.ru_maxrss < 2L * 1024 * 1024, qPrintable(QStringLiteral("peak %1 kB").arg(usage.ru_maxrss)));
}

// A QGuiApplication on the platform the station runs on, for its screen.
void TestStationCli::servesEveryChannelToFoxglove()
{
    // The reference client (@foxglove/ws-protocol, tests/mcap/foxglove_live.mjs)
    // subscribes to every channel the window's server advertises until the
    // station quits and closes the connection.
    const QString node = QStandardPaths::findExecutable(QStringLiteral("node"));
    QVERIFY2(!node.isEmpty(), "node (Node.js) is not installed: run scripts/bootstrap");
    const QString script = QStringLiteral(RELOKI_MCAP_DIR "/foxglove_live.mjs");
    QVERIFY2(QFileInfo::exists(QStringLiteral(RELOKI_MCAP_DIR "/node_modules/@foxglove/ws-protocol/package.json")),
             "@foxglove/ws-protocol is missing: run scripts/bootstrap (npm ci --prefix tests/mcap)");
    quint16 port = 0;
    {
        QTcpServer probe;
        QVERIFY(probe.listen(QHostAddress::LocalHost, 0));
        port = probe.serverPort();
    }
    QProcess station;
    station.start(QStringLiteral(RELOKI_STATION_EXE),
                  {QStringLiteral("--simulate"), QStringLiteral("--foxglove"), QStringLiteral("127.0.0.1:%1").arg(port),
                   QStringLiteral("--quit-after"), QStringLiteral("12")});
    QVERIFY(station.waitForStarted(30000));
    // Connects once the window's server listens (or the station has ended).
    bool listening = false;
    while (!listening && station.state() == QProcess::Running) {
        QTcpSocket knock;
        knock.connectToHost(QHostAddress::LocalHost, port);
        listening = knock.waitForConnected(1000);
        if (!listening)
            QTest::qWait(100);
    }
    QVERIFY2(listening, qPrintable(QString::fromUtf8(station.readAllStandardError())));

    QProcess client;
    client.setProcessChannelMode(QProcess::ForwardedErrorChannel);
    client.start(node, {script, QStringLiteral("ws://127.0.0.1:%1").arg(port)});
    QVERIFY(client.waitForFinished(120000));
    QVERIFY(station.waitForFinished(60000));
    const QString err = QString::fromUtf8(station.readAllStandardError());
    QVERIFY2(station.exitCode() == 0, qPrintable(err));
    const QList<QByteArray> lines = client.readAllStandardOutput().trimmed().split('\n');
    const QJsonObject seen = QJsonDocument::fromJson(lines.last()).object();
    const QJsonObject topics = seen.value(QStringLiteral("topics")).toObject();
    QVERIFY2(!topics.isEmpty(), lines.last().constData());
    int wellKnown = 0;
    for (auto it = topics.begin(); it != topics.end(); ++it) {
        const QJsonObject topic = it.value().toObject();
        QVERIFY2(topic.value(QStringLiteral("count")).toInteger() > 0,
                 qPrintable(it.key() + QStringLiteral(" sent nothing")));
        QVERIFY2(topic.value(QStringLiteral("invalid")).toInteger() == 0,
                 qPrintable(it.key() + QStringLiteral(": ") + topic.value(QStringLiteral("first_error")).toString()));
        wellKnown += topic.value(QStringLiteral("well_known")).toBool() ? 1 : 0;
    }
    QVERIFY(topics.contains(QStringLiteral("/transforms")));
    QVERIFY(topics.contains(QStringLiteral("/board/1/scene")));
    QVERIFY(wellKnown >= 3);
}

QTEST_MAIN(TestStationCli)
#include "test_station_cli.moc"
