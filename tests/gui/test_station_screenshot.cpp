// `reloki-station --screenshot FILE --quit-after 2` on a real X server
// (label gl): the program exits 0 and leaves a PNG that is not one colour.

#include "ImageStats.h"

#include <QDir>
#include <QImage>
#include <QProcess>
#include <QTemporaryDir>
#include <QTest>

class TestStationScreenshot : public QObject {
    Q_OBJECT
private slots:
    void savesARenderedWindow();
};

void TestStationScreenshot::savesARenderedWindow()
{
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const QString file = dir.filePath(QStringLiteral("station.png"));

    QProcess process;
    process.start(QStringLiteral(RELOKI_STATION_EXE),
                  {QStringLiteral("--screenshot"), file, QStringLiteral("--quit-after"), QStringLiteral("2")});
    QVERIFY(process.waitForStarted());
    QVERIFY2(process.waitForFinished(90000), "reloki-station did not finish");
    const QString err = QString::fromUtf8(process.readAllStandardError());
    QCOMPARE(process.exitStatus(), QProcess::NormalExit);
    QVERIFY2(process.exitCode() == 0, qPrintable(err));
    QVERIFY2(!err.contains(QStringLiteral("3D view disabled")), qPrintable(err));

    QVERIFY(QFileInfo::exists(file));
    const QImage image(file);
    QVERIFY(!image.isNull());
    QVERIFY2(image.width() >= 800 && image.height() >= 500,
             qPrintable(QStringLiteral("%1x%2").arg(image.width()).arg(image.height())));
    const reloki::ImageStats stats = reloki::ImageStats::of(image);
    QVERIFY2(stats.dominantShare < 0.5, qPrintable(QString::number(stats.dominantShare)));
    QVERIFY(stats.looksRendered(0.02));

    const QString keepDir = qEnvironmentVariable("RELOKI_TEST_IMAGES");
    if (!keepDir.isEmpty())
        image.save(QDir(keepDir).filePath(QStringLiteral("station.png")));
}

QTEST_GUILESS_MAIN(TestStationScreenshot)
#include "test_station_screenshot.moc"
