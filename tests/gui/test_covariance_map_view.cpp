// The covariance map views: the heatmap of a recorded sweep made by
// `reloki sweep --simulate`, its hover text, empty cells, scales and
// ranges, the comparison of two arrays in the paper's colours, CSV export
// equal to `reloki covmap`, and files that are no sweep.

#include "CovarianceHeatmap.h"
#include "CovarianceMapView.h"

#include <QFile>
#include <QFontMetrics>
#include <QImage>
#include <QProcess>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>

#include <algorithm>
#include <cmath>

using namespace reloki;

namespace {

constexpr int kLoadTimeoutMs = 60000;

QString runReloki(const QStringList &arguments)
{
    QProcess process;
    process.start(QStringLiteral(RELOKI_CLI), arguments);
    if (!process.waitForFinished(180000))
        return QStringLiteral("did not finish");
    if (process.exitStatus() != QProcess::NormalExit || process.exitCode() != 0)
        return QString::fromUtf8(process.readAllStandardError());
    return {};
}

QByteArray readAll(const QString &path)
{
    QFile file(path);
    return file.open(QIODevice::ReadOnly) ? file.readAll() : QByteArray();
}

CellFigures cellWith(double rangeM, double panDeg, double tiltDeg, int readings, std::optional<double> gcErr)
{
    CellFigures figures;
    figures.cell = SweepCellTruth{rangeM, panDeg, tiltDeg};
    figures.readings = readings;
    figures.gcErrDeg = gcErr;
    figures.azErrDeg = gcErr ? std::optional<double>(-*gcErr) : std::nullopt;
    return figures;
}

bool sameFigures(const std::vector<CellFigures> &a, const std::vector<CellFigures> &b)
{
    if (a.size() != b.size())
        return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (!(a[i].cell == b[i].cell) || a[i].readings != b[i].readings || a[i].noBearing != b[i].noBearing ||
            a[i].gcErrDeg != b[i].gcErrDeg || a[i].log10DetCov != b[i].log10DetCov)
            return false;
    return true;
}

} // namespace

class TestCovarianceMapView : public QObject {
    Q_OBJECT
private slots:
    void initTestCase();
    void mapsASweepAsTheCommandLineDoes();
    void hoverNamesTheCellItsValueAndCount();
    void emptyCellsStayEmptyAndScalesChangeTheColours();
    void everyRangeSideBySide();
    void bothAxesAreNamed();
    void comparesTwoArraysInThePapersColours();
    void csvExportIsWhatTheCommandLineWrites();
    void aFileThatIsNoSweepIsAClearErrorAndTheMapStays();

private:
    QTemporaryDir m_dir;
    QString m_rta;
    QString m_orthogonal;
};

void TestCovarianceMapView::initTestCase()
{
    QVERIFY(m_dir.isValid());
    m_rta = m_dir.filePath(QStringLiteral("rta.db"));
    m_orthogonal = m_dir.filePath(QStringLiteral("orthogonal.db"));
    for (const auto &[array, path] :
         {std::pair{QStringLiteral("rta"), m_rta}, {QStringLiteral("orthogonal"), m_orthogonal}}) {
        const QString error =
            runReloki({QStringLiteral("sweep"), QStringLiteral("--simulate"), QStringLiteral("--grid"),
                       QStringLiteral("coarse"), QStringLiteral("--readings"), QStringLiteral("6"),
                       QStringLiteral("--array"), array, QStringLiteral("--output"), path});
        QVERIFY2(error.isEmpty(), qPrintable(error));
    }
}

void TestCovarianceMapView::mapsASweepAsTheCommandLineDoes()
{
    CovarianceMapView view;
    view.resize(1100, 600);
    view.show();
    QSignalSpy loaded(&view, &CovarianceMapView::loaded);
    view.openSweep(m_rta);
    QVERIFY(view.isLoading());
    QTRY_COMPARE_WITH_TIMEOUT(loaded.count(), 1, kLoadTimeoutMs);
    QVERIFY(!view.isLoading());

    const Result<std::vector<CellFigures>> expected = CovarianceMapView::loadMap(m_rta, SweepEstimateSource::Exact);
    QVERIFY2(expected, expected ? "" : expected.error().c_str());
    QVERIFY(sameFigures(view.heatmap()->figures(), *expected));
    QCOMPARE(int(view.heatmap()->figures().size()), 90); // coarse grid: 9 x 5 x 2
    QCOMPARE(view.heatmap()->ranges(), (std::vector<double>{1.5, 2.5}));
    QVERIFY2(view.statusText().contains(QStringLiteral("rta.db")) &&
                 view.statusText().contains(QStringLiteral("90 cell(s)")),
             qPrintable(view.statusText()));

    // The picture shows what cellColour says: a cell is filled with its colour.
    const QImage image = view.heatmap()->grab().toImage();
    int coloured = 0;
    for (const CellFigures &figures : view.heatmap()->figures()) {
        const std::optional<QRect> rect = view.heatmap()->cellRect(figures.cell);
        if (figures.cell.rangeM != 1.5) {
            QVERIFY(!rect); // one range at a time
            continue;
        }
        QVERIFY(rect);
        const std::optional<QColor> colour = view.heatmap()->cellColour(figures.cell);
        QCOMPARE(colour.has_value(), figures.gcErrDeg.has_value());
        if (colour) {
            QCOMPARE(image.pixelColor(rect->center()).rgb(), colour->rgb());
            ++coloured;
        }
    }
    QVERIFY(coloured > 30);

    // Another estimate source maps again, from the board's own estimates.
    view.setSource(SweepEstimateSource::Board);
    QTRY_COMPARE_WITH_TIMEOUT(loaded.count(), 2, kLoadTimeoutMs);
    const Result<std::vector<CellFigures>> board = CovarianceMapView::loadMap(m_rta, SweepEstimateSource::Board);
    QVERIFY(board);
    QVERIFY(sameFigures(view.heatmap()->figures(), *board));
}

