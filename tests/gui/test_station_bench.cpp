// `reloki-station --bench --duration 3 --json` on a real X server (labels
// gl and bench): the real window under the bench load exits 0 and its last
// line is a JSON object with every figure, each a sane value. No timing is
// asserted: the figures belong in docs/performance.md, not in a test.

#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTest>
#include <QThread>

#include <cmath>

class TestStationBench : public QObject {
    Q_OBJECT
private slots:
    void reportsEveryFigureAsJson();
};

void TestStationBench::reportsEveryFigureAsJson()
{
    QProcess process;
    process.start(QStringLiteral(RELOKI_STATION_EXE),
                  {QStringLiteral("--bench"), QStringLiteral("--duration"), QStringLiteral("3"), QStringLiteral("--json")});
    QVERIFY(process.waitForStarted());
    // Warm-up (at most 30 s), 3 s measured, the last repaint, shutdown; a
    // loaded machine under the sanitizers takes a while for each.
    QVERIFY2(process.waitForFinished(240000), "reloki-station --bench did not finish");
    const QString err = QString::fromUtf8(process.readAllStandardError());
    QCOMPARE(process.exitStatus(), QProcess::NormalExit);
    QVERIFY2(process.exitCode() == 0, qPrintable(err));
    QVERIFY2(!err.contains(QStringLiteral("3D view disabled")), qPrintable(err));

    const QString out = QString::fromUtf8(process.readAllStandardOutput());
    QVERIFY2(out.contains(QStringLiteral("frame time median")), qPrintable(out));
    const QStringList lines = out.trimmed().split(QLatin1Char('\n'));
    QJsonParseError error;
    const QJsonDocument document = QJsonDocument::fromJson(lines.constLast().toUtf8(), &error);
    QVERIFY2(error.error == QJsonParseError::NoError && document.isObject(),
             qPrintable(error.errorString() + QStringLiteral(": ") + lines.constLast()));
    const QJsonObject figures = document.object();

    for (const char *key : {"frame_time_median_ms", "frame_time_p99_ms", "latency_p50_ms", "latency_p99_ms",
                            "frames_coalesced", "backlog_growth", "cpu_share", "peak_rss_mb", "neighbours", "rate_hz",
                            "boards", "duration_s"}) {
        QVERIFY2(figures.contains(QLatin1String(key)), key);
        QVERIFY2(figures.value(QLatin1String(key)).isDouble(), key); // a number, not null
        QVERIFY2(std::isfinite(figures.value(QLatin1String(key)).toDouble()), key);
    }
    const auto number = [&figures](const char *key) { return figures.value(QLatin1String(key)).toDouble(); };
    QCOMPARE(number("neighbours"), 16.0);
    QCOMPARE(number("rate_hz"), 50.0);
    QCOMPARE(number("boards"), 1.0);
    QVERIFY2(number("duration_s") >= 2.9, qPrintable(QString::number(number("duration_s"))));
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

QTEST_GUILESS_MAIN(TestStationBench)
#include "test_station_bench.moc"
