// SceneView on a real X server (label gl): it renders, presets and arrays
// change the picture, the camera round-trips, the mouse moves the camera,
// and a view that changes its GL context (undocking) keeps rendering.

#include "ArrayGeometry.h"
#include "CameraState.h"
#include "Carrier.h"
#include "ImageStats.h"
#include "CovarianceMapView.h"
#include "Hover.h"
#include "MainWindow.h"
#include "NeighbourMarker.h"
#include "PipelineHost.h"
#include "StationState.h"
#include "SceneView.h"

#include <QApplication>
#include <QDir>
#include <QDockWidget>
#include <QMainWindow>
#include <QTest>
#include <QWheelEvent>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>

using namespace reloki;

namespace {

ArrayGeometry rta()
{
    auto array = ArrayGeometry::rta(*Carrier::forChannel(5));
    if (!array)
        qFatal("rta: %s", array.error().c_str());
    return *array;
}

ArrayGeometry orthogonal()
{
    auto array = ArrayGeometry::orthogonal(*Carrier::forChannel(5));
    if (!array)
        qFatal("orthogonal: %s", array.error().c_str());
    return *array;
}

// Share of pixels that differ clearly between two same-sized images.
double differenceShare(const QImage &a, const QImage &b)
{
    if (a.size() != b.size() || a.isNull())
        return 1.0;
    const QImage x = a.convertToFormat(QImage::Format_RGB32);
    const QImage y = b.convertToFormat(QImage::Format_RGB32);
    long differing = 0;
    for (int row = 0; row < x.height(); ++row) {
        const auto *p = reinterpret_cast<const QRgb *>(x.constScanLine(row));
        const auto *q = reinterpret_cast<const QRgb *>(y.constScanLine(row));
        for (int col = 0; col < x.width(); ++col) {
            if (ImageStats::colourDistance(p[col], q[col]) > 30)
                ++differing;
        }
    }
    return double(differing) / (double(x.width()) * x.height());
}

double distance(const CameraState &state)
{
    double sum = 0.0;
    for (int i = 0; i < 3; ++i)
        sum += (state.position[i] - state.focalPoint[i]) * (state.position[i] - state.focalPoint[i]);
    return std::sqrt(sum);
}

QString describe(const ImageStats &stats)
{
    return QStringLiteral("dominant %1%, foreground %2%, mean level %3")
        .arg(stats.dominantShare * 100.0, 0, 'f', 1)
        .arg(stats.foregroundShare * 100.0, 0, 'f', 2)
        .arg(stats.meanLevel, 0, 'f', 1);
}

// Saves the frame next to the test when RELOKI_TEST_IMAGES names a folder,
// so a failure can be looked at.
void keep(const QImage &image, const QString &name)
{
    const QString dir = qEnvironmentVariable("RELOKI_TEST_IMAGES");
    if (!dir.isEmpty())
        image.save(QDir(dir).filePath(name + QStringLiteral(".png")));
}

} // namespace

class TestSceneView : public QObject {
    Q_OBJECT
private slots:
    void initTestCase();
    void cleanupTestCase();
    void rendersMoreThanTheBackground();
    void drawsWithoutMultisamplingOnASoftwareRasteriser();
    void backgroundIsTheDarkGreyGradient();
    void presetsChangeTheImage();
    void cameraStateRoundTrips();
    void rejectsAnInvalidCamera();
    void drawsTheArrayItIsGiven();
    void mouseDragOrbitsAndWheelZooms();
    void keepsRenderingAfterUndocking();
    void hoverFindsSolidAndHollowMarkers();
    void coverageSphereShowsTheMapAroundTheBoard();
    void aMarkerWithACovarianceShowsItsEllipsoid();
    void eachMarkerIsLabelledWithItsIdBesideIt();
    void anIdKeepsOffTheCaptions();
    void eachNeighboursTrailIsDrawnAndTrailsStayApart();
    void anUnchangedSceneIsRenderedOnce();
    void aFrameRenderedAheadIsPaintedWithoutRenderingAgain();
    void trailsAreThinnedAndNothingIsAllocatedPerFrame();

private:
    SceneView *view() const { return m_window->sceneView(); }