void TestCovarianceMapView::hoverNamesTheCellItsValueAndCount()
{
    CovarianceHeatmap heatmap;
    heatmap.resize(800, 400);
    heatmap.setMap({cellWith(1.5, -45, 0, 50, 12.25), cellWith(1.5, 0, 0, 50, 3.5),
                    cellWith(1.5, 45, 0, 0, std::nullopt), cellWith(1.5, 0, 45, 50, std::nullopt)});
    const std::optional<QRect> rect = heatmap.cellRect(SweepCellTruth{1.5, -45, 0});
    QVERIFY(rect);
    const QString text = heatmap.describeAt(rect->center());
    QVERIFY2(text.contains(QStringLiteral("pan -45.0 deg, tilt 0.0 deg, range 1.50 m")), qPrintable(text));
    QVERIFY2(text.contains(QStringLiteral("Great-circle error: 12.25 deg")), qPrintable(text));
    QVERIFY2(text.contains(QStringLiteral("50 reading(s)")), qPrintable(text));

    const QString empty = heatmap.describeAt(heatmap.cellRect(SweepCellTruth{1.5, 45, 0})->center());
    QVERIFY2(empty.contains(QStringLiteral("Great-circle error: none")) &&
                 empty.contains(QStringLiteral("0 reading(s)")),
             qPrintable(empty));
    QVERIFY(heatmap.describeAt(QPoint(1, 1)).isEmpty());
    // A cell the sweep never visited is no cell.
    QVERIFY(!heatmap.cellRect(SweepCellTruth{1.5, 45, 45}));

    heatmap.setMetric(CovarianceHeatmap::Metric::Readings);
    QVERIFY(heatmap.describeAt(rect->center()).contains(QStringLiteral("Readings: 50")));
}

void TestCovarianceMapView::emptyCellsStayEmptyAndScalesChangeTheColours()
{
    CovarianceHeatmap heatmap;
    heatmap.resize(800, 400);
    heatmap.setMap({cellWith(1.5, -45, 0, 50, 1.0), cellWith(1.5, 0, 0, 50, 10.0), cellWith(1.5, 45, 0, 50, 100.0),
                    cellWith(1.5, 90, 0, 0, std::nullopt)});
    const auto colour = [&heatmap](double pan) { return heatmap.cellColour(SweepCellTruth{1.5, pan, 0}); };
    QVERIFY(!colour(90)); // no readings: left empty
    QCOMPARE(*heatmap.colourLimits(), (std::pair{1.0, 100.0}));
    // Auto: 10 lies near the low end of 1..100.
    const QColor lowAuto = *colour(-45);
    const QColor middleAuto = *colour(0);
    QVERIFY(*colour(45) != lowAuto);

    // Log: 1, 10, 100 are evenly spread, so 10 sits in the middle colour.
    heatmap.setScale(CovarianceHeatmap::Scale::Log);
    QCOMPARE(*heatmap.colourLimits(), (std::pair{0.0, 2.0}));
    QVERIFY(*colour(0) != middleAuto);
    QCOMPARE(*colour(-45), lowAuto);

    // Fixed: values beyond the limits take the end colours.
    heatmap.setScale(CovarianceHeatmap::Scale::Fixed);
    heatmap.setFixedLimits(10.0, 50.0);
    QCOMPARE(*heatmap.colourLimits(), (std::pair{10.0, 50.0}));
    QCOMPARE(*colour(-45), *colour(0));
    heatmap.setFixedLimits(1.0, 1.0); // refused: no span
    QCOMPARE(*heatmap.colourLimits(), (std::pair{10.0, 50.0}));

    // Log of a signed error: values <= 0 cannot be placed and stay empty.
    heatmap.setScale(CovarianceHeatmap::Scale::Log);
    heatmap.setMetric(CovarianceHeatmap::Metric::AzimuthError);
    QVERIFY(!colour(0));
    QVERIFY(!heatmap.colourLimits());
}

