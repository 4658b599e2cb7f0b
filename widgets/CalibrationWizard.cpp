#include "CalibrationWizard.h"

#include "WizardParts.h"

#include "Angles.h"
#include "ConfigDocument.h"
#include "Direction.h"
#include "ParameterService.h"
#include "ParameterWrites.h"

#include <QButtonGroup>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QListWidget>
#include <QProgressBar>
#include <QPushButton>
#include <QRadioButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <functional>

namespace reloki {

namespace {

using StepPage = WizardStepPage;

QString degreesText(double radians) { return QString::number(radToDeg(radians), 'f', 2); }

QString errorText(const BearingErrorSummary &summary)
{
    return CalibrationWizard::tr("median %1 deg, p90 %2 deg (%3 readings, %4 without a bearing)")
        .arg(QString::number(summary.medianDeg, 'f', 2), QString::number(summary.p90Deg, 'f', 2))
        .arg(summary.readings)
        .arg(summary.withoutBearing);
}

QString centimetresText(double metres) { return QString::number(metres * 100.0, 'f', 2); }

/// "25.17 deg", "-3.01 cm": as the configuration editor shows it.
QString valueText(const std::string &name, const ParameterValue &value)
{
    if (const ParameterSpec *spec = ParameterSchema::board().find(name))
        return parameterDisplayText(*spec, value);
    return QString();
}

QTableWidgetItem *readOnlyItem(const QString &text)
{
    auto *item = new QTableWidgetItem(text);
    item->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable);
    item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
    return item;
}

} // namespace

CalibrationWizard::CalibrationWizard(QWidget *parent) : QWizard(parent)
{
    setObjectName(QStringLiteral("calibrationWizard"));
    setWindowTitle(tr("Calibrate a board"));
    setWizardStyle(QWizard::ClassicStyle);
    setOption(QWizard::NoBackButtonOnLastPage, false);
    setPage(SetupPage, createSetupPage());
    setPage(CapturePage, createCapturePage());
    setPage(ResultsPage, createResultsPage());
    setStartId(SetupPage);
    resize(780, 640);
}