    StationState m_state;
    std::unique_ptr<PipelineHost> m_pipeline = std::make_unique<PipelineHost>(m_state);
    std::unique_ptr<MainWindow> m_window;
};

void TestSceneView::initTestCase()
{
    QString reason;
    QVERIFY2(SceneView::isSupported(&reason), qPrintable(reason));
    m_window = std::make_unique<MainWindow>(StationOptions{}, m_state, *m_pipeline, SceneBackend::OpenGl);
    m_window->setBoardArray(rta(), QStringLiteral("test"));
    // The view alone, at the size these pixel counts were made for.
    for (QDockWidget *dock : m_window->findChildren<QDockWidget *>())
        dock->hide();
    m_window->resize(1200, 800);
    m_window->show();
    QVERIFY(QTest::qWaitForWindowExposed(m_window.get()));
    QVERIFY(view());
}

void TestSceneView::cleanupTestCase() { m_window.reset(); }

void TestSceneView::rendersMoreThanTheBackground()
{
    view()->resetView();
    const QImage image = view()->grabFramebuffer();
    keep(image, QStringLiteral("default"));
    QVERIFY(!image.isNull());
    QCOMPARE(image.size(), view()->size() * view()->devicePixelRatio());
    const ImageStats stats = ImageStats::of(image);
    // Grid, rings, axes, labels and the array: well above 2% of the view.
    QVERIFY2(stats.looksRendered(0.02), qPrintable(describe(stats)));
}

void TestSceneView::drawsWithoutMultisamplingOnASoftwareRasteriser()
{
    QVERIFY(!view()->grabFramebuffer().isNull());
    const QString name = view()->rendererName();
    QVERIFY(!name.isEmpty());
    // This machine's OpenGL is Mesa's llvmpipe under Xvfb; a GPU keeps 4.
    const bool software = name.contains(QLatin1String("llvmpipe"), Qt::CaseInsensitive) ||
                          name.contains(QLatin1String("softpipe"), Qt::CaseInsensitive);
    QCOMPARE(view()->multiSamples(), software ? 0 : 4);
}

void TestSceneView::backgroundIsTheDarkGreyGradient()
{
    view()->setViewPreset(ViewPreset::Front);
    const QImage image = view()->grabFramebuffer().convertToFormat(QImage::Format_RGB32);
    // Seen edge-on the ground is a line across the middle: the top and
    // bottom rows are background, lighter at the top, and not black.
    const QColor top = image.pixelColor(image.width() - 3, 2);
    const QColor bottom = image.pixelColor(image.width() - 3, image.height() - 3);
    QVERIFY2(bottom.lightness() > 15, qPrintable(bottom.name()));
    QVERIFY2(top.lightness() > bottom.lightness() + 20, qPrintable(top.name() + QLatin1Char(' ') + bottom.name()));
    const QColor expectedTop = SceneView::backgroundTopColor();
    QVERIFY2(std::abs(top.red() - expectedTop.red()) < 12 && std::abs(top.blue() - expectedTop.blue()) < 12,
             qPrintable(top.name() + QLatin1String(" vs ") + expectedTop.name()));
}

void TestSceneView::presetsChangeTheImage()
{
    view()->resetView();
    const QImage perspective = view()->grabFramebuffer();
    view()->setViewPreset(ViewPreset::Top);
    const QImage top = view()->grabFramebuffer();
    view()->setViewPreset(ViewPreset::Front);
    const QImage front = view()->grabFramebuffer();
    view()->setViewPreset(ViewPreset::Side);
    const QImage side = view()->grabFramebuffer();
    keep(top, QStringLiteral("top"));
    keep(front, QStringLiteral("front"));
    keep(side, QStringLiteral("side"));

    for (const QImage *image : {&top, &front, &side}) {
        const ImageStats stats = ImageStats::of(*image);
        QVERIFY2(stats.looksRendered(0.005), qPrintable(describe(stats)));
    }
    QVERIFY(differenceShare(perspective, top) > 0.02);
    QVERIFY(differenceShare(top, front) > 0.02);
    QVERIFY(differenceShare(front, side) > 0.005);

    // A preset is a fixed camera: asking again gives the same picture.
    view()->setViewPreset(ViewPreset::Top);
    QVERIFY(differenceShare(top, view()->grabFramebuffer()) < 0.001);
}