void TestCovarianceMapView::everyRangeSideBySide()
{
    CovarianceHeatmap heatmap;
    heatmap.resize(900, 500);
    heatmap.setMap({cellWith(1.5, 0, 0, 5, 1.0), cellWith(2.5, 0, 0, 5, 2.0), cellWith(3.5, 0, 0, 5, 3.0)});
    QCOMPARE(heatmap.rangeIndex(), 0);
    QVERIFY(heatmap.cellRect(SweepCellTruth{1.5, 0, 0}));
    QVERIFY(!heatmap.cellRect(SweepCellTruth{2.5, 0, 0}));
    heatmap.setRangeIndex(2);
    QVERIFY(heatmap.cellRect(SweepCellTruth{3.5, 0, 0}));
    QVERIFY(!heatmap.cellRect(SweepCellTruth{1.5, 0, 0}));

    heatmap.setRangeIndex(CovarianceHeatmap::kAllRanges);
    std::vector<QRect> rects;
    for (double range : {1.5, 2.5, 3.5}) {
        const std::optional<QRect> rect = heatmap.cellRect(SweepCellTruth{range, 0, 0});
        QVERIFY(rect);
        rects.push_back(*rect);
    }
    for (std::size_t i = 0; i < rects.size(); ++i)
        for (std::size_t j = i + 1; j < rects.size(); ++j)
            QVERIFY(!rects[i].intersects(rects[j]));
    // A new map that has the range shown keeps it.
    heatmap.setRangeIndex(1);
    heatmap.setMap({cellWith(2.5, 0, 0, 5, 1.0), cellWith(4.5, 0, 0, 5, 1.0)});
    QCOMPARE(heatmap.rangeIndex(), 0);
    QCOMPARE(heatmap.ranges()[std::size_t(heatmap.rangeIndex())], 2.5);
}

void TestCovarianceMapView::bothAxesAreNamed()
{
    // Left of the elevation tick labels (at most "-90") the axis's name
    // stands, as the azimuth's stands under its labels.
    CovarianceHeatmap heatmap;
    heatmap.resize(900, 500);
    std::vector<CellFigures> cells;
    for (double pan = -90.0; pan <= 90.0; pan += 45.0)
        for (double tilt = -60.0; tilt <= 60.0; tilt += 30.0)
            cells.push_back(cellWith(1.5, pan, tilt, 5, 1.0 + pan / 90.0));
    heatmap.setMap(cells);
    const QImage image = heatmap.grab().toImage();
    QRect plot;
    for (const CellFigures &figures : cells)
        plot = plot.united(*heatmap.cellRect(figures.cell));
    const int tickLabels = QFontMetrics(heatmap.font()).horizontalAdvance(QStringLiteral("-90")) + 8;
    const QRect name(0, plot.top(), plot.left() - tickLabels, plot.height());
    QVERIFY2(name.width() >= 8, qPrintable(QStringLiteral("%1 px left of the labels").arg(name.width())));
    const int background = qGray(image.pixel(1, plot.center().y()));
    int ink = 0;
    for (int y = name.top(); y <= name.bottom(); ++y)
        for (int x = name.left(); x <= name.right(); ++x)
            ink += std::abs(qGray(image.pixel(x, y)) - background) > 80;
    QVERIFY2(ink > 40, qPrintable(QStringLiteral("%1 pixel(s) of text left of the elevation labels").arg(ink)));
}

