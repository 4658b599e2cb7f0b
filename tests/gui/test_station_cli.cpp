// The reloki-station program from the outside (offscreen platform): exit
// codes and messages for its options, and a placeholder screenshot run.

#include <QDir>
#include <QImage>
#include <QProcess>
#include <QProcessEnvironment>
#include <QTemporaryDir>
#include <QTest>

namespace {

struct Run {
    int exitCode = -1;
    QString out;
    QString err;
};

Run station(const QStringList &arguments, const QProcessEnvironment &environment = QProcessEnvironment::systemEnvironment())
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
    const Run run = station({QStringLiteral("--screenshot"), file, QStringLiteral("--quit-after"), QStringLiteral("0.5")});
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

QTEST_GUILESS_MAIN(TestStationCli)
#include "test_station_cli.moc"