void TestSceneView::cameraStateRoundTrips()
{
    view()->setViewPreset(ViewPreset::Side);
    const CameraState side = view()->cameraState();
    QVERIFY(side.isValid());
    const QImage expected = view()->grabFramebuffer();

    view()->resetView();
    QVERIFY(!(view()->cameraState() == side));
    const auto restored = CameraState::fromByteArray(side.toByteArray());
    QVERIFY(restored);
    QVERIFY(view()->setCameraState(*restored));
    QVERIFY(differenceShare(expected, view()->grabFramebuffer()) < 0.001);
}

void TestSceneView::rejectsAnInvalidCamera()
{
    view()->resetView();
    const CameraState before = view()->cameraState();
    CameraState bad = before;
    bad.position = bad.focalPoint;
    QVERIFY(!view()->setCameraState(bad));
    bad = before;
    bad.viewAngleDeg = std::nan("");
    QVERIFY(!view()->setCameraState(bad));
    QCOMPARE(view()->cameraState(), before);
}

void TestSceneView::drawsTheArrayItIsGiven()
{
    view()->resetView();
    QCOMPARE(view()->arrayDisplayScale(), 50.0);
    const QImage withRta = view()->grabFramebuffer();
    view()->setArray(orthogonal());
    QCOMPARE(view()->arrayDisplayScale(), 20.0);
    const QImage withOrthogonal = view()->grabFramebuffer();
    keep(withOrthogonal, QStringLiteral("orthogonal"));
    QVERIFY(differenceShare(withRta, withOrthogonal) > 0.002);

    // The orthogonal array's three ambiguous baselines are drawn orange.
    const QImage rgb = withOrthogonal.convertToFormat(QImage::Format_RGB32);
    int orange = 0;
    for (int y = 0; y < rgb.height(); ++y) {
        for (int x = 0; x < rgb.width(); ++x) {
            const QColor c = rgb.pixelColor(x, y);
            if (c.red() > 170 && c.green() > 60 && c.green() < 150 && c.blue() < 70)
                ++orange;
        }
    }
    QVERIFY2(orange > 100, qPrintable(QString::number(orange)));

    view()->setArray(rta());
    QVERIFY(differenceShare(withRta, view()->grabFramebuffer()) < 0.001);
}