QWizardPage *CalibrationWizard::createSetupPage()
{
    auto *page = new StepPage([this] { return setupComplete(); });
    page->setObjectName(QStringLiteral("calibrationSetupPage"));
    page->setTitle(tr("Board, neighbour and known direction"));
    page->setSubTitle(tr("Readings at known directions give the six per-pair biases; a known distance gives the range "
                         "offset. The first readings are discarded as a warm-up."));

    m_board = new QComboBox(page);
    m_board->setObjectName(QStringLiteral("calibrationBoard"));
    m_neighbour = new QComboBox(page);
    m_neighbour->setObjectName(QStringLiteral("calibrationNeighbour"));
    m_neighbour->setToolTip(tr("The neighbour at the known pose; with several heard, choose it"));
    m_fromSweep = new QRadioButton(tr("The board's sweep cell markers (a pan/tilt rig)"), page);
    m_fromSweep->setObjectName(QStringLiteral("calibrationFromSweep"));
    m_fixedPose = new QRadioButton(tr("A fixed pose:"), page);
    m_fixedPose->setObjectName(QStringLiteral("calibrationFixedPose"));
    auto *group = new QButtonGroup(page);
    group->addButton(m_fromSweep);
    group->addButton(m_fixedPose);
    m_fromSweep->setChecked(true);

    const auto angleBox = [page](const QString &name, double limit) {
        auto *box = new QDoubleSpinBox(page);
        box->setObjectName(name);
        box->setRange(-limit, limit);
        box->setDecimals(1);
        box->setSuffix(tr(" deg"));
        return box;
    };
    m_azimuth = angleBox(QStringLiteral("calibrationAzimuth"), 180.0);
    m_elevation = angleBox(QStringLiteral("calibrationElevation"), 90.0);
    m_useDistance = new QCheckBox(tr("Distance"), page);
    m_useDistance->setObjectName(QStringLiteral("calibrationUseDistance"));
    m_distance = new QDoubleSpinBox(page);
    m_distance->setObjectName(QStringLiteral("calibrationDistance"));
    m_distance->setRange(0.1, 1000.0);
    m_distance->setDecimals(3);
    m_distance->setValue(2.0);
    m_distance->setSuffix(tr(" m"));
    m_poseConfirmed =
        new QCheckBox(tr("The neighbour is at this azimuth and elevation in the board's frame (x forward, "
                         "y left, z up), and stays there"),
                      page);
    m_poseConfirmed->setObjectName(QStringLiteral("calibrationPoseConfirmed"));

    m_readings = new QSpinBox(page);
    m_readings->setObjectName(QStringLiteral("calibrationReadings"));
    m_readings->setRange(1, 1000000);
    m_readings->setValue(kDefaultReadings);
    m_warmUp = new QSpinBox(page);
    m_warmUp->setObjectName(QStringLiteral("calibrationWarmUp"));
    m_warmUp->setRange(0, 100000);
    m_warmUp->setValue(kDefaultWarmUp);

    auto *pose = new QHBoxLayout;
    pose->addWidget(new QLabel(tr("az"), page));
    pose->addWidget(m_azimuth);
    pose->addWidget(new QLabel(tr("el"), page));
    pose->addWidget(m_elevation);
    pose->addWidget(m_useDistance);
    pose->addWidget(m_distance);
    pose->addStretch();

    auto *form = new QFormLayout;
    form->addRow(tr("Board"), m_board);
    form->addRow(tr("Neighbour"), m_neighbour);
    auto *layout = new QVBoxLayout(page);
    layout->addLayout(form);
    layout->addWidget(new QLabel(tr("Known direction"), page));
    layout->addWidget(m_fromSweep);
    layout->addWidget(m_fixedPose);
    layout->addLayout(pose);
    layout->addWidget(m_poseConfirmed);
    auto *counts = new QFormLayout;
    counts->addRow(tr("Readings"), m_readings);
    counts->addRow(tr("Warm-up (discarded)"), m_warmUp);
    layout->addLayout(counts);
    layout->addStretch();

    const auto updatePose = [this, page] {
        const bool fixed = m_fixedPose->isChecked();
        for (QWidget *widget : {static_cast<QWidget *>(m_azimuth), static_cast<QWidget *>(m_elevation),
                                static_cast<QWidget *>(m_useDistance), static_cast<QWidget *>(m_poseConfirmed)})
            widget->setEnabled(fixed);
        m_distance->setEnabled(fixed && m_useDistance->isChecked());
        page->changed();
    };
    connect(m_fixedPose, &QRadioButton::toggled, page, updatePose);
    connect(m_useDistance, &QCheckBox::toggled, page, updatePose);
    connect(m_poseConfirmed, &QCheckBox::toggled, page, &StepPage::changed);
    // A pose changed after it was confirmed is not the pose confirmed.
    for (QDoubleSpinBox *box : {m_azimuth, m_elevation, m_distance})
        connect(box, &QDoubleSpinBox::valueChanged, m_poseConfirmed, [this] { m_poseConfirmed->setChecked(false); });
    connect(m_board, &QComboBox::currentIndexChanged, page, [this, page] {
        updateNeighbours();
        page->changed();
    });
    updatePose();
    return page;
}

QWizardPage *CalibrationWizard::createCapturePage()
{
    auto *page = new StepPage([this] { return m_capture == Capture::Complete; });
    page->setObjectName(QStringLiteral("calibrationCapturePage"));
    page->setTitle(tr("Capture"));
    page->setSubTitle(tr("Keep the neighbour at the known pose (or let the sweep run) until the readings are in."));
    page->setCommitPage(false);
    m_progress = new QProgressBar(page);
    m_progress->setObjectName(QStringLiteral("calibrationProgress"));
    m_progress->setFormat(tr("%v of %m readings"));
    m_counts = wizardLabel(QStringLiteral("calibrationCounts"), page, true);
    m_timeLeft = wizardLabel(QStringLiteral("calibrationTimeLeft"), page);
    m_captureStatus = wizardLabel(QStringLiteral("calibrationCaptureStatus"), page, true);
    m_cancelCapture = new QPushButton(tr("Cancel capture"), page);
    m_cancelCapture->setObjectName(QStringLiteral("calibrationCancelCapture"));
    connect(m_cancelCapture, &QPushButton::clicked, this, &CalibrationWizard::cancelCapture);

    auto *layout = new QVBoxLayout(page);
    layout->addWidget(m_progress);
    layout->addWidget(m_timeLeft);
    layout->addWidget(m_counts);
    layout->addWidget(m_captureStatus);
    auto *buttons = new QHBoxLayout;
    buttons->addWidget(m_cancelCapture);
    buttons->addStretch();
    layout->addLayout(buttons);
    layout->addStretch();

    page->onEnter = [this] { startCapture(); };
    page->onBack = [this] { cancelCapture(); };
    return page;
}

