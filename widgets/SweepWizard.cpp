#include "SweepWizard.h"

#include "Angles.h"
#include "WizardParts.h"

#include <QButtonGroup>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QLocale>
#include <QProgressBar>
#include <QPushButton>
#include <QRadioButton>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <optional>

namespace reloki {

namespace {

QDoubleSpinBox *gridBox(const QString &objectName, double lo, double hi, const QString &suffix, int decimals,
                        QWidget *parent)
{
    auto *box = new QDoubleSpinBox(parent);
    box->setObjectName(objectName);
    box->setRange(lo, hi);
    box->setDecimals(decimals);
    box->setSuffix(suffix);
    return box;
}

/// "3 min 20 s", "1 h 05 min", "12 s".
QString durationText(double seconds)
{
    const auto total = static_cast<long long>(std::llround(std::max(0.0, seconds)));
    if (total >= 3600)
        return SweepWizard::tr("%1 h %2 min").arg(total / 3600).arg((total % 3600) / 60, 2, 10, QLatin1Char('0'));
    if (total >= 60)
        return SweepWizard::tr("%1 min %2 s").arg(total / 60).arg(total % 60, 2, 10, QLatin1Char('0'));
    return SweepWizard::tr("%1 s").arg(total);
}

} // namespace

SweepWizard::SweepWizard(QWidget *parent) : QWizard(parent)
{
    setObjectName(QStringLiteral("sweepWizard"));
    setWindowTitle(tr("Pan/tilt sweep"));
    setWizardStyle(QWizard::ClassicStyle);
    setPage(SetupPage, createSetupPage());
    setPage(CapturePage, createCapturePage());
    setPage(DonePage, createDonePage());
    setStartId(SetupPage);
    setOption(QWizard::NoBackButtonOnLastPage, true);
    resize(760, 620);
}

QWizardPage *SweepWizard::createSetupPage()
{
    auto *page = new WizardStepPage([this] { return setupComplete(); });
    page->setObjectName(QStringLiteral("sweepSetupPage"));
    page->setTitle(tr("Board, source, rig, grid and session file"));
    page->setSubTitle(tr("The board on the pan/tilt rig records readings of one source cell by cell; the covariance "
                         "map of each cell comes from them. The sweep lives in its session file, so it can be paused, "
                         "resumed after a restart and recomputed later."));

    m_board = new QComboBox(page);
    m_board->setObjectName(QStringLiteral("sweepBoard"));
    m_source = new QComboBox(page);
    m_source->setObjectName(QStringLiteral("sweepSource"));
    m_source->setPlaceholderText(tr("no neighbour heard yet"));
    m_source->setToolTip(tr("The neighbour on the rig: its readings alone are counted, timed and mapped; other "
                            "neighbours' RPPs are recorded, but are no cell's readings"));
    m_manualRig = new QRadioButton(tr("I set the rig by hand, cell by cell"), page);
    m_manualRig->setObjectName(QStringLiteral("sweepManualRig"));
    m_boardMarkers = new QRadioButton(tr("The board's cell markers (a motorised or the simulated rig)"), page);
    m_boardMarkers->setObjectName(QStringLiteral("sweepBoardMarkers"));
    auto *rigGroup = new QButtonGroup(page);
    rigGroup->addButton(m_manualRig);
    rigGroup->addButton(m_boardMarkers);
    m_manualRig->setChecked(true);

    m_preset = new QComboBox(page);
    m_preset->setObjectName(QStringLiteral("sweepGridPreset"));
    m_preset->addItem(tr("The paper's: 15 deg steps, 1.5 to 7.5 m"), QStringLiteral("paper"));
    m_preset->addItem(tr("Coarse: 45 deg steps, 1.5 and 2.5 m"), QStringLiteral("coarse"));
    m_preset->addItem(tr("Between the paper's: moved half a step, to evaluate a correction table"),
                      QStringLiteral("between"));
    m_preset->addItem(tr("Custom"), QStringLiteral("custom"));
    const QString deg = tr(" deg");
    const QString metres = tr(" m");
    m_panMin = gridBox(QStringLiteral("sweepPanMin"), -180.0, 180.0, deg, 1, page);
    m_panMax = gridBox(QStringLiteral("sweepPanMax"), -180.0, 180.0, deg, 1, page);
    m_panStep = gridBox(QStringLiteral("sweepPanStep"), 0.1, 360.0, deg, 1, page);
    m_tiltMin = gridBox(QStringLiteral("sweepTiltMin"), -90.0, 90.0, deg, 1, page);
    m_tiltMax = gridBox(QStringLiteral("sweepTiltMax"), -90.0, 90.0, deg, 1, page);
    m_tiltStep = gridBox(QStringLiteral("sweepTiltStep"), 0.1, 180.0, deg, 1, page);
    m_rangeMin = gridBox(QStringLiteral("sweepRangeMin"), 0.1, 1000.0, metres, 2, page);
    m_rangeMax = gridBox(QStringLiteral("sweepRangeMax"), 0.1, 1000.0, metres, 2, page);
    m_rangeStep = gridBox(QStringLiteral("sweepRangeStep"), 0.01, 1000.0, metres, 2, page);
    m_readings = new QSpinBox(page);
    m_readings->setObjectName(QStringLiteral("sweepReadings"));
    m_readings->setRange(1, 65535);
    m_cells = wizardLabel(QStringLiteral("sweepCells"), page);

    m_file = new QLineEdit(page);
    m_file->setObjectName(QStringLiteral("sweepFile"));
    m_file->setPlaceholderText(tr("the session file, e.g. sweep-rta.db"));
    m_browse = new QPushButton(tr("Choose…"), page);
    m_browse->setObjectName(QStringLiteral("sweepBrowse"));
    m_newFile = new QRadioButton(tr("Start a new sweep in a new file"), page);
    m_newFile->setObjectName(QStringLiteral("sweepNewFile"));
    m_resume =
        new QRadioButton(tr("Resume the sweep in this file (its own grid, source and the cells it holds)"), page);
    m_resume->setObjectName(QStringLiteral("sweepResume"));
    auto *fileGroup = new QButtonGroup(page);
    fileGroup->addButton(m_newFile);
    fileGroup->addButton(m_resume);
    m_newFile->setChecked(true);
    m_setupProblem = wizardLabel(QStringLiteral("sweepSetupProblem"), page, true);
    m_setupProblem->setStyleSheet(QStringLiteral("color: #b00020"));

    auto *axes = new QGridLayout;
    axes->addWidget(new QLabel(tr("from"), page), 0, 1);
    axes->addWidget(new QLabel(tr("to"), page), 0, 2);
    axes->addWidget(new QLabel(tr("step"), page), 0, 3);
    int row = 1;
    for (auto [name, lo, hi, step] : {std::tuple{tr("Pan (azimuth)"), m_panMin, m_panMax, m_panStep},
                                      std::tuple{tr("Tilt (elevation)"), m_tiltMin, m_tiltMax, m_tiltStep},
                                      std::tuple{tr("Range"), m_rangeMin, m_rangeMax, m_rangeStep}}) {
        axes->addWidget(new QLabel(name, page), row, 0);
        axes->addWidget(lo, row, 1);
        axes->addWidget(hi, row, 2);
        axes->addWidget(step, row, 3);
        ++row;
    }
    auto *form = new QFormLayout;
    form->addRow(tr("Board on the rig"), m_board);
    form->addRow(tr("Source (the neighbour it hears)"), m_source);
    auto *gridForm = new QFormLayout;
    gridForm->addRow(tr("Grid"), m_preset);
    auto *readingsForm = new QFormLayout;
    readingsForm->addRow(tr("Readings per cell"), m_readings);
    readingsForm->addRow(QString(), m_cells);
    auto *fileRow = new QHBoxLayout;
    fileRow->addWidget(m_file, 1);
    fileRow->addWidget(m_browse);

    auto *layout = new QVBoxLayout(page);
    layout->addLayout(form);
    layout->addWidget(new QLabel(tr("How the rig is set"), page));
    layout->addWidget(m_manualRig);
    layout->addWidget(m_boardMarkers);
    layout->addLayout(gridForm);
    layout->addLayout(axes);
    layout->addLayout(readingsForm);
    layout->addWidget(new QLabel(tr("Session file"), page));
    layout->addLayout(fileRow);
    layout->addWidget(m_newFile);
    layout->addWidget(m_resume);
    layout->addWidget(m_setupProblem);
    layout->addStretch();

    setGrid(SweepGrid{});
    connectSetupPage(page);
    updateSetup();
    return page;
}

void SweepWizard::connectSetupPage(QWizardPage *page)
{
    // The grid follows its preset, and the preset names the grid when the
    // boxes happen to give one; every edit checks the setup again.
    connect(m_preset, &QComboBox::currentIndexChanged, page, [this] {
        if (std::optional<SweepGrid> preset = SweepGrid::named(m_preset->currentData().toString().toStdString())) {
            preset->readingsPerCell = m_readings->value(); // the presets say nothing of readings
            setGrid(*preset);
        }
        updateSetup();
    });
    for (QDoubleSpinBox *box :
         {m_panMin, m_panMax, m_panStep, m_tiltMin, m_tiltMax, m_tiltStep, m_rangeMin, m_rangeMax, m_rangeStep}) {
        connect(box, &QDoubleSpinBox::valueChanged, page, [this] {
            syncPreset();
            updateSetup();
        });
    }
    connect(m_readings, &QSpinBox::valueChanged, page, [this] {
        syncPreset();
        updateSetup();
    });
    connect(m_file, &QLineEdit::textChanged, page, [this] { updateSetup(); });
    connect(m_board, &QComboBox::currentIndexChanged, page, [this] {
        updateSources();
        updateSetup();
    });
    connect(m_source, &QComboBox::currentIndexChanged, page, [this] { updateSetup(); });
    connect(m_resume, &QRadioButton::toggled, page, [this] { updateSetup(); });
    connect(m_browse, &QPushButton::clicked, page, [this] {
        const QString filter = tr("Session recordings (*.db);;All files (*)");
        const QString path =
            m_resume->isChecked()
                ? QFileDialog::getOpenFileName(this, tr("Resume the sweep in"), m_file->text(), filter)
                : QFileDialog::getSaveFileName(this, tr("Record the sweep to"), m_file->text(), filter);
        if (!path.isEmpty())
            m_file->setText(path);
    });
}

QWizardPage *SweepWizard::createCapturePage()
{
    auto *page = new WizardStepPage([this] {
        return m_run == Run::Running && m_progress && m_progress->completeCells() == m_progress->grid.cellCount();
    });
    page->setObjectName(QStringLiteral("sweepCapturePage"));
    page->setTitle(tr("Cell by cell"));
    page->setSubTitle(tr("Every reading is recorded as it comes; a cell is done once it holds its readings. Pause, or "
                         "close this wizard, at any time: the file keeps what was captured and Resume goes on from "
                         "there."));
    m_cellText = wizardLabel(QStringLiteral("sweepCellText"), page, true);
    QFont big = m_cellText->font();
    big.setPointSizeF(big.pointSizeF() * 1.3);
    big.setBold(true);
    m_cellText->setFont(big);
    m_instruction = wizardLabel(QStringLiteral("sweepInstruction"), page, true);
    m_cellProgress = new QProgressBar(page);
    m_cellProgress->setObjectName(QStringLiteral("sweepCellProgress"));
    m_cellProgress->setFormat(tr("%v of %m readings in this cell"));
    m_overallProgress = new QProgressBar(page);
    m_overallProgress->setObjectName(QStringLiteral("sweepOverallProgress"));
    m_overallProgress->setFormat(tr("%v of %m cells done"));
    m_timeLeft = wizardLabel(QStringLiteral("sweepTimeLeft"), page, true);
    m_cellChoice = new QSpinBox(page);
    m_cellChoice->setObjectName(QStringLiteral("sweepCellChoice"));
    m_cellChoice->setToolTip(tr("The cell to capture next: by default the first one not done yet"));
    m_capture = new QPushButton(tr("Capture"), page);
    m_capture->setObjectName(QStringLiteral("sweepCapture"));
    m_capture->setToolTip(tr("The rig is set to this cell: capture its readings"));
    m_redoPrevious = new QPushButton(tr("Redo previous cell"), page);
    m_redoPrevious->setObjectName(QStringLiteral("sweepRedoPrevious"));
    m_redoPrevious->setToolTip(tr("Capture the last cell again; its earlier readings no longer count"));
    m_pause = new QPushButton(tr("Pause"), page);
    m_pause->setObjectName(QStringLiteral("sweepPause"));
    m_reboot = new QPushButton(tr("Reboot board"), page);
    m_reboot->setObjectName(QStringLiteral("sweepRebootBoard"));
    m_reboot->setToolTip(tr("A rig that homes when its board boots (the simulated rig does) starts its sweep again "
                            "from the first cell"));
    m_sourceText = wizardLabel(QStringLiteral("sweepSourceText"), page, true);
    m_status = wizardLabel(QStringLiteral("sweepStatus"), page, true);
    connect(m_capture, &QPushButton::clicked, this, &SweepWizard::capture);
    connect(m_redoPrevious, &QPushButton::clicked, this, &SweepWizard::redoPrevious);
    connect(m_pause, &QPushButton::clicked, this, &SweepWizard::togglePause);
    connect(m_reboot, &QPushButton::clicked, this, [this] {
        if (m_run == Run::Running && m_progress && m_progress->followBoard)
            emit rebootRequested(m_progress->slot);
    });
    connect(m_cellChoice, &QSpinBox::valueChanged, this, [this] {
        m_cellChosen = true;
        showProgress();
    });

    auto *buttons = new QHBoxLayout;
    buttons->addWidget(new QLabel(tr("Cell"), page));
    buttons->addWidget(m_cellChoice);
    buttons->addWidget(m_capture);
    buttons->addWidget(m_redoPrevious);
    buttons->addStretch();
    buttons->addWidget(m_reboot);
    buttons->addWidget(m_pause);
    auto *layout = new QVBoxLayout(page);
    layout->addWidget(m_cellText);
    layout->addWidget(m_instruction);
    layout->addWidget(m_cellProgress);
    layout->addWidget(m_overallProgress);
    layout->addWidget(m_timeLeft);
    layout->addWidget(m_sourceText);
    layout->addLayout(buttons);
    layout->addWidget(m_status);
    layout->addStretch();

    page->onEnter = [this] { startSweep(); };
    page->onBack = [this] { stopSweep(); };
    return page;
}

QWizardPage *SweepWizard::createDonePage()
{
    auto *page = new WizardStepPage([] { return true; });
    page->setObjectName(QStringLiteral("sweepDonePage"));
    page->setTitle(tr("Sweep complete"));
    page->setSubTitle(tr("The file holds every reading with its cell: open its covariance map here, or compute it "
                         "again with another estimator with reloki covmap."));
    m_summary = wizardLabel(QStringLiteral("sweepSummary"), page, true);
    m_openMap = new QPushButton(tr("Show covariance map"), page);
    m_openMap->setObjectName(QStringLiteral("sweepOpenMap"));
    connect(m_openMap, &QPushButton::clicked, this, [this] { emit openMapRequested(m_path); });
    auto *layout = new QVBoxLayout(page);
    layout->addWidget(m_summary);
    auto *buttons = new QHBoxLayout;
    buttons->addWidget(m_openMap);
    buttons->addStretch();
    layout->addLayout(buttons);
    layout->addStretch();
    page->onEnter = [this] {
        stopSweep();
        if (m_progress)
            m_summary->setText(tr("%1 cells of %2 readings each of %3, recorded to %4.")
                                   .arg(QLocale().toString(qulonglong(m_progress->grid.cellCount())))
                                   .arg(m_progress->grid.readingsPerCell)
                                   .arg(sourceText(m_progress->source), m_path));
    };
    return page;
}

void SweepWizard::refresh(const StationSnapshot &snapshot)
{
    m_heard.clear();
    for (const NeighbourView &neighbour : snapshot.neighbours)
        m_heard.emplace_back(neighbour.slot, neighbour.neighbourId);
    std::sort(m_heard.begin(), m_heard.end());
    m_boardIds.clear();
    for (const BoardView &board : snapshot.boards) {
        if (board.info)
            m_boardIds[board.slot] = board.info->boardId;
    }
    const bool boards = refreshWizardBoards(*m_board, snapshot, m_boardsKey);
    const QString sources = m_sourcesKey;
    updateSources();
    if (boards || sources != m_sourcesKey)
        updateSetup();
}

void SweepWizard::updateSources()
{
    const std::optional<int> slot = selectedSlot();
    const auto board = slot ? m_boardIds.find(*slot) : m_boardIds.end();
    QString key = QString::number(slot.value_or(-1)) + QLatin1Char('/') +
                  (board != m_boardIds.end() ? QString::number(board->second) : QString());
    std::vector<std::uint16_t> ids;
    for (const auto &[heardBy, id] : m_heard) {
        if (slot && heardBy == *slot) {
            ids.push_back(id);
            key += QLatin1Char(',') + QString::number(id);
        }
    }
    if (key == m_sourcesKey)
        return;
    m_sourcesKey = key;
    const QVariant current = m_source->currentData();
    const QSignalBlocker blocker(m_source);
    m_source->clear();
    for (const std::uint16_t id : ids)
        m_source->addItem(board != m_boardIds.end()
                              ? tr("Neighbour %1, as board %2 hears it").arg(id).arg(board->second)
                              : tr("Neighbour %1").arg(id),
                          int(id));
    const int index = m_source->findData(current);
    m_source->setCurrentIndex(index >= 0 ? index : (ids.empty() ? -1 : 0));
}

void SweepWizard::selectBoard(int slot, std::optional<std::uint16_t> neighbour)
{
    selectWizardBoard(*m_board, slot);
    updateSources();
    if (neighbour) {
        if (const int index = m_source->findData(int(*neighbour)); index >= 0)
            m_source->setCurrentIndex(index);
    }
    updateSetup();
}

std::optional<int> SweepWizard::selectedSlot() const { return wizardBoardSlot(*m_board); }

std::optional<SweepSource> SweepWizard::selectedSource() const
{
    const std::optional<int> slot = selectedSlot();
    const QVariant neighbour = m_source->currentData();
    if (!slot || !neighbour.isValid())
        return std::nullopt;
    const auto board = m_boardIds.find(*slot);
    if (board == m_boardIds.end())
        return std::nullopt;
    return SweepSource{board->second, static_cast<std::uint16_t>(neighbour.toInt())};
}

SweepGrid SweepWizard::editedGrid() const
{
    SweepGrid grid;
    grid.panMinDeg = m_panMin->value();
    grid.panMaxDeg = m_panMax->value();
    grid.panStepDeg = m_panStep->value();
    grid.tiltMinDeg = m_tiltMin->value();
    grid.tiltMaxDeg = m_tiltMax->value();
    grid.tiltStepDeg = m_tiltStep->value();
    grid.rangeMinM = m_rangeMin->value();
    grid.rangeMaxM = m_rangeMax->value();
    grid.rangeStepM = m_rangeStep->value();
    grid.readingsPerCell = m_readings->value();
    return grid;
}

std::optional<SweepGrid> SweepWizard::grid() const
{
    const SweepGrid grid = editedGrid();
    if (grid.problem())
        return std::nullopt;
    return grid;
}

void SweepWizard::setGrid(const SweepGrid &grid)
{
    const std::pair<QDoubleSpinBox *, double> values[] = {
        {m_panMin, grid.panMinDeg},   {m_panMax, grid.panMaxDeg},   {m_panStep, grid.panStepDeg},
        {m_tiltMin, grid.tiltMinDeg}, {m_tiltMax, grid.tiltMaxDeg}, {m_tiltStep, grid.tiltStepDeg},
        {m_rangeMin, grid.rangeMinM}, {m_rangeMax, grid.rangeMaxM}, {m_rangeStep, grid.rangeStepM}};
    for (const auto &[box, value] : values) {
        const QSignalBlocker blocker(box);
        box->setValue(value);
    }
    {
        const QSignalBlocker blocker(m_readings);
        m_readings->setValue(grid.readingsPerCell);
    }
    syncPreset();
    updateSetup();
}

void SweepWizard::syncPreset()
{
    // A grid the presets do not hold is the user's.
    SweepGrid edited = editedGrid();
    edited.readingsPerCell = SweepGrid{}.readingsPerCell; // the presets say nothing of readings
    const QSignalBlocker blocker(m_preset);
    for (int i = 0; i < m_preset->count(); ++i) {
        const std::optional<SweepGrid> preset = SweepGrid::named(m_preset->itemData(i).toString().toStdString());
        if (!preset || edited == *preset) { // the last item, custom, names no grid
            m_preset->setCurrentIndex(i);
            return;
        }
    }
}

void SweepWizard::setFilePath(const QString &path) { m_file->setText(path); }

QString SweepWizard::setupProblem() const
{
    const std::optional<int> slot = selectedSlot();
    if (!slot)
        return tr("No board is connected.");
    if (m_file->text().trimmed().isEmpty())
        return tr("Choose the session file the sweep lives in.");
    if (m_resume->isChecked())
        return QString(); // the file's own grid and source hold
    if (!m_boardIds.contains(*slot))
        return tr("The board has not said its board id yet.");
    if (!selectedSource())
        return tr("Board %1 hears no neighbour yet: the source on the rig must be heard before the sweep starts.")
            .arg(m_boardIds.at(*slot));
    const SweepGrid edited = editedGrid();
    if (const std::optional<std::string> problem = edited.problem())
        return tr("The grid: %1.").arg(QString::fromStdString(*problem));
    return QString();
}

bool SweepWizard::setupComplete() const { return setupProblem().isEmpty(); }

void SweepWizard::updateSetup()
{
    if (!m_setupProblem)
        return;
    const bool resume = m_resume->isChecked();
    for (QWidget *widget :
         {static_cast<QWidget *>(m_preset), static_cast<QWidget *>(m_panMin), static_cast<QWidget *>(m_panMax),
          static_cast<QWidget *>(m_panStep), static_cast<QWidget *>(m_tiltMin), static_cast<QWidget *>(m_tiltMax),
          static_cast<QWidget *>(m_tiltStep), static_cast<QWidget *>(m_rangeMin), static_cast<QWidget *>(m_rangeMax),
          static_cast<QWidget *>(m_rangeStep), static_cast<QWidget *>(m_readings), static_cast<QWidget *>(m_source)})
        widget->setEnabled(!resume);
    if (resume) {
        m_cells->setText(tr("The file's own grid and readings per cell"));
    } else if (const std::optional<SweepGrid> edited = grid()) {
        const std::size_t cells = edited->cellCount();
        m_cells->setText(tr("%1 cells (%2 pans x %3 tilts x %4 ranges), %5 readings")
                             .arg(QLocale().toString(qulonglong(cells)))
                             .arg(edited->pansDeg().size())
                             .arg(edited->tiltsDeg().size())
                             .arg(edited->rangesM().size())
                             .arg(QLocale().toString(qulonglong(cells) * qulonglong(edited->readingsPerCell))));
    } else {
        m_cells->clear();
    }
    m_setupProblem->setText(setupProblem());
    if (auto *setup = dynamic_cast<WizardStepPage *>(page(SetupPage)))
        setup->changed();
}

void SweepWizard::startSweep()
{
    const std::optional<int> slot = selectedSlot();
    if (!slot)
        return;
    SweepRunOptions options;
    options.slot = *slot;
    options.followBoard = m_boardMarkers->isChecked();
    options.path = m_file->text().trimmed();
    options.resume = m_resume->isChecked();
    if (!options.resume) {
        const std::optional<SweepGrid> edited = grid();
        options.source = selectedSource();
        if (!edited || !options.source)
            return;
        options.grid = *edited;
    }
    m_path = options.path;
    m_progress.reset();
    m_lastCaptured.reset();
    m_cellChosen = false;
    m_sourceText->clear();
    m_run = Run::Starting;
    m_status->setText(options.resume ? tr("Opening %1…").arg(m_path) : tr("Creating %1…").arg(m_path));
    showProgress();
    emit startRequested(options);
}

void SweepWizard::stopSweep()
{
    if (m_run == Run::Starting || m_run == Run::Running) {
        m_run = Run::Stopped;
        emit stopRequested();
    }
    showProgress();
}

void SweepWizard::reject()
{
    stopSweep();
    QWizard::reject();
}

void SweepWizard::onProgress(const SweepProgress &progress)
{
    if (m_run != Run::Starting && m_run != Run::Running)
        return; // a late report of a sweep this wizard stopped
    if (m_run == Run::Starting)
        m_status->setText(tr("Recording to %1").arg(progress.path));
    m_run = Run::Running;
    m_progress = progress;
    if (m_progress->capturing)
        m_lastCaptured = m_progress->capturing;
    showProgress();
    if (auto *capturePage = dynamic_cast<WizardStepPage *>(page(CapturePage)))
        capturePage->changed();
}

void SweepWizard::onFailed(const QString &reason)
{
    if (m_run != Run::Starting && m_run != Run::Running)
        return;
    m_run = Run::Failed;
    m_status->setText(tr("The sweep stopped: %1").arg(reason));
    showProgress();
}

void SweepWizard::onStopped(const QString &path)
{
    if (m_run == Run::Stopped && !path.isEmpty() && m_progress &&
        m_progress->completeCells() < m_progress->grid.cellCount())
        m_status->setText(
            tr("Stopped: %1 keeps the %2 cells done; resume it to go on.").arg(path).arg(m_progress->completeCells()));
}

QString SweepWizard::statusText() const { return m_status->text(); }

QString SweepWizard::cellText(std::uint32_t cell) const
{
    const SweepCell where = m_progress->grid.cell(cell);
    return tr("Cell %1 of %2: range %3 m, pan %4 deg, tilt %5 deg")
        .arg(cell + 1)
        .arg(m_progress->grid.cellCount())
        .arg(QString::number(where.rangeM, 'f', 2), QString::number(radToDeg(where.panRad), 'f', 1),
             QString::number(radToDeg(where.tiltRad), 'f', 1));
}

QString SweepWizard::sourceText(const std::optional<SweepSource> &source) const
{
    if (!source)
        return tr("every neighbour its board hears");
    return tr("neighbour %1 as board %2 hears it").arg(source->neighbourId).arg(source->boardId);
}

std::optional<std::uint32_t> SweepWizard::cellToCapture() const
{
    if (!m_progress || m_progress->followBoard)
        return std::nullopt;
    if (m_cellChosen)
        return static_cast<std::uint32_t>(m_cellChoice->value() - 1);
    return m_progress->nextIncomplete();
}

void SweepWizard::capture()
{
    if (m_run != Run::Running)
        return;
    if (const std::optional<std::uint32_t> cell = cellToCapture()) {
        m_cellChosen = false;
        m_lastCaptured = cell;
        emit captureRequested(*cell);
    }
}

void SweepWizard::redoPrevious()
{
    if (m_run == Run::Running && m_lastCaptured && m_progress && !m_progress->followBoard) {
        m_cellChosen = false;
        emit captureRequested(*m_lastCaptured);
    }
}

void SweepWizard::togglePause()
{
    if (m_run != Run::Running || !m_progress)
        return;
    if (m_progress->paused)
        capture();
    else
        emit pauseRequested();
}

void SweepWizard::showProgress()
{
    const bool running = m_run == Run::Running && m_progress;
    m_capture->setEnabled(false);
    m_redoPrevious->setEnabled(false);
    m_pause->setEnabled(false);
    m_reboot->setEnabled(false);
    m_cellChoice->setEnabled(false);
    if (!running) {
        if (m_run == Run::Starting) {
            m_cellText->setText(tr("Starting…"));
            m_instruction->clear();
        }
        return;
    }
    const SweepProgress &progress = *m_progress;
    m_sourceText->setText(
        progress.source
            ? tr("Counting and timing the readings of %1 only: other neighbours' RPPs are recorded, but are no "
                 "cell's readings.")
                  .arg(sourceText(progress.source))
            : tr("Counting the readings of every neighbour its board hears: this file's sweep was started before "
                 "the station recorded a sweep's source."));
    const std::size_t cells = progress.grid.cellCount();
    const int perCell = progress.grid.readingsPerCell;
    const std::size_t done = progress.completeCells();
    m_overallProgress->setRange(0, static_cast<int>(cells));
    m_overallProgress->setValue(static_cast<int>(done));
    {
        const QSignalBlocker blocker(m_cellChoice);
        m_cellChoice->setRange(1, static_cast<int>(cells));
        if (!m_cellChosen) {
            if (const std::optional<std::uint32_t> next = progress.nextIncomplete())
                m_cellChoice->setValue(static_cast<int>(*next) + 1);
        }
    }
    m_cellProgress->setRange(0, perCell);
    const bool manual = !progress.followBoard;
    if (progress.capturing) {
        m_cellText->setText(cellText(*progress.capturing));
        m_cellProgress->setValue(
            static_cast<int>(std::min<std::size_t>(progress.readingsOf(*progress.capturing), perCell)));
        m_instruction->setText(manual ? tr("Capturing: keep the rig still.")
                                      : tr("Capturing the board's cell; it moves on by itself."));
    } else if (done == cells) {
        m_cellText->setText(tr("Every cell is done."));
        m_cellProgress->setValue(perCell);
        m_instruction->setText(tr("Press Next to close the file."));
    } else if (progress.paused) {
        m_cellText->setText(tr("Paused"));
        m_cellProgress->setValue(0);
        m_instruction->setText(tr("Resume, or capture any cell."));
    } else if (manual) {
        const std::optional<std::uint32_t> next = cellToCapture();
        m_cellText->setText(next ? tr("Next: %1").arg(cellText(*next)) : QString());
        m_cellProgress->setValue(next ? static_cast<int>(std::min<std::size_t>(progress.readingsOf(*next), perCell))
                                      : 0);
        m_instruction->setText(next && progress.isComplete(*next)
                                   ? tr("This cell is done already: Capture redoes it (its earlier readings no longer "
                                        "count).")
                                   : tr("Set the rig to this cell, then press Capture."));
    } else {
        m_cellText->setText(tr("Waiting for the board's next cell marker"));
        m_cellProgress->setValue(0);
        m_instruction->setText(tr("The board sets the rig and announces each cell. A rig that has finished (or "
                                  "the simulated one, which swept from power-on) starts again from its first cell "
                                  "when its board reboots: Reboot board."));
    }
    m_capture->setText(manual && cellToCapture() && progress.isComplete(*cellToCapture()) ? tr("Redo") : tr("Capture"));
    m_capture->setEnabled(manual && cellToCapture().has_value() && !progress.capturing);
    m_cellChoice->setEnabled(manual && !progress.capturing);
    m_redoPrevious->setEnabled(manual && m_lastCaptured.has_value() && !progress.capturing);
    m_pause->setEnabled(manual && (progress.capturing.has_value() || progress.paused));
    m_pause->setToolTip(manual ? QString()
                               : tr("The board moves the rig itself: close this wizard to stop, Resume goes on later"));
    m_pause->setText(progress.paused ? tr("Resume") : tr("Pause"));
    m_reboot->setVisible(!manual);
    m_reboot->setEnabled(!manual);

    const std::size_t left = progress.readingsLeft();
    if (left == 0) {
        m_timeLeft->setText(tr("Nothing left to capture."));
    } else if (progress.readingsPerSecond > 0.0) {
        const QString capture = durationText(static_cast<double>(left) / progress.readingsPerSecond);
        const std::size_t cellsLeft = cells - done;
        m_timeLeft->setText(manual ? tr("About %1 of capture left at %2 readings/s, plus setting the rig for %3 cells.")
                                         .arg(capture, QString::number(progress.readingsPerSecond, 'f', 1))
                                         .arg(QLocale().toString(qulonglong(cellsLeft)))
                                   : tr("About %1 left at %2 readings/s.")
                                         .arg(capture, QString::number(progress.readingsPerSecond, 'f', 1)));
    } else {
        m_timeLeft->setText(tr("%1 readings left; the time left follows the first readings.")
                                .arg(QLocale().toString(qulonglong(left))));
    }
}

} // namespace reloki