void TestCovarianceMapView::comparesTwoArraysInThePapersColours()
{
    CovarianceMapView view;
    view.resize(1100, 600);
    view.show();
    QSignalSpy loaded(&view, &CovarianceMapView::loaded);
    view.openComparison(m_rta, m_orthogonal);
    QTRY_COMPARE_WITH_TIMEOUT(loaded.count(), 1, kLoadTimeoutMs);
    QVERIFY(view.heatmap()->isComparison());

    const Result<std::vector<CellFigures>> a = CovarianceMapView::loadMap(m_rta, SweepEstimateSource::Exact);
    const Result<std::vector<CellFigures>> b = CovarianceMapView::loadMap(m_orthogonal, SweepEstimateSource::Exact);
    QVERIFY(a && b);
    const MapComparison expected = compareMaps(*a, *b);
    const MapComparison &shown = *view.heatmap()->comparison();
    QCOMPARE(shown.green, expected.green);
    QCOMPARE(shown.yellow, expected.yellow);
    QCOMPARE(shown.red, expected.red);
    QCOMPARE(shown.none, expected.none);
    QCOMPARE(shown.green + shown.yellow + shown.red + shown.none, 90);
    QVERIFY2(view.statusText().contains(QStringLiteral("%1 green").arg(expected.green)), qPrintable(view.statusText()));

    const QImage image = view.heatmap()->grab().toImage();
    int checked = 0;
    for (const CellComparison &cell : shown.cells) {
        const std::optional<QRect> rect = view.heatmap()->cellRect(cell.cell);
        if (!rect)
            continue;
        const std::optional<QColor> colour = view.heatmap()->cellColour(cell.cell);
        QCOMPARE(colour.has_value(), cell.cellClass != CellClass::None);
        if (!colour)
            continue;
        QCOMPARE(image.pixelColor(rect->center()).rgb(), colour->rgb());
        const QString text = view.heatmap()->describeAt(rect->center());
        QVERIFY2(text.contains(QStringLiteral("D = ")), qPrintable(text));
        QVERIFY2(text.contains(QLatin1String(cellClassName(cell.cellClass))), qPrintable(text));
        ++checked;
    }
    QVERIFY(checked > 20);
    // For the docs: RELOKI_COVMAP_SCREENSHOT=PREFIX saves PREFIX-compare.png
    // and PREFIX-map.png (every range of the RTA sweep).
    if (const QString shot = qEnvironmentVariable("RELOKI_COVMAP_SCREENSHOT"); !shot.isEmpty()) {
        QVERIFY(view.grab().save(shot + QStringLiteral("-compare.png")));
        view.openSweep(m_rta);
        QTRY_COMPARE_WITH_TIMEOUT(loaded.count(), 2, kLoadTimeoutMs);
        view.heatmap()->setRangeIndex(CovarianceHeatmap::kAllRanges);
        QVERIFY(view.grab().save(shot + QStringLiteral("-map.png")));
    }
}

void TestCovarianceMapView::csvExportIsWhatTheCommandLineWrites()
{
    const QString fromCommand = m_dir.filePath(QStringLiteral("command.csv"));
    const QString error = runReloki({QStringLiteral("covmap"), m_rta, QStringLiteral("--csv"), fromCommand});
    QVERIFY2(error.isEmpty(), qPrintable(error));

    CovarianceMapView view;
    QSignalSpy loaded(&view, &CovarianceMapView::loaded);
    QSignalSpy exported(&view, &CovarianceMapView::exported);
    view.openSweep(m_rta);
    QTRY_COMPARE_WITH_TIMEOUT(loaded.count(), 1, kLoadTimeoutMs);
    const QString fromView = m_dir.filePath(QStringLiteral("view.csv"));
    view.exportCsv(fromView);
    QTRY_COMPARE_WITH_TIMEOUT(exported.count(), 1, 10000);
    QCOMPARE(readAll(fromView), readAll(fromCommand));

    QSignalSpy failed(&view, &CovarianceMapView::failed);
    view.exportCsv(m_dir.filePath(QStringLiteral("no-such-folder/view.csv")));
    QTRY_COMPARE_WITH_TIMEOUT(failed.count(), 1, 10000);
    QVERIFY2(failed.at(0).at(0).toString().contains(QStringLiteral("no-such-folder")),
             qPrintable(failed.at(0).at(0).toString()));
}

void TestCovarianceMapView::aFileThatIsNoSweepIsAClearErrorAndTheMapStays()
{
    CovarianceMapView view;
    QSignalSpy loaded(&view, &CovarianceMapView::loaded);
    QSignalSpy failed(&view, &CovarianceMapView::failed);
    view.openSweep(m_rta);
    QTRY_COMPARE_WITH_TIMEOUT(loaded.count(), 1, kLoadTimeoutMs);
    const std::size_t cells = view.heatmap()->figures().size();

    const QString text = m_dir.filePath(QStringLiteral("notes.db"));
    {
        QFile file(text);
        QVERIFY(file.open(QIODevice::WriteOnly));
        file.write("this is not a recording\n");
    }
    for (const QString &path : {text, m_dir.filePath(QStringLiteral("missing.db"))}) {
        const int before = failed.count();
        view.openSweep(path);
        QTRY_COMPARE_WITH_TIMEOUT(failed.count(), before + 1, kLoadTimeoutMs);
        const QString message = failed.last().at(0).toString();
        QVERIFY2(message.contains(QFileInfo(path).fileName()), qPrintable(message));
        QVERIFY2(view.statusText().startsWith(QStringLiteral("Cannot map")), qPrintable(view.statusText()));
        QCOMPARE(view.heatmap()->figures().size(), cells);
    }
}

QTEST_MAIN(TestCovarianceMapView)
#include "test_covariance_map_view.moc"