QWizardPage *CalibrationWizard::createResultsPage()
{
    auto *page = new StepPage([] { return true; });
    page->setObjectName(QStringLiteral("calibrationResultsPage"));
    page->setTitle(tr("Results"));
    page->setSubTitle(tr("The biases that minimise the wrapped phase error (circular mean), and the bearing error "
                         "before and after them on the same readings. Nothing is written until you write it."));
    m_biasTable = new QTableWidget(int(kPairCount), BiasColumnCount, page);
    m_biasTable->setObjectName(QStringLiteral("calibrationBiasTable"));
    m_biasTable->setHorizontalHeaderLabels(
        {tr("Pair"), tr("Bias now (deg)"), tr("Calibrated (deg)"), tr("Change (deg)")});
    m_biasTable->verticalHeader()->hide();
    m_biasTable->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
    m_biasTable->setEditTriggers(QAbstractItemView::NoEditTriggers);
    // Six rows and the header, no empty space below them.
    m_biasTable->setFixedHeight(m_biasTable->verticalHeader()->defaultSectionSize() * int(kPairCount) +
                                m_biasTable->horizontalHeader()->sizeHint().height() + 2 * m_biasTable->frameWidth());
    m_errorBefore = wizardLabel(QStringLiteral("calibrationErrorBefore"), page);
    m_errorAfter = wizardLabel(QStringLiteral("calibrationErrorAfter"), page);
    m_range = wizardLabel(QStringLiteral("calibrationRange"), page, true);
    m_write = new QPushButton(tr("Write biases"), page);
    m_write->setObjectName(QStringLiteral("calibrationWrite"));
    m_write->setToolTip(tr("Write each value to the board and verify it by read-back"));
    m_writeOutcomes = new QListWidget(page);
    m_writeOutcomes->setObjectName(QStringLiteral("calibrationWriteOutcomes"));
    m_writeOutcomes->setMaximumHeight(m_writeOutcomes->fontMetrics().height() * 8);
    m_writeStatus = wizardLabel(QStringLiteral("calibrationWriteStatus"), page, true);
    m_save = new QPushButton(tr("Save to flash"), page);
    m_save->setObjectName(QStringLiteral("calibrationSave"));
    m_save->setToolTip(tr("Keep the written values across a power cycle"));
    m_saveStatus = wizardLabel(QStringLiteral("calibrationSaveStatus"), page);
    connect(m_write, &QPushButton::clicked, this, &CalibrationWizard::writeBiases);
    connect(m_save, &QPushButton::clicked, this, [this] {
        if (m_captureSlot < 0 || !allWritesVerified())
            return;
        m_saving = true;
        m_save->setEnabled(false);
        m_saveStatus->setText(tr("saving…"));
        emit saveRequested(m_captureSlot);
    });

    auto *errors = new QFormLayout;
    errors->addRow(tr("Bearing error before"), m_errorBefore);
    errors->addRow(tr("Bearing error after"), m_errorAfter);
    errors->addRow(tr("Range offset"), m_range);
    auto *buttons = new QHBoxLayout;
    buttons->addWidget(m_write);
    buttons->addWidget(m_save);
    buttons->addWidget(m_saveStatus, 1);
    auto *layout = new QVBoxLayout(page);
    layout->addWidget(m_biasTable);
    layout->addLayout(errors);
    layout->addLayout(buttons);
    layout->addWidget(m_writeStatus);
    layout->addWidget(m_writeOutcomes);
    page->onEnter = [this] { showResult(); };
    return page;
}

void CalibrationWizard::refresh(const StationSnapshot &snapshot)
{
    m_heard.clear();
    for (const NeighbourView &neighbour : snapshot.neighbours)
        m_heard.emplace_back(neighbour.slot, neighbour.neighbourId);
    refreshWizardBoards(*m_board, snapshot, m_boardsKey);
    updateNeighbours();
    if (auto *page = dynamic_cast<StepPage *>(this->page(SetupPage)))
        page->changed();
}

void CalibrationWizard::updateNeighbours()
{
    const std::optional<int> slot = selectedSlot();
    QString key = QString::number(slot.value_or(-1));
    std::vector<std::uint16_t> ids;
    for (const auto &[heardBy, id] : m_heard) {
        if (slot && heardBy == *slot) {
            ids.push_back(id);
            key += QLatin1Char(',') + QString::number(id);
        }
    }
    if (key == m_neighboursKey)
        return;
    m_neighboursKey = key;
    const QVariant current = m_neighbour->currentData();
    const QSignalBlocker blocker(m_neighbour);
    m_neighbour->clear();
    m_neighbour->addItem(tr("The first heard"), -1);
    for (std::uint16_t id : ids)
        m_neighbour->addItem(tr("Neighbour %1").arg(id), int(id));
    const int index = m_neighbour->findData(current);
    m_neighbour->setCurrentIndex(index >= 0 ? index : 0);
}

