// `reloki-station --bench --duration 3 --trail 4 --json` on a real X server (labels
// gl and bench): the real window under the bench load exits 0 and its last
// line is a JSON object with every figure, each a sane value; and
// `reloki-station --bench --replay FILE --passes 2 --json` replays a
// recording into the window and reports its memory over both passes. No
// timing or memory figure is asserted: the figures belong in
// docs/performance.md, not in a test.

#include "LastLineJson.h"
#include "SessionFixture.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>
#include <QTest>
#include <QThread>

#include <cmath>

class TestStationBench : public QObject {
    Q_OBJECT
private slots:
    void reportsEveryFigureAsJson();
    void replayReportsMemoryOverEveryPass();
    void replayBenchRefusesTheSimulatedLoadsOptions();
};

namespace {

using reloki::test::lastLineJson;

/// A recording of the paper scenario `seconds` long in `folder`; empty
/// (with a warning) when it could not be written.
QString paperSession(const QTemporaryDir &folder, const QString &name, double seconds)
{
    const QString path = folder.filePath(name);
    reloki::test::SessionFixtureOptions fixture;
    fixture.durationS = seconds;
    const std::string error = reloki::test::writeSessionFixture(path, fixture);
    if (!error.empty()) {
        qWarning("writing %s: %s", qPrintable(path), error.c_str());
        return {};
    }
    return path;
}

} // namespace

void TestStationBench::reportsEveryFigureAsJson()
{
    QProcess process;
    process.start(QStringLiteral(RELOKI_STATION_EXE),
                  {QStringLiteral("--bench"), QStringLiteral("--duration"), QStringLiteral("3"),
                   QStringLiteral("--trail"), QStringLiteral("4"), QStringLiteral("--json")});
    QVERIFY(process.waitForStarted());
    // Warm-up (at most 30 s) and 4 s for the trails to fill, 3 s measured, the last repaint, shutdown; a
    // loaded machine under the sanitizers takes a while for each.
    QVERIFY2(process.waitForFinished(240000), "reloki-station --bench did not finish");
    const QString err = QString::fromUtf8(process.readAllStandardError());
    QCOMPARE(process.exitStatus(), QProcess::NormalExit);
    QVERIFY2(process.exitCode() == 0, qPrintable(err));
    QVERIFY2(!err.contains(QStringLiteral("3D view disabled")), qPrintable(err));

    const QString out = QString::fromUtf8(process.readAllStandardOutput());
    QVERIFY2(out.contains(QStringLiteral("frame time median")), qPrintable(out));
    const QJsonObject figures = lastLineJson(out);
    QVERIFY(!figures.isEmpty());

    for (const char *key : {"frame_time_median_ms", "frame_time_p99_ms", "latency_p50_ms", "latency_p99_ms",
                            "frames_coalesced", "backlog_growth", "cpu_share", "peak_rss_mb", "neighbours", "rate_hz",
                            "boards", "duration_s", "trail_s", "warm_up_s"}) {
        QVERIFY2(figures.contains(QLatin1String(key)), key);
        QVERIFY2(figures.value(QLatin1String(key)).isDouble(), key); // a number, not null
        QVERIFY2(std::isfinite(figures.value(QLatin1String(key)).toDouble()), key);
    }
    const auto number = [&figures](const char *key) { return figures.value(QLatin1String(key)).toDouble(); };
    QCOMPARE(number("neighbours"), 16.0);
    QCOMPARE(number("rate_hz"), 50.0);
    QCOMPARE(number("boards"), 1.0);
    QVERIFY2(number("duration_s") >= 2.9, qPrintable(QString::number(number("duration_s"))));
    // Measured with full trails: the warm-up waited for them.
    QCOMPARE(number("trail_s"), 4.0);
    QVERIFY2(number("warm_up_s") >= 4.0, qPrintable(QString::number(number("warm_up_s"))));
    QVERIFY2(out.contains(QStringLiteral("4 s trails")), qPrintable(out));
    QVERIFY(number("frame_time_median_ms") > 0.0);
    QVERIFY(number("frame_time_p99_ms") >= number("frame_time_median_ms"));
    QVERIFY(number("latency_p50_ms") > 0.0);
    QVERIFY(number("latency_p99_ms") >= number("latency_p50_ms"));
    QVERIFY(number("frames_coalesced") >= 0.0);
    QCOMPARE(number("frames_coalesced"), std::floor(number("frames_coalesced")));
    QVERIFY(number("cpu_share") > 0.0 && number("cpu_share") <= QThread::idealThreadCount() + 0.5);
    QVERIFY(number("peak_rss_mb") > 10.0);
    QVERIFY(figures.value(QStringLiteral("scene_3d")).toBool());
    QVERIFY(figures.value(QStringLiteral("samples_shown")).toDouble() > 0.0);
}

