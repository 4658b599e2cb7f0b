// ViewExport: a PNG of a view written without any dialog, errors that name
// the file, the background write reporting back on the GUI thread; the
// charts' pictures (plot with legend) and names.

#include "NeighbourSelection.h"
#include "RangeRateChart.h"
#include "StationSamples.h"
#include "TimeChartView.h"
#include "ViewExport.h"

#include <QCheckBox>
#include <QDir>
#include <QFile>
#include <QImageReader>
#include <QLabel>
#include <QTemporaryDir>
#include <QTest>
#include <QThread>
#include <QThreadPool>

#include <memory>

using namespace reloki;

namespace {

QImage testImage()
{
    QImage image(64, 48, QImage::Format_RGB32);
    image.fill(QColor(200, 30, 40));
    image.setPixelColor(3, 5, QColor(10, 220, 30));
    return image;
}

} // namespace

class TestViewExport : public QObject {
    Q_OBJECT
private slots:
    void initTestCase();
    void savePngWritesADecodablePicture();
    void savePngSaysWhatWentWrongAndWithWhichFile();
    void saveViewPngSavesWhatTheViewShows();
    void writesInTheBackgroundAndAnswersOnTheGuiThread();
    void aContextGoneMeanwhileGetsNoAnswer();
    void suggestsATimestampedName();
    void rangeAndRatePlotsExportUnderTheirNames();

private:
    QTemporaryDir m_dir;
};

void TestViewExport::initTestCase() { QVERIFY(m_dir.isValid()); }

void TestViewExport::savePngWritesADecodablePicture()
{
    const QString path = m_dir.filePath(QStringLiteral("picture.png"));
    QCOMPARE(ViewExport::savePng(testImage(), path), QString());
    QImageReader reader(path);
    QCOMPARE(reader.format(), QByteArray("png"));
    const QImage back = reader.read();
    QCOMPARE(back.size(), QSize(64, 48));
    QCOMPARE(back.pixelColor(3, 5), QColor(10, 220, 30));
    QCOMPARE(back.pixelColor(40, 40), QColor(200, 30, 40));
    // Saving again replaces the file.
    QImage other = testImage();
    other.fill(Qt::white);
    QCOMPARE(ViewExport::savePng(other, path), QString());
    QCOMPARE(QImage(path).pixelColor(3, 5), QColor(Qt::white));
}

void TestViewExport::savePngSaysWhatWentWrongAndWithWhichFile()
{
    const QString missing = m_dir.filePath(QStringLiteral("no/such/folder/picture.png"));
    QString error = ViewExport::savePng(testImage(), missing);
    QVERIFY2(error.contains(missing), qPrintable(error));
    QVERIFY(!QFile::exists(missing));

    const QString folder = m_dir.filePath(QStringLiteral("a-folder"));
    QVERIFY(QDir().mkpath(folder));
    error = ViewExport::savePng(testImage(), folder);
    QVERIFY2(error.contains(folder), qPrintable(error));
    QVERIFY(QFileInfo(folder).isDir());

    const QString path = m_dir.filePath(QStringLiteral("never.png"));
    error = ViewExport::savePng(QImage(), path);
    QVERIFY2(error.contains(path) && error.contains(QStringLiteral("no picture")), qPrintable(error));
    QVERIFY(!QFile::exists(path));
    QVERIFY(!ViewExport::savePng(testImage(), QString()).isEmpty());
    QVERIFY(!ViewExport::saveViewPng(nullptr, path).isEmpty());
}

void TestViewExport::saveViewPngSavesWhatTheViewShows()
{
    QLabel view;
    view.setAutoFillBackground(true);
    QPalette palette = view.palette();
    palette.setColor(QPalette::Window, QColor(20, 90, 160));
    view.setPalette(palette);
    view.resize(120, 80);
    view.show();
    QVERIFY(QTest::qWaitForWindowExposed(&view));
    const QString path = m_dir.filePath(QStringLiteral("view.png"));
    QCOMPARE(ViewExport::saveViewPng(&view, path), QString());
    const QImage back(path);
    QCOMPARE(back.size(), QSize(120, 80) * view.devicePixelRatio());
    QCOMPARE(back.pixelColor(back.width() / 2, back.height() / 2), QColor(20, 90, 160));
}