void CalibrationWizard::selectBoard(int slot, std::optional<std::uint16_t> neighbour)
{
    selectWizardBoard(*m_board, slot);
    updateNeighbours();
    if (neighbour) {
        if (m_neighbour->findData(int(*neighbour)) < 0)
            m_neighbour->addItem(tr("Neighbour %1").arg(*neighbour), int(*neighbour));
        m_neighbour->setCurrentIndex(m_neighbour->findData(int(*neighbour)));
    } else {
        m_neighbour->setCurrentIndex(0);
    }
}

std::optional<int> CalibrationWizard::selectedSlot() const { return wizardBoardSlot(*m_board); }

bool CalibrationWizard::setupComplete() const
{
    return selectedSlot().has_value() && (m_fromSweep->isChecked() || m_poseConfirmed->isChecked());
}

CalibrationCollectorOptions CalibrationWizard::collectorOptions() const
{
    CalibrationCollectorOptions options;
    options.readings = std::size_t(m_readings->value());
    options.warmUp = std::size_t(m_warmUp->value());
    if (const int neighbour = m_neighbour->currentData().toInt(); neighbour > 0)
        options.neighbour = std::uint16_t(neighbour);
    if (m_fixedPose->isChecked()) {
        CalibrationPose pose;
        pose.direction = directionFromAzEl(degToRad(m_azimuth->value()), degToRad(m_elevation->value()));
        if (m_useDistance->isChecked())
            pose.distanceM = m_distance->value();
        options.fixedPose = pose;
    }
    return options;
}

void CalibrationWizard::startCapture()
{
    const std::optional<int> slot = selectedSlot();
    if (!slot)
        return;
    m_captureSlot = *slot;
    m_capture = Capture::Running;
    m_result.reset();
    m_writes.clear();
    m_outcomeByName.clear();
    m_saving = false;
    const CalibrationCollectorOptions options = collectorOptions();
    m_progress->setRange(0, int(options.readings));
    m_progress->setValue(0);
    m_counts->setText(tr("reading the board's parameters…"));
    m_timeLeft->setText(tr("time left: estimating…"));
    setCaptureStatus(QString());
    m_cancelCapture->setEnabled(true);
    m_captureClock.start();
    completeChanged();
    emit startRequested(*slot, options);
}

void CalibrationWizard::cancelCapture()
{
    if (m_capture != Capture::Running)
        return;
    m_capture = Capture::Cancelled;
    m_cancelCapture->setEnabled(false);
    m_timeLeft->clear();
    setCaptureStatus(tr("Cancelled: nothing was written. Back starts over."));
    emit cancelRequested();
    completeChanged();
}

void CalibrationWizard::reject()
{
    cancelCapture();
    QWizard::reject();
}

void CalibrationWizard::onProgress(const CalibrationProgress &progress)
{
    if (m_capture != Capture::Running || progress.slot != m_captureSlot)
        return;
    using Outcome = CalibrationCollector::Outcome;
    m_progress->setValue(int(progress.kept));
    QString counts = tr("%1 kept, %2 of %3 warm-up discarded, %4 without a measurement, %5 from other neighbours")
                         .arg(progress.kept)
                         .arg(progress.count(Outcome::WarmUp))
                         .arg(progress.warmUpTarget)
                         .arg(progress.count(Outcome::NoMeasurement))
                         .arg(progress.count(Outcome::OtherNeighbour));
    if (m_fromSweep->isChecked())
        counts += tr(", %1 before the first cell marker; %2 cells so far")
                      .arg(progress.count(Outcome::NoPose))
                      .arg(progress.cellsSeen);
    if (progress.neighbour)
        counts += tr("; from neighbour %1").arg(*progress.neighbour);
    m_counts->setText(counts);
    // The rate so far, warm-up included: both take the same readings.
    const std::size_t done = progress.kept + progress.count(Outcome::WarmUp);
    const std::size_t total = progress.readings + progress.warmUpTarget;
    const double elapsedS = double(m_captureClock.elapsed()) / 1000.0;
    if (done > 0 && elapsedS > 0.0) {
        const double leftS = double(total - std::min(done, total)) * elapsedS / double(done);
        m_timeLeft->setText(tr("time left: about %1 s").arg(std::ceil(leftS)));
    } else if (m_fromSweep->isChecked() && progress.cellsSeen == 0 && elapsedS > 5.0) {
        m_timeLeft->setText(tr("time left: unknown: no sweep cell marker yet (is the board sweeping? else give a "
                               "fixed pose)"));
    } else {
        m_timeLeft->setText(tr("time left: waiting for the first reading"));
    }
}