void TestStationBench::replayReportsMemoryOverEveryPass()
{
    QTemporaryDir folder;
    QVERIFY(folder.isValid());
    const QString path = paperSession(folder, QStringLiteral("five-minutes.db"), 300.0);
    QVERIFY(!path.isEmpty());

    QProcess process;
    process.start(QStringLiteral(RELOKI_STATION_EXE),
                  {QStringLiteral("--bench"), QStringLiteral("--replay"), path, QStringLiteral("--passes"),
                   QStringLiteral("2"), QStringLiteral("--json")});
    QVERIFY(process.waitForStarted());
    QVERIFY2(process.waitForFinished(240000), "reloki-station --bench --replay did not finish");
    const QString err = QString::fromUtf8(process.readAllStandardError());
    QCOMPARE(process.exitStatus(), QProcess::NormalExit);
    QVERIFY2(process.exitCode() == 0, qPrintable(err));
    const QString out = QString::fromUtf8(process.readAllStandardOutput());
    QVERIFY2(out.contains(QStringLiteral("replayed 2 times as fast as possible")), qPrintable(out));
    QVERIFY2(out.contains(QStringLiteral("growth, histories full -> end of pass 1")), qPrintable(out));

    const QJsonObject figures = lastLineJson(out);
    QVERIFY(!figures.isEmpty());
    QVERIFY(figures.value(QStringLiteral("finished")).toBool());
    QVERIFY(figures.value(QStringLiteral("scene3d")).toBool());
    QCOMPARE(figures.value(QStringLiteral("path")).toString(), path);
    QCOMPARE(figures.value(QStringLiteral("passes")).toInt(), 2);
    for (const char *key :
         {"session_s", "replay_wall_s", "replay_speedup", "rss_start_mb", "rss_filled_mb", "rss_end_mb",
          "rss_growth_percent", "later_passes_growth_percent", "peak_rss_mb", "filled_at_s"}) {
        QVERIFY2(figures.value(QLatin1String(key)).isDouble(), key); // a number, not null
        QVERIFY2(std::isfinite(figures.value(QLatin1String(key)).toDouble()), key);
    }
    const auto number = [&figures](const char *key) { return figures.value(QLatin1String(key)).toDouble(); };
    QVERIFY2(std::abs(number("session_s") - 300.0) < 1.0, qPrintable(QString::number(number("session_s"))));
    // The histories are full once the state's retention (120 s) has passed twice, or half the session.
    QVERIFY2(number("filled_at_s") >= 150.0 - 1.0 && number("filled_at_s") <= number("session_s"),
             qPrintable(QString::number(number("filled_at_s"))));
    QVERIFY(number("rss_start_mb") > 10.0);
    QVERIFY(number("peak_rss_mb") >= number("rss_end_mb"));
    const QJsonArray passEnds = figures.value(QStringLiteral("rss_pass_end_mb")).toArray();
    QCOMPARE(passEnds.size(), 2);
    QCOMPARE(passEnds.last().toDouble(), number("rss_end_mb"));
    QVERIFY(figures.value(QStringLiteral("refreshes")).toInt() > 0);
}

void TestStationBench::replayBenchRefusesTheSimulatedLoadsOptions()
{
    QTemporaryDir folder;
    QVERIFY(folder.isValid());
    const QString path = paperSession(folder, QStringLiteral("any.db"), 5.0);
    QVERIFY(!path.isEmpty());
    const struct {
        QStringList arguments;
        const char *message;
    } cases[] = {
        {{QStringLiteral("--bench"), QStringLiteral("--replay"), path, QStringLiteral("--neighbours"),
          QStringLiteral("4")},
         "--neighbours sets the simulated load"},
        {{QStringLiteral("--bench"), QStringLiteral("--replay"), path, QStringLiteral("--passes"), QStringLiteral("0")},
         "--passes expects a whole number within 1..100"},
        {{QStringLiteral("--replay"), path, QStringLiteral("--passes"), QStringLiteral("2")},
         "--passes is a --bench option"},
        {{QStringLiteral("--bench"), QStringLiteral("--passes"), QStringLiteral("2")},
         "--passes replays a recording again"},
    };
    for (const auto &c : cases) {
        QProcess process;
        process.start(QStringLiteral(RELOKI_STATION_EXE), c.arguments);
        QVERIFY(process.waitForFinished(60000));
        const QString err = QString::fromUtf8(process.readAllStandardError());
        QCOMPARE(process.exitCode(), 2);
        QVERIFY2(err.contains(QLatin1String(c.message)), qPrintable(err));
    }
}

QTEST_GUILESS_MAIN(TestStationBench)
#include "test_station_bench.moc"