void TestSceneView::mouseDragOrbitsAndWheelZooms()
{
    view()->resetView();
    const CameraState before = view()->cameraState();
    const QPoint centre = view()->rect().center();
    QTest::mousePress(view(), Qt::LeftButton, Qt::NoModifier, centre);
    for (int step = 1; step <= 10; ++step)
        QTest::mouseMove(view(), centre + QPoint(12 * step, 4 * step));
    QTest::mouseRelease(view(), Qt::LeftButton, Qt::NoModifier, centre + QPoint(120, 40));
    const CameraState orbited = view()->cameraState();
    QVERIFY(!(orbited == before));
    // Orbiting keeps the distance to the focal point.
    QVERIFY(std::abs(distance(orbited) - distance(before)) < 1e-6 * distance(before));

    QWheelEvent wheel(QPointF(centre), view()->mapToGlobal(QPointF(centre)), QPoint(), QPoint(0, 120), Qt::NoButton,
                      Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(view(), &wheel);
    QVERIFY(distance(view()->cameraState()) < distance(orbited));
}

void TestSceneView::keepsRenderingAfterUndocking()
{
    // A dock that floats moves the view to a new top-level window; the view
    // keeps its own context and must go on drawing there and back.
    QMainWindow host;
    auto *dock = new QDockWidget(QStringLiteral("3D"), &host);
    auto *docked = new SceneView(dock);
    docked->setArray(rta());
    dock->setWidget(docked);
    host.setCentralWidget(new QWidget(&host));
    host.addDockWidget(Qt::LeftDockWidgetArea, dock);
    host.resize(900, 600);
    host.show();
    QVERIFY(QTest::qWaitForWindowExposed(&host));
    QVERIFY(ImageStats::of(docked->grabFramebuffer()).looksRendered(0.01));

    dock->setFloating(true);
    dock->resize(500, 400);
    QVERIFY(QTest::qWaitForWindowExposed(dock));
    const QImage floating = docked->grabFramebuffer();
    keep(floating, QStringLiteral("floating"));
    const ImageStats stats = ImageStats::of(floating);
    QVERIFY2(stats.looksRendered(0.01), qPrintable(describe(stats)));

    dock->setFloating(false);
    QTest::qWait(50);
    QVERIFY(ImageStats::of(docked->grabFramebuffer()).looksRendered(0.01));
}

void TestSceneView::hoverFindsSolidAndHollowMarkers()
{
    // A marker without a current bearing is drawn as a hollow shell; it
    // must answer a hover just like a solid one.
    NeighbourMarker solid;
    solid.neighbourId = 1;
    solid.position = Eigen::Vector3d(1.5, 0.4, 0.2);
    solid.colour = Qt::red;
    solid.rangeM = 1.6;
    NeighbourMarker hollow = solid;
    hollow.neighbourId = 2;
    hollow.position = Eigen::Vector3d(-0.5, -1.6, -0.3);
    hollow.hasBearing = false;
    // Heard by a board that is away: its hover says so instead of a rate.
    hollow.away = "board 3 away (reconnecting), last seen 4 s ago";
    // A view of its own: the window's would redraw its (empty) snapshot.
    SceneView scene;
    scene.setArray(rta());
    scene.resize(800, 600);
    scene.show();
    QVERIFY(QTest::qWaitForWindowExposed(&scene));
    scene.setNeighbours({solid, hollow});
    QTest::qWait(50);

    for (const NeighbourMarker &marker : {solid, hollow}) {
        const QString expected = QStringLiteral("#%1").arg(marker.neighbourId);
        const reloki::test::HoverOutcome hover = reloki::test::hoverUntil(
            &scene, [&] { return scene.neighbourPosition(0, marker.neighbourId); },
            [&] { return scene.hoverText().startsWith(expected); }, 10000);
        QVERIFY(hover.targetFound);
        const bool hovered = hover.answered;
        QVERIFY2(hovered, qPrintable(QStringLiteral("hover text after 10 s: '%1'").arg(scene.hoverText())));
    }
    QVERIFY2(scene.hoverText().contains(QStringLiteral("no bearing")), qPrintable(scene.hoverText()));
    QVERIFY2(scene.hoverText().endsWith(QStringLiteral("\nboard 3 away (reconnecting), last seen 4 s ago")),
             qPrintable(scene.hoverText()));
    QVERIFY2(!scene.hoverText().contains(QStringLiteral("last sample")), qPrintable(scene.hoverText()));
}

void TestSceneView::coverageSphereShowsTheMapAroundTheBoard()
{
    view()->resetView();
    const QImage before = view()->grabFramebuffer();
    QCOMPARE(view()->coverageCellCount(), std::size_t(0));

    // A coarse map at 1.5 m: the error grows with the elevation.
    std::vector<CellFigures> figures;
    for (double pan = -180.0; pan <= 180.0; pan += 45.0) {
        for (double tilt = -90.0; tilt <= 90.0; tilt += 45.0) {
            CellFigures cell;
            cell.cell = SweepCellTruth{1.5, pan, tilt};
            cell.readings = 10;
            cell.gcErrDeg = tilt + 91.0;
            figures.push_back(cell);
        }
    }
    CovarianceMapView *maps = m_window->covarianceMapView();
    maps->heatmap()->setMap(figures);
    QCOMPARE(view()->coverageCellCount(), std::size_t(0)); // not asked for yet
    maps->setSphereShown(true);
    // Pan +180 is the same directions as -180: 8 pans x 5 tilts.
    QCOMPARE(view()->coverageCellCount(), std::size_t(40));
    const QImage withSphere = view()->grabFramebuffer();
    keep(withSphere, QStringLiteral("coverage-sphere"));
    QVERIFY2(differenceShare(before, withSphere) > 0.05,
             qPrintable(QString::number(differenceShare(before, withSphere))));
    // Seen from above, the far inside shows the cells in the heatmap's own
    // colours (unlit): the bottom (lowest error) and the 45 deg band.
    const QImage rgb = withSphere.convertToFormat(QImage::Format_RGB32);
    for (const double tilt : {-90.0, 45.0}) {
        const QRgb expected = maps->heatmap()->cellColour(SweepCellTruth{1.5, 0.0, tilt})->rgb();
        int matching = 0;
        for (int y = 0; y < rgb.height(); ++y)
            for (int x = 0; x < rgb.width(); ++x) {
                const QColor c = rgb.pixelColor(x, y);
                const QColor e = QColor::fromRgb(expected);
                if (std::abs(c.red() - e.red()) + std::abs(c.green() - e.green()) + std::abs(c.blue() - e.blue()) <= 6)
                    ++matching;
            }
        QVERIFY2(matching > 2000, qPrintable(QStringLiteral("tilt %1: %2 pixels").arg(tilt).arg(matching)));
    }

    // A cell without a value is a hole; the sphere follows the map.
    figures.front().gcErrDeg.reset();
    maps->heatmap()->setMap(figures);
    QCOMPARE(view()->coverageCellCount(), std::size_t(39));

    maps->setSphereShown(false);
    QCOMPARE(view()->coverageCellCount(), std::size_t(0));
    QVERIFY(differenceShare(before, view()->grabFramebuffer()) < 0.001);
    maps->heatmap()->clear();
}

void TestSceneView::aMarkerWithACovarianceShowsItsEllipsoid()
{
    view()->resetView();
    NeighbourMarker marker;
    marker.neighbourId = 7;
    marker.position = Eigen::Vector3d(2.0, 1.0, 0.3);
    marker.colour = QColor(40, 220, 90);
    marker.rangeM = marker.position.norm();
    view()->setNeighbours({marker});
    const QImage plain = view()->grabFramebuffer();
    // Half a metre along x, a quarter across: a wireframe well beyond the marker.
    marker.covariance = Eigen::Vector3d(0.18 * 0.18, 0.09 * 0.09, 0.05 * 0.05).asDiagonal();
    view()->setNeighbours({marker});
    const QImage withEllipsoid = view()->grabFramebuffer();
    keep(withEllipsoid, QStringLiteral("ellipsoid"));
    QVERIFY2(differenceShare(plain, withEllipsoid) > 0.001,
             qPrintable(QString::number(differenceShare(plain, withEllipsoid))));
    // A covariance that is not one draws nothing more.
    marker.covariance = Eigen::Matrix3d::Constant(std::nan(""));
    view()->setNeighbours({marker});
    QVERIFY(differenceShare(plain, view()->grabFramebuffer()) < 0.001);
    view()->setNeighbours({});
}

void TestSceneView::eachMarkerIsLabelledWithItsIdBesideIt()
{
    // The ids are painted over the frame, not drawn by VTK: the same marker
    // under another id differs only there, just above and right of it.
    view()->resetView();
    NeighbourMarker marker;
    marker.neighbourId = 1;
    marker.position = Eigen::Vector3d(2.0, -0.5, 0.3);
    marker.colour = QColor(230, 120, 40);
    marker.rangeM = marker.position.norm();
    view()->setNeighbours({marker});
    const QImage one = view()->grabFramebuffer().convertToFormat(QImage::Format_RGB32);
    const auto at = view()->neighbourPosition(0, 1);
    QVERIFY(at);
    marker.neighbourId = 48;
    view()->setNeighbours({marker});
    const QImage other = view()->grabFramebuffer().convertToFormat(QImage::Format_RGB32);
    keep(other, QStringLiteral("label"));
    view()->setNeighbours({});

    const double dpr = view()->devicePixelRatioF();
    const QPoint centre = (*at * dpr).toPoint();
    QRect differing;
    for (int y = 0; y < one.height(); ++y) {
        for (int x = 0; x < one.width(); ++x) {
            if (ImageStats::colourDistance(one.pixel(x, y), other.pixel(x, y)) > 60)
                differing |= QRect(x, y, 1, 1);
        }
    }
    QVERIFY2(!differing.isEmpty(), "the two ids draw alike");
    const QRect beside(centre - QPoint(int(10 * dpr), int(60 * dpr)), QSize(int(90 * dpr), int(70 * dpr)));
    QVERIFY2(beside.contains(differing),
             qPrintable(QStringLiteral("the ids differ over (%1, %2) %3x%4, the marker is at (%5, %6)")
                            .arg(differing.x())
                            .arg(differing.y())
                            .arg(differing.width())
                            .arg(differing.height())
                            .arg(centre.x())
                            .arg(centre.y())));
}

void TestSceneView::anIdKeepsOffTheCaptions()
{
    // A marker under the top right caption: its id goes just below the
    // caption, beside the marker still, and the caption stays readable.
    view()->setCaption(QStringLiteral("Frame of board 9 (connected) \u2014 3 neighbour(s)"));
    view()->setTopDownMap(true); // a linear map from the board's plane to the view
    NeighbourMarker marker;
    marker.neighbourId = 5;
    marker.colour = QColor(230, 120, 40);
    const auto drawnAt = [&](const Eigen::Vector3d &position) {
        marker.position = position;
        marker.rangeM = position.norm();
        view()->setNeighbours({marker});
        view()->grabFramebuffer();
        const auto at = view()->neighbourPosition(0, 5);
        if (!at)
            qFatal("marker at %f %f not drawn", position.x(), position.y());
        return *at;
    };
    const QPointF origin = drawnAt(Eigen::Vector3d::Zero());
    const QPointF alongX = drawnAt(Eigen::Vector3d::UnitX()) - origin;
    const QPointF alongY = drawnAt(Eigen::Vector3d::UnitY()) - origin;
    const std::vector<QRect> captions = view()->captionRects();
    const auto caption = std::find_if(captions.begin(), captions.end(), [this](const QRect &box) {
        return box.right() > view()->width() / 2 && box.top() < view()->height() / 2;
    });
    QVERIFY(caption != captions.end());

    // Where the marker must be for its id to start inside the caption.
    const QPointF target = QPointF(caption->left() + 6.0, caption->center().y()) - origin;
    const double det = alongX.x() * alongY.y() - alongX.y() * alongY.x();
    QVERIFY(std::abs(det) > 1e-6);
    const double x = (target.x() * alongY.y() - target.y() * alongY.x()) / det;
    const double y = (alongX.x() * target.y() - alongX.y() * target.x()) / det;
    const QPointF at = drawnAt(Eigen::Vector3d(x, y, 0.0));
    QVERIFY2(QRectF(*caption).contains(at), "the marker is not under the caption");
    const QImage frame = view()->grabFramebuffer();
    keep(frame, QStringLiteral("id-off-caption"));

    const std::vector<QRectF> labels = view()->labelRects();
    view()->setNeighbours({});
    view()->setTopDownMap(false);
    view()->setCaption(QString());
    QCOMPARE(labels.size(), std::size_t(1));
    for (const QRect &box : captions)
        QVERIFY2(
            !labels.front().intersects(QRectF(box)),
            qPrintable(
                QStringLiteral("the id at (%1, %2) covers a caption").arg(labels.front().x()).arg(labels.front().y())));
    QVERIFY(labels.front().top() >= caption->bottom());
    QVERIFY(labels.front().top() - at.y() < 40.0); // still beside its marker
    QCOMPARE(labels.front().left(), at.x());
}

void TestSceneView::eachNeighboursTrailIsDrawnAndTrailsStayApart()
{
    // All trails go into one VTK actor: each must still be its own line,
    // never joined to the next neighbour's.
    view()->resetView();
    const auto projected = [this](const Eigen::Vector3d &at) {
        NeighbourMarker probe;
        probe.neighbourId = 99;
        probe.position = at;
        view()->setNeighbours({probe});
        const auto position = view()->neighbourPosition(0, 99);
        return position ? (*position * view()->devicePixelRatioF()).toPoint() : QPoint(-1, -1);
    };
    const QPoint middleOfFirst = projected({2.0, -1.0, 0.5});
    const QPoint middleOfSecond = projected({3.0, 1.0, 0.5});
    const QPoint between = projected({2.5, 0.0, 0.5});

    const auto trailAlong = [](const Eigen::Vector3d &from, const Eigen::Vector3d &to) {
        std::vector<NeighbourMarker::TrailPoint> trail;
        for (int i = 0; i < 20; ++i)
            trail.push_back({from + (to - from) * (i / 20.0), 0.1 * (20 - i)});
        return trail;
    };
    NeighbourMarker first;
    first.neighbourId = 1;
    first.colour = QColor(250, 60, 60);
    first.position = Eigen::Vector3d(2.0, -0.5, 0.5);
    first.trailSpanS = 60.0;
    NeighbourMarker second = first;
    second.neighbourId = 2;
    second.colour = QColor(60, 230, 250);
    second.position = Eigen::Vector3d(3.0, 1.5, 0.5);
    view()->setNeighbours({first, second});
    const QImage without = view()->grabFramebuffer().convertToFormat(QImage::Format_RGB32);
    first.trail = trailAlong({2.0, -1.5, 0.5}, first.position);
    second.trail = trailAlong({3.0, 0.5, 0.5}, second.position);
    view()->setNeighbours({first, second});
    const QImage with = view()->grabFramebuffer().convertToFormat(QImage::Format_RGB32);
    keep(with, QStringLiteral("trails"));
    view()->setNeighbours({});

    // Whether any pixel within 2 of `at` changed clearly.
    const auto drawnNear = [&](QPoint at) {
        for (int dy = -2; dy <= 2; ++dy) {
            for (int dx = -2; dx <= 2; ++dx) {
                const QPoint p = at + QPoint(dx, dy);
                if (!with.rect().contains(p))
                    continue;
                if (ImageStats::colourDistance(without.pixel(p), with.pixel(p)) > 60)
                    return true;
            }
        }
        return false;
    };
    QVERIFY2(drawnNear(middleOfFirst), "the first trail is not drawn");
    QVERIFY2(drawnNear(middleOfSecond), "the second trail is not drawn");
    QVERIFY2(!drawnNear(between), "the two trails are joined into one line");
}

namespace {

// A neighbour circling at 3 m, its 60 s trail at 20 Hz up to `nowUs`.
NeighbourMarker circling(std::uint16_t id, qint64 nowUs)
{
    const auto at = [](qint64 us) {
        const double turn = double(us) / 1e6 * 0.4;
        return Eigen::Vector3d(3.0 * std::cos(turn), 3.0 * std::sin(turn), 0.5);
    };
    NeighbourMarker marker;
    marker.neighbourId = id;
    marker.colour = QColor(90, 200, 120);
    marker.trailSpanS = 60.0;
    const qint64 stepUs = 50'000;
    for (qint64 t = (nowUs - 60'000'000) / stepUs * stepUs + stepUs; t <= nowUs; t += stepUs)
        marker.trail.push_back({at(t), double(nowUs - t) / 1e6, t});
    marker.position = marker.trail.back().position;
    return marker;
}

} // namespace

void TestSceneView::anUnchangedSceneIsRenderedOnce()
{
    // The same snapshot again (markers, caption) leaves the frame as it is:
    // the view paints the last one and VTK renders nothing.
    view()->resetView();
    const std::vector<NeighbourMarker> markers{circling(3, 100'000'000), circling(4, 100'500'000)};
    const QString caption = QStringLiteral("Frame of board 7 (live) — 2 neighbours");
    const std::uint64_t before = view()->drawStats().renders;
    for (int i = 0; i < 20; ++i) {
        view()->setNeighbours(markers);
        view()->setCaption(caption);
        view()->repaint();
    }
    const std::uint64_t renders = view()->drawStats().renders - before;
    QVERIFY2(renders <= 1, qPrintable(QStringLiteral("%1 renders of one unchanged scene").arg(renders)));
    view()->setNeighbours({});
    view()->setCaption({});
}

void TestSceneView::aFrameRenderedAheadIsPaintedWithoutRenderingAgain()
{
    // The window renders the 3D view's changed frame before it refreshes
    // the other views; the paint after it reads that frame back and
    // renders nothing, and shows what a frame rendered at the paint shows.
    view()->resetView();
    const std::vector<NeighbourMarker> markers{circling(3, 100'000'000), circling(4, 100'500'000)};
    view()->setNeighbours(markers);
    view()->repaint();
    const QImage renderedAtThePaint = view()->grabFramebuffer();

    view()->setNeighbours({});
    view()->repaint();
    view()->setNeighbours(markers);
    const std::uint64_t before = view()->drawStats().renders;
    view()->renderAhead();
    QCOMPARE(view()->drawStats().renders, before + 1);
    view()->renderAhead(); // nothing changed since
    view()->repaint();
    QCOMPARE(view()->drawStats().renders, before + 1);
    QCOMPARE(view()->grabFramebuffer(), renderedAtThePaint);

    // A hidden view renders nothing ahead: no paint would show it.
    view()->hide();
    view()->setNeighbours({});
    view()->renderAhead();
    QCOMPARE(view()->drawStats().renders, before + 1);
    view()->show();
    view()->repaint();
}

void TestSceneView::trailsAreThinnedAndNothingIsAllocatedPerFrame()
{
    // A minute of trail at 20 Hz: the newest seconds whole, the older ones
    // thinned; a neighbour that stays within a pixel draws a point or two.
    // Frame after frame the trail arrays and the image the frame is read
    // back into keep their storage.
    view()->resetView();
    NeighbourMarker still;
    still.neighbourId = 9;
    still.colour = QColor(200, 90, 90);
    still.position = Eigen::Vector3d(2.0, 1.0, 0.2);
    still.trailSpanS = 60.0;
    const auto stillAt = [&](qint64 nowUs) {
        NeighbourMarker marker = still;
        for (qint64 t = nowUs - 59'950'000; t <= nowUs; t += 50'000)
            marker.trail.push_back({still.position, double(nowUs - t) / 1e6, t});
        return marker;
    };
    qint64 nowUs = 200'000'000;
    view()->setNeighbours({stillAt(nowUs)});
    view()->repaint();
    const std::size_t stillDrawn = view()->drawStats().trailPointsDrawn;
    QVERIFY2(stillDrawn <= 3,
             qPrintable(QStringLiteral("%1 points for a neighbour that did not move").arg(stillDrawn)));

    const NeighbourMarker moving = circling(5, nowUs);
    view()->setNeighbours({moving});
    view()->repaint();
    const std::size_t drawn = view()->drawStats().trailPointsDrawn;
    // Every point of the newest 10 s (200 at 20 Hz) and the marker's end.
    QVERIFY2(drawn > 200 && drawn < moving.trail.size() * 6 / 10,
             qPrintable(QStringLiteral("%1 of %2 trail points drawn").arg(drawn).arg(moving.trail.size())));

    std::size_t capacity = 0;
    const void *bits = nullptr;
    const std::uint64_t rendersBefore = view()->drawStats().renders;
    for (int frame = 0; frame < 30; ++frame) {
        nowUs += 50'000;
        view()->setNeighbours({circling(5, nowUs), stillAt(nowUs)});
        view()->repaint();
        const SceneView::DrawStats stats = view()->drawStats();
        if (frame == 5) {
            capacity = stats.trailPointCapacity;
            bits = stats.frameBits;
        } else if (frame > 5) {
            QCOMPARE(stats.trailPointCapacity, capacity);
            QCOMPARE(stats.frameBits, bits);
        }
    }
    QVERIFY(bits);
    QCOMPARE(view()->drawStats().renders - rendersBefore, std::uint64_t(30));
    view()->setNeighbours({});
}

int main(int argc, char **argv)
{
    SceneView::prepareApplication();
    QApplication app(argc, argv);
    TestSceneView test;
    return QTest::qExec(&test, argc, argv);
}

#include "test_scene_view.moc"