void CalibrationWizard::onFinished(int slot, const CalibrationResult &result)
{
    if (m_capture != Capture::Running || slot != m_captureSlot)
        return;
    m_capture = Capture::Complete;
    m_result = result;
    m_progress->setValue(m_progress->maximum());
    m_timeLeft->setText(tr("done in %1 s").arg(double(m_captureClock.elapsed()) / 1000.0, 0, 'f', 1));
    m_cancelCapture->setEnabled(false);
    setCaptureStatus(tr("%1 readings from neighbour %2 (%3 warm-up discarded). Next shows the results.")
                         .arg(result.readings)
                         .arg(result.neighbour)
                         .arg(result.warmUpDiscarded));
    completeChanged();
}

void CalibrationWizard::onFailed(int slot, const QString &reason)
{
    if (m_capture != Capture::Running || slot != m_captureSlot)
        return;
    m_capture = Capture::Failed;
    m_cancelCapture->setEnabled(false);
    m_timeLeft->clear();
    setCaptureStatus(tr("Calibration stopped: %1").arg(reason));
    completeChanged();
}

void CalibrationWizard::setCaptureStatus(const QString &text) { m_captureStatus->setText(text); }

QString CalibrationWizard::captureStatusText() const { return m_captureStatus->text(); }

void CalibrationWizard::completeChanged()
{
    if (auto *page = dynamic_cast<StepPage *>(this->page(CapturePage)))
        page->changed();
}

void CalibrationWizard::showResult()
{
    m_writeOutcomes->clear();
    m_writeStatus->clear();
    m_saveStatus->clear();
    m_writes.clear();
    m_outcomeByName.clear();
    m_save->setEnabled(false);
    if (!m_result) {
        m_write->setEnabled(false);
        return;
    }
    const CalibrationResult &result = *m_result;
    if (result.biases) {
        for (std::size_t pair = 0; pair < kPairCount; ++pair) {
            const double now = result.biases->nowRad[pair];
            const double found = result.biases->calibratedRad[pair];
            auto *label = readOnlyItem(QString::fromStdString(pairLabel(pair)));
            label->setTextAlignment(Qt::AlignCenter);
            m_biasTable->setItem(int(pair), PairColumn, label);
            m_biasTable->setItem(int(pair), NowColumn, readOnlyItem(degreesText(now)));
            m_biasTable->setItem(int(pair), CalibratedColumn, readOnlyItem(degreesText(found)));
            m_biasTable->setItem(int(pair), ChangeColumn, readOnlyItem(degreesText(wrapAngle(found - now))));
        }
        m_errorBefore->setText(errorText(result.biases->before) + tr(", biases now"));
        m_errorAfter->setText(errorText(result.biases->after) + tr(", calibrated"));
    } else {
        m_biasTable->clearContents();
        m_errorBefore->setText(tr("no direction was given: biases not calibrated"));
        m_errorAfter->clear();
    }
    if (result.range) {
        m_range->setText(
            tr("now %1 cm, calibrated %2 cm; median range error %3 cm -> %4 cm, p90 |error| %5 cm -> %6 cm")
                .arg(centimetresText(result.rangeOffsetNowM), centimetresText(result.range->offsetM),
                     centimetresText(result.range->medianErrorBeforeM),
                     centimetresText(result.range->medianErrorAfterM),
                     centimetresText(result.range->p90AbsErrorBeforeM),
                     centimetresText(result.range->p90AbsErrorAfterM)));
    } else {
        m_range->setText(tr("no distance was given: not calibrated"));
    }
    m_write->setText(result.range ? tr("Write biases and range offset") : tr("Write biases"));
    m_write->setEnabled(true);
}

