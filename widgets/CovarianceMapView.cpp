#include "CovarianceMapView.h"

#include "Background.h"
#include "SaveWholeFile.h"
#include "SessionReader.h"
#include "ViewExport.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSettings>
#include <QVBoxLayout>

#include <utility>

namespace reloki {

namespace {

const char *const kFolderKey = "covarianceMap/folder";

struct Loaded {
    std::vector<CellFigures> a;
    std::vector<CellFigures> b;
    QString error;
};

QString recordingFilter() { return CovarianceMapView::tr("Sweep recordings (*.db);;All files (*)"); }

QString lastFolder() { return QSettings().value(kFolderKey).toString(); }

void rememberFolder(const QString &path) { QSettings().setValue(kFolderKey, QFileInfo(path).absolutePath()); }

} // namespace

CovarianceMapView::CovarianceMapView(QWidget *parent)
    : QWidget(parent), m_heatmap(new CovarianceHeatmap(this)), m_source(new QComboBox(this)),
      m_range(new QComboBox(this)), m_metric(new QComboBox(this)), m_scale(new QComboBox(this)),
      m_fixedLow(new QDoubleSpinBox(this)), m_fixedHigh(new QDoubleSpinBox(this)),
      m_exportPng(new QPushButton(tr("Export PNG…"), this)), m_exportCsv(new QPushButton(tr("Export CSV…"), this)),
      m_sphere(new QPushButton(tr("Show on the 3D sphere"), this)), m_status(new QLabel(this))
{
    setObjectName(QStringLiteral("covarianceMapView"));
    auto *open = new QPushButton(tr("Open sweep…"), this);
    open->setObjectName(QStringLiteral("covarianceMapOpen"));
    open->setToolTip(tr("Map a recorded pan/tilt sweep (reloki sweep, or a rig recording with cell markers)"));
    connect(open, &QPushButton::clicked, this, &CovarianceMapView::promptOpenSweep);
    auto *compare = new QPushButton(tr("Compare two…"), this);
    compare->setObjectName(QStringLiteral("covarianceMapCompare"));
    compare->setToolTip(tr("Compare two sweeps cell by cell by the paper's rule: A better (green), comparable "
                           "(yellow), B better (red), at 10 deg"));
    connect(compare, &QPushButton::clicked, this, &CovarianceMapView::promptCompare);

    m_source->setObjectName(QStringLiteral("covarianceMapSource"));
    m_source->addItem(tr("Station, exact"), int(SweepEstimateSource::Exact));
    m_source->addItem(tr("Station, paper"), int(SweepEstimateSource::Paper));
    m_source->addItem(tr("Board"), int(SweepEstimateSource::Board));
    m_source->setToolTip(tr("Which estimate of each reading the map takes"));
    connect(m_source, &QComboBox::activated, this, [this] { reload(); });

    m_range->setObjectName(QStringLiteral("covarianceMapRange"));
    m_range->setToolTip(tr("One range, or every range side by side"));
    connect(m_range, &QComboBox::activated, this,
            [this](int index) { m_heatmap->setRangeIndex(m_range->itemData(index).toInt()); });

    m_metric->setObjectName(QStringLiteral("covarianceMapMetric"));
    for (const CovarianceHeatmap::Metric metric :
         {CovarianceHeatmap::Metric::GreatCircleError, CovarianceHeatmap::Metric::AzimuthError,
          CovarianceHeatmap::Metric::ElevationError, CovarianceHeatmap::Metric::AzimuthAbsError,
          CovarianceHeatmap::Metric::ElevationAbsError, CovarianceHeatmap::Metric::Log10DetCov,
          CovarianceHeatmap::Metric::NoBearingRate, CovarianceHeatmap::Metric::Readings})
        m_metric->addItem(CovarianceHeatmap::metricName(metric), int(metric));
    connect(m_metric, &QComboBox::currentIndexChanged, this,
            [this](int index) { m_heatmap->setMetric(CovarianceHeatmap::Metric(m_metric->itemData(index).toInt())); });

    m_scale->setObjectName(QStringLiteral("covarianceMapScale"));
    m_scale->addItem(tr("Auto"), int(CovarianceHeatmap::Scale::Auto));
    m_scale->addItem(tr("Fixed"), int(CovarianceHeatmap::Scale::Fixed));
    m_scale->addItem(tr("Log"), int(CovarianceHeatmap::Scale::Log));
    connect(m_scale, &QComboBox::currentIndexChanged, this, [this](int index) {
        const auto scale = CovarianceHeatmap::Scale(m_scale->itemData(index).toInt());
        m_heatmap->setScale(scale);
        m_fixedLow->setEnabled(scale == CovarianceHeatmap::Scale::Fixed);
        m_fixedHigh->setEnabled(scale == CovarianceHeatmap::Scale::Fixed);
    });
    for (QDoubleSpinBox *box : {m_fixedLow, m_fixedHigh}) {
        box->setRange(-1e6, 1e6);
        box->setDecimals(2);
        box->setEnabled(false);
        box->setKeyboardTracking(false);
        connect(box, &QDoubleSpinBox::valueChanged, this, &CovarianceMapView::updateFixedLimits);
    }
    m_fixedLow->setObjectName(QStringLiteral("covarianceMapFixedLow"));
    m_fixedHigh->setObjectName(QStringLiteral("covarianceMapFixedHigh"));
    m_fixedLow->setToolTip(tr("Lowest value of the fixed scale"));
    m_fixedHigh->setToolTip(tr("Highest value of the fixed scale"));
    m_fixedHigh->setValue(90.0);

    m_exportPng->setObjectName(QStringLiteral("covarianceMapExportPng"));
    connect(m_exportPng, &QPushButton::clicked, this,
            [this] { ViewExport::promptSavePng(this, QStringLiteral("covariance-map"), m_heatmap->grab().toImage()); });
    m_exportCsv->setObjectName(QStringLiteral("covarianceMapExportCsv"));
    connect(m_exportCsv, &QPushButton::clicked, this, [this] {
        const QString path =
            QFileDialog::getSaveFileName(this, tr("Export the map as CSV"), lastFolder(), tr("CSV files (*.csv)"));
        if (!path.isEmpty()) {
            rememberFolder(path);
            exportCsv(path);
        }
    });
    m_exportPng->setEnabled(false);
    m_exportCsv->setEnabled(false);
    m_sphere->setObjectName(QStringLiteral("covarianceMapSphere"));
    m_sphere->setCheckable(true);
    m_sphere->setToolTip(tr("Draw the range shown on a sphere around the board in the 3D view, to see where the "
                            "array is blind"));
    connect(m_sphere, &QPushButton::toggled, this, &CovarianceMapView::sphereChanged);
    connect(m_heatmap, &CovarianceHeatmap::changed, this, [this] {
        if (m_sphere->isChecked())
            emit sphereChanged();
    });

    auto *controls = new QHBoxLayout;
    controls->addWidget(open);
    controls->addWidget(compare);
    controls->addSpacing(12);
    controls->addWidget(new QLabel(tr("Estimate"), this));
    controls->addWidget(m_source);
    controls->addWidget(new QLabel(tr("Range"), this));
    controls->addWidget(m_range);
    controls->addWidget(new QLabel(tr("Metric"), this));
    controls->addWidget(m_metric);
    controls->addWidget(new QLabel(tr("Scale"), this));
    controls->addWidget(m_scale);
    controls->addWidget(m_fixedLow);
    controls->addWidget(m_fixedHigh);
    controls->addStretch(1);
    controls->addWidget(m_sphere);
    controls->addWidget(m_exportPng);
    controls->addWidget(m_exportCsv);

    m_status->setObjectName(QStringLiteral("covarianceMapStatus"));
    m_status->setTextInteractionFlags(Qt::TextSelectableByMouse);
    m_status->setWordWrap(true);
    auto *layout = new QVBoxLayout(this);
    layout->addLayout(controls);
    layout->addWidget(m_heatmap, 1);
    layout->addWidget(m_status);
    setStatus(tr("Open a sweep recording to see its map (reloki sweep --simulate makes one)."));
    syncRanges();
}

Result<std::vector<CellFigures>> CovarianceMapView::loadMap(const QString &path, SweepEstimateSource source)
{
    Result<std::unique_ptr<SessionReader>> reader = SessionReader::open(path);
    if (!reader)
        return Error{reader.error()};
    // Damage anywhere is one clear error, never a partial map.
    if (std::optional<Error> problem = (*reader)->checkIntegrity())
        return *problem;
    Result<CovarianceMap> map = readCovarianceMap(**reader, source);
    if (!map)
        return Error{map.error()};
    return map->figures();
}

void CovarianceMapView::openSweep(const QString &path)
{
    m_pathA = path;
    m_pathB.clear();
    reload();
}

void CovarianceMapView::openComparison(const QString &pathA, const QString &pathB)
{
    m_pathA = pathA;
    m_pathB = pathB;
    reload();
}

void CovarianceMapView::promptOpenSweep()
{
    const QString path =
        QFileDialog::getOpenFileName(this, tr("Open a sweep recording"), lastFolder(), recordingFilter());
    if (path.isEmpty())
        return;
    rememberFolder(path);
    openSweep(path);
}

void CovarianceMapView::promptCompare()
{
    const QString a =
        QFileDialog::getOpenFileName(this, tr("Sweep A (green where it is better)"), lastFolder(), recordingFilter());
    if (a.isEmpty())
        return;
    rememberFolder(a);
    const QString b =
        QFileDialog::getOpenFileName(this, tr("Sweep B (red where it is better)"), lastFolder(), recordingFilter());
    if (b.isEmpty())
        return;
    openComparison(a, b);
}

void CovarianceMapView::setSource(SweepEstimateSource source)
{
    const int index = m_source->findData(int(source));
    if (index < 0 || index == m_source->currentIndex())
        return;
    m_source->setCurrentIndex(index);
    reload();
}

SweepEstimateSource CovarianceMapView::source() const { return SweepEstimateSource(m_source->currentData().toInt()); }

void CovarianceMapView::reload()
{
    if (m_pathA.isEmpty())
        return;
    const int generation = ++m_generation;
    ++m_loading;
    const QString a = m_pathA;
    const QString b = m_pathB;
    const SweepEstimateSource source = this->source();
    setStatus(b.isEmpty() ? tr("Mapping %1…").arg(a) : tr("Comparing %1 with %2…").arg(a, b));
    runInBackground(
        this,
        [a, b, source] {
            Loaded loaded;
            Result<std::vector<CellFigures>> mapA = loadMap(a, source);
            if (!mapA) {
                loaded.error = QString::fromStdString(mapA.error());
                return loaded;
            }
            loaded.a = std::move(mapA).value();
            if (!b.isEmpty()) {
                Result<std::vector<CellFigures>> mapB = loadMap(b, source);
                if (!mapB) {
                    loaded.error = QString::fromStdString(mapB.error());
                    return loaded;
                }
                loaded.b = std::move(mapB).value();
            }
            return loaded;
        },
        [this, generation, a, b](Loaded result) {
            --m_loading;
            if (generation != m_generation)
                return; // a newer request is on its way
            if (!result.error.isEmpty()) {
                setStatus(tr("Cannot map: %1").arg(result.error));
                emit failed(result.error);
                return;
            }
            int readings = 0;
            for (const CellFigures &figures : result.a)
                readings += figures.readings;
            if (b.isEmpty()) {
                const std::size_t cells = result.a.size();
                m_heatmap->setMap(std::move(result.a));
                setStatus(tr("%1: %n cell(s)", nullptr, int(cells)).arg(QFileInfo(a).fileName()) +
                          tr(", %n reading(s)", nullptr, readings));
            } else {
                MapComparison comparison = compareMaps(result.a, result.b);
                setStatus(tr("A = %1, B = %2: %3 green (A better), %4 yellow, %5 red (B better), %6 not comparable")
                              .arg(QFileInfo(a).fileName(), QFileInfo(b).fileName())
                              .arg(comparison.green)
                              .arg(comparison.yellow)
                              .arg(comparison.red)
                              .arg(comparison.none));
                m_heatmap->setComparison(std::move(comparison));
            }
            syncRanges();
            m_metric->setEnabled(!m_heatmap->isComparison());
            m_scale->setEnabled(!m_heatmap->isComparison());
            m_exportPng->setEnabled(true);
            m_exportCsv->setEnabled(true);
            emit loaded();
        });
}

void CovarianceMapView::syncRanges()
{
    const int shown = m_heatmap->rangeIndex();
    m_range->clear();
    for (std::size_t i = 0; i < m_heatmap->ranges().size(); ++i)
        m_range->addItem(tr("%1 m").arg(m_heatmap->ranges()[i], 0, 'f', 1), int(i));
    if (m_heatmap->ranges().size() > 1)
        m_range->addItem(tr("All ranges"), CovarianceHeatmap::kAllRanges);
    const int index = m_range->findData(shown);
    m_range->setCurrentIndex(index >= 0 ? index : 0);
    m_range->setEnabled(m_range->count() > 0);
}

void CovarianceMapView::updateFixedLimits() { m_heatmap->setFixedLimits(m_fixedLow->value(), m_fixedHigh->value()); }

bool CovarianceMapView::isSphereShown() const { return m_sphere->isChecked(); }

void CovarianceMapView::setSphereShown(bool shown) { m_sphere->setChecked(shown); }

void CovarianceMapView::setStatus(const QString &text) { m_status->setText(text); }

QString CovarianceMapView::statusText() const { return m_status->text(); }

std::string CovarianceMapView::csvOf(const CovarianceHeatmap &heatmap)
{
    std::string text;
    if (heatmap.isComparison()) {
        text.append(kMapComparisonHeader).push_back('\n');
        for (const CellComparison &cell : heatmap.comparison()->cells)
            text.append(formatCellComparisonCsv(cell)).push_back('\n');
    } else {
        text.append(kCovarianceMapHeader).push_back('\n');
        for (const CellFigures &figures : heatmap.figures())
            text.append(formatCellFiguresCsv(figures)).push_back('\n');
    }
    return text;
}

void CovarianceMapView::exportCsv(const QString &path)
{
    QByteArray text = QByteArray::fromStdString(csvOf(*m_heatmap));
    runInBackground(
        this, [path, text = std::move(text)] { return saveWholeFile(path, text); },
        [this, path](const QString &error) {
            if (!error.isEmpty()) {
                setStatus(tr("CSV not saved: %1").arg(error));
                emit failed(error);
                return;
            }
            setStatus(tr("Saved %1").arg(path));
            emit exported(path);
        });
}

QVariantMap CovarianceMapView::saveSettings() const
{
    return {{QStringLiteral("source"), m_source->currentData()},
            {QStringLiteral("metric"), m_metric->currentData()},
            {QStringLiteral("scale"), m_scale->currentData()},
            {QStringLiteral("fixedLow"), m_fixedLow->value()},
            {QStringLiteral("fixedHigh"), m_fixedHigh->value()}};
}

void CovarianceMapView::restoreSettings(const QVariantMap &settings)
{
    const auto select = [](QComboBox *box, const QVariant &value) {
        if (const int index = box->findData(value); value.isValid() && index >= 0)
            box->setCurrentIndex(index);
    };
    select(m_source, settings.value(QStringLiteral("source")));
    select(m_metric, settings.value(QStringLiteral("metric")));
    select(m_scale, settings.value(QStringLiteral("scale")));
    if (settings.contains(QStringLiteral("fixedLow")))
        m_fixedLow->setValue(settings.value(QStringLiteral("fixedLow")).toDouble());
    if (settings.contains(QStringLiteral("fixedHigh")))
        m_fixedHigh->setValue(settings.value(QStringLiteral("fixedHigh")).toDouble());
}

} // namespace reloki
