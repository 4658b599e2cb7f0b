// reloki-station given a recording it cannot replay (offscreen platform):
// refused before any window opens, whether the damage is at the start or
// mid-way, with exit status 1; on the terminal when one shows the
// station's errors, else in a message box as well (a station started from a
// desktop launcher has no terminal). A mistaken command line, a
// re-estimation config or a layout it cannot use are shown the same way.

#include "SessionFixture.h"

#include <QElapsedTimer>
#include <QProcess>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>

#include <csignal>

using namespace reloki::test;

namespace {

struct Run {
    int exitCode = -1;
    QString output;
};

// The station with a terminal for its output: run by script(1) on a
// pseudo-terminal, as from a shell.
Run stationOnATerminal(const QStringList &arguments)
{
    QStringList command{QStringLiteral(RELOKI_STATION_EXE)};
    for (const QString &argument : arguments)
        command.append(QLatin1Char('\'') + argument + QLatin1Char('\''));
    QProcess process;
    process.start(QStringLiteral("script"),
                  {QStringLiteral("-qec"), command.join(QLatin1Char(' ')), QStringLiteral("/dev/null")});
    Run run;
    if (!process.waitForFinished(60000)) {
        process.kill();
        process.waitForFinished();
        run.output = QStringLiteral("timed out");
        return run;
    }
    run.exitCode = process.exitStatus() == QProcess::NormalExit ? process.exitCode() : -2;
    run.output = QString::fromUtf8(process.readAll());
    return run;
}

} // namespace

class TestStationBadInput : public QObject {
    Q_OBJECT
private slots:
    void initTestCase();
    void refusesABadRecordingBeforeAnyWindow_data();
    void refusesABadRecordingBeforeAnyWindow();
    void withoutATerminalTheRefusalWaitsInAMessageBox_data();
    void withoutATerminalTheRefusalWaitsInAMessageBox();

private:
    QTemporaryDir m_dir;
};

void TestStationBadInput::initTestCase()
{
    if (QStandardPaths::findExecutable(QStringLiteral("script")).isEmpty())
        QSKIP("script(1) is needed to give the station a terminal");
    QVERIFY(m_dir.isValid());
    const QString good = m_dir.filePath(QStringLiteral("good.db"));
    SessionFixtureOptions options;
    options.durationS = 8.0;
    QCOMPARE(writeSessionFixture(good, options), std::string());
    const QByteArray bytes = fileBytes(good);
    QVERIFY(writeBytes(m_dir.filePath(QStringLiteral("truncated.db")), bytes.left(bytes.size() / 3)));
    QVERIFY(writeBytes(m_dir.filePath(QStringLiteral("damaged.db")),
                       withNoise(bytes, bytes.size() / 2 - (bytes.size() / 2) % 4096, 3 * 4096, 9)));
    QVERIFY(writeBytes(m_dir.filePath(QStringLiteral("random.db")), randomBytes(20'000, 3)));
    QVERIFY(writeBytes(m_dir.filePath(QStringLiteral("text.csv")), QByteArrayLiteral("host_time_s,board_id\n")));
    QVERIFY(writeBytes(m_dir.filePath(QStringLiteral("config.json")), QByteArrayLiteral("{\"parameters\": 3")));
    QVERIFY(writeBytes(m_dir.filePath(QStringLiteral("layout.ini")), QByteArrayLiteral("[layout]\nformat=999\n")));
}

void TestStationBadInput::refusesABadRecordingBeforeAnyWindow_data()
{
    QTest::addColumn<QString>("file");
    QTest::addColumn<QString>("messagePart");
    QTest::newRow("damaged mid-way") << QStringLiteral("damaged.db") << QStringLiteral("the whole file");
    QTest::newRow("truncated") << QStringLiteral("truncated.db") << QString();
    QTest::newRow("random") << QStringLiteral("random.db") << QString();
    QTest::newRow("text") << QStringLiteral("text.csv") << QString();
}

void TestStationBadInput::refusesABadRecordingBeforeAnyWindow()
{
    QFETCH(QString, file);
    QFETCH(QString, messagePart);
    const QString path = m_dir.filePath(file);
    // A window would stay up for the 30 s and end with status 0.
    QElapsedTimer clock;
    clock.start();
    const Run run =
        stationOnATerminal({QStringLiteral("--replay"), path, QStringLiteral("--quit-after"), QStringLiteral("30")});
    QCOMPARE(run.exitCode, 1);
    QVERIFY2(clock.elapsed() < 25000, "a window was opened");
    QVERIFY2(run.output.contains(QStringLiteral("reloki-station: ") + path + QStringLiteral(": ")),
             qPrintable(run.output));
    QVERIFY2(run.output.contains(messagePart), qPrintable(run.output));
}

void TestStationBadInput::withoutATerminalTheRefusalWaitsInAMessageBox_data()
{
    // What is refused: a recording; what stderr says of it; the exit status.
    // (A command line, config or layout mistake is printed only.)
    QTest::addColumn<QStringList>("arguments");
    QTest::addColumn<QString>("printed");
    QTest::addColumn<int>("status");
    QTest::newRow("damaged recording") << QStringList{QStringLiteral("--replay"),
                                                      m_dir.filePath(QStringLiteral("damaged.db"))}
                                       << QStringLiteral("the whole file") << 1;
}

void TestStationBadInput::withoutATerminalTheRefusalWaitsInAMessageBox()
{
    // Its output goes to a pipe, as from a desktop launcher: the refusal
    // is printed and waits in a message box, which a stop signal closes
    // with the refusal's status (a window would end with 0).
    QFETCH(QStringList, arguments);
    QFETCH(QString, printed);
    QFETCH(int, status);
    QProcess process;
    process.start(QStringLiteral(RELOKI_STATION_EXE), arguments);
    QVERIFY(process.waitForStarted());
    QString output;
    QTRY_VERIFY_WITH_TIMEOUT((output += QString::fromUtf8(process.readAllStandardError())).contains(printed) ||
                                 process.state() == QProcess::NotRunning,
                             20000);
    QVERIFY2(output.contains(printed), qPrintable(output));
    QTest::qWait(4000);
    QVERIFY2(process.state() == QProcess::Running, "no message box waited");
    // Closed by a stop signal as by its button: the refusal's status.
    ::kill(static_cast<pid_t>(process.processId()), SIGTERM);
    QVERIFY(process.waitForFinished(20000));
    QCOMPARE(process.exitStatus(), QProcess::NormalExit);
    QCOMPARE(process.exitCode(), status);
}

QTEST_GUILESS_MAIN(TestStationBadInput)
#include "test_station_bad_input.moc"