void CalibrationWizard::writeBiases()
{
    if (!m_result || m_captureSlot < 0)
        return;
    const std::vector<std::pair<std::string, ParameterValue>> writes = calibrationWrites(*m_result);
    if (const Result<std::vector<ParameterWrite>> checked = checkedParameterWrites(writes); !checked) {
        m_writeStatus->setText(tr("Not written: %1").arg(QString::fromStdString(checked.error())));
        return;
    }
    m_writes = writes;
    m_outcomeByName.clear();
    m_writeOutcomes->clear();
    m_write->setEnabled(false);
    m_save->setEnabled(false);
    m_saveStatus->clear();
    for (const auto &[name, value] : m_writes) {
        auto *item =
            new QListWidgetItem(tr("%1 = %2: writing…").arg(QString::fromStdString(name), valueText(name, value)));
        item->setData(Qt::UserRole, QString::fromStdString(name));
        m_writeOutcomes->addItem(item);
        emit writeRequested(m_captureSlot, name, value);
    }
    updateWriteStatus();
}

void CalibrationWizard::onParameterWritten(int slot, const QString &name, bool ok, const QString &reason,
                                           const std::optional<ParameterValue> &boardValue)
{
    if (slot != m_captureSlot)
        return;
    const std::string key = name.toStdString();
    const auto write = std::find_if(m_writes.begin(), m_writes.end(), [&key](const auto &w) { return w.first == key; });
    if (write == m_writes.end() || m_outcomeByName.contains(key))
        return; // not ours, or an echo after the outcome
    m_outcomeByName[key] = ok;
    for (int row = 0; row < m_writeOutcomes->count(); ++row) {
        QListWidgetItem *item = m_writeOutcomes->item(row);
        if (item->data(Qt::UserRole).toString() != name)
            continue;
        if (ok) {
            item->setText(tr("%1 = %2: verified").arg(name, valueText(key, write->second)));
        } else {
            QString text = tr("%1 = %2: FAILED: %3").arg(name, valueText(key, write->second), reason);
            if (boardValue)
                text += tr(" (the board holds %1)").arg(valueText(key, *boardValue));
            item->setText(text);
            item->setForeground(Qt::red);
        }
    }
    updateWriteStatus();
}

void CalibrationWizard::observe(ParameterService &parameters)
{
    connect(this, &CalibrationWizard::writeRequested, this,
            [this, &parameters](int slot, const std::string &name, const ParameterValue &value) {
                parameters.board(slot).write(name, value, this, [this, slot](const ParameterReply &reply) {
                    onParameterWritten(slot, QString::fromStdString(reply.name), reply.ok, reply.reason,
                                       reply.boardValue);
                });
            });
    connect(this, &CalibrationWizard::saveRequested, this, [this, &parameters](int slot) {
        parameters.board(slot).save(this, [this, slot](const ParameterReply &reply) {
            onCommandFinished(slot, reply.command, reply.ok, reply.reason);
        });
    });
}

void CalibrationWizard::onCommandFinished(int slot, const QString &request, bool ok, const QString &reason)
{
    if (!m_saving || slot != m_captureSlot || request != QLatin1String("param_save"))
        return;
    m_saving = false;
    m_saveStatus->setText(ok ? tr("saved to flash") : tr("not saved: %1").arg(reason));
    m_save->setEnabled(!ok);
}

std::optional<bool> CalibrationWizard::writeOutcome(const std::string &name) const
{
    const auto found = m_outcomeByName.find(name);
    if (found == m_outcomeByName.end())
        return std::nullopt;
    return found->second;
}

bool CalibrationWizard::writesFinished() const
{
    return !m_writes.empty() && m_outcomeByName.size() == m_writes.size();
}

bool CalibrationWizard::allWritesVerified() const
{
    if (!writesFinished())
        return false;
    for (const auto &[name, ok] : m_outcomeByName) {
        if (!ok)
            return false;
    }
    return true;
}

void CalibrationWizard::updateWriteStatus()
{
    QStringList failed;
    for (const auto &[name, ok] : m_outcomeByName) {
        if (!ok)
            failed.append(QString::fromStdString(name));
    }
    const std::size_t verified = m_outcomeByName.size() - std::size_t(failed.size());
    QString text = tr("verified %1 of %2").arg(verified).arg(m_writes.size());
    if (!failed.isEmpty())
        text += tr("; failed: %1").arg(failed.join(QStringLiteral(", ")));
    if (!writesFinished())
        text += tr("; writing…");
    m_writeStatus->setText(text);
    m_save->setEnabled(allWritesVerified());
    // A failed write may be tried again.
    m_write->setEnabled(writesFinished() && !failed.isEmpty());
}

QString CalibrationWizard::writeStatusText() const { return m_writeStatus->text(); }

QString CalibrationWizard::saveStatusText() const { return m_saveStatus->text(); }

} // namespace reloki
