// `reloki-station --screenshot FILE --quit-after 2` on a real X server
// (label gl): the program exits 0 and leaves a PNG that is not one colour;
// and it draws no antenna array before a board has reported one.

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
    void drawsNoArrayNoBoardReported();
};

namespace {

/// The window's picture after `seconds`, from `reloki-station ARGUMENTS
/// --screenshot FILE --quit-after SECONDS`; null when none was saved.
QImage stationPicture(const QString &file, const QStringList &arguments, int seconds)
{
    QProcess process;
    process.start(QStringLiteral(RELOKI_STATION_EXE),
                  arguments + QStringList{QStringLiteral("--screenshot"), file, QStringLiteral("--quit-after"),
                                          QString::number(seconds)});
    if (!process.waitForFinished(90000)) {
        process.kill();
        process.waitForFinished();
        return {};
    }
    return QImage(file);
}

/// The pixels in the antennas' gold (ArrayLayer's kAntennaColour, lit),
/// told from the orange and amber of the legends and states by its hue.
int antennaPixels(const QImage &image)
{
    int count = 0;
    for (int y = 0; y < image.height(); ++y) {
        for (int x = 0; x < image.width(); ++x) {
            const QColor colour = image.pixelColor(x, y);
            count += colour.red() > 170 && colour.green() > colour.red() * 72 / 100 &&
                     colour.green() < colour.red() * 90 / 100 && colour.blue() < 110;
        }
    }
    return count;
}

} // namespace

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

void TestStationScreenshot::drawsNoArrayNoBoardReported()
{
    // A port with no board behind it reports no array: the 3D view shows
    // none (the simulated boards report theirs, which the view draws).
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const QImage simulated = stationPicture(dir.filePath(QStringLiteral("simulated.png")), {}, 3);
    QVERIFY(!simulated.isNull());
    QVERIFY2(antennaPixels(simulated) > 800, qPrintable(QString::number(antennaPixels(simulated))));
    const QImage noBoard = stationPicture(dir.filePath(QStringLiteral("no-board.png")),
                                          {QStringLiteral("--port"), QStringLiteral("/dev/nonexistent")}, 3);
    QVERIFY(!noBoard.isNull());
    // The amber of a reconnecting board's state and counters gives a few
    // hundred such pixels; the four antennas and their labels a thousand.
    QVERIFY2(antennaPixels(noBoard) < 500, qPrintable(QString::number(antennaPixels(noBoard))));
}

QTEST_GUILESS_MAIN(TestStationScreenshot)
#include "test_station_screenshot.moc"