void TestViewExport::writesInTheBackgroundAndAnswersOnTheGuiThread()
{
    QObject context;
    const QString path = m_dir.filePath(QStringLiteral("background.png"));
    bool answered = false;
    QString error = QStringLiteral("not answered");
    QThread *answeredOn = nullptr;
    ViewExport::savePngInBackground(testImage(), path, &context, [&](const QString &outcome) {
        answered = true;
        error = outcome;
        answeredOn = QThread::currentThread();
    });
    QTRY_VERIFY_WITH_TIMEOUT(answered, 10000);
    QCOMPARE(error, QString());
    QCOMPARE(answeredOn, QCoreApplication::instance()->thread());
    QCOMPARE(QImage(path).size(), QSize(64, 48));

    answered = false;
    const QString bad = m_dir.filePath(QStringLiteral("missing/background.png"));
    ViewExport::savePngInBackground(testImage(), bad, &context, [&](const QString &outcome) {
        answered = true;
        error = outcome;
    });
    QTRY_VERIFY_WITH_TIMEOUT(answered, 10000);
    QVERIFY2(error.contains(bad), qPrintable(error));
}

void TestViewExport::aContextGoneMeanwhileGetsNoAnswer()
{
    auto context = std::make_unique<QObject>();
    bool answered = false;
    const QString path = m_dir.filePath(QStringLiteral("orphan.png"));
    ViewExport::savePngInBackground(testImage(), path, context.get(), [&](const QString &) { answered = true; });
    context.reset();
    QVERIFY(QThreadPool::globalInstance()->waitForDone(10000));
    QCoreApplication::processEvents();
    QCoreApplication::sendPostedEvents();
    QVERIFY(!answered);
    QVERIFY(QFile::exists(path)); // the picture is still written
}

void TestViewExport::suggestsATimestampedName()
{
    const QDateTime when(QDate(2024, 3, 9), QTime(14, 5, 7));
    QCOMPARE(ViewExport::suggestedFileName(QStringLiteral("pair-phases"), when),
             QStringLiteral("pair-phases-20240309-140507.png"));
}

void TestViewExport::rangeAndRatePlotsExportUnderTheirNames()
{
    StationState state;
    NeighbourSelection selection;
    RangeRateChart chart(state, selection);
    chart.resize(740, 340);
    chart.show();
    QVERIFY(QTest::qWaitForWindowExposed(&chart));
    qint64 now = 1'700'000'000'000'000;
    for (int i = 0; i < 200; ++i) {
        now += 20'000;
        state.addSample(test::sampleAt(0, 1, now, 20.0, 5.0, 2.0 + i * 0.01));
        if (i % 10 == 0)
            chart.refresh(state.snapshot(now, 0));
    }
    selection.select(NeighbourKey{0, 1});
    chart.refresh(state.snapshot(now, 0));
    QCoreApplication::processEvents();

    QCOMPARE(chart.rangeView()->exportName(), QStringLiteral("range"));
    QCOMPARE(chart.rateView()->exportName(), QStringLiteral("rpp-rate"));
    const QImage range = chart.rangeView()->exportPicture();
    QCOMPARE(range.size(), chart.rangeView()->size() * chart.devicePixelRatio());
    // The rate plot comes with its legend: the colours say who is who.
    const QImage rate = chart.rateView()->exportPicture();
    const auto *legend = chart.findChild<QCheckBox *>(QStringLiteral("rateLegend0_1"));
    QVERIFY(legend);
    QVERIFY(rate.height() >= (chart.rateView()->height() + legend->height()) * chart.devicePixelRatio());
    const QString path = m_dir.filePath(QStringLiteral("rate.png"));
    QCOMPARE(ViewExport::savePng(rate, path), QString());
    QCOMPARE(QImage(path).size(), rate.size());
}

QTEST_MAIN(TestViewExport)
#include "test_view_export.moc"
