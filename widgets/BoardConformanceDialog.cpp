#include "BoardConformanceDialog.h"

#include "ConformanceService.h"
#include "WizardParts.h"

#include <QCheckBox>
#include <QColor>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QStringList>
#include <QTableWidget>
#include <QVBoxLayout>

#include <algorithm>
#include <span>

namespace reloki {

namespace {

const QString kPass = QStringLiteral("pass");
const QString kFail = QStringLiteral("fail");

} // namespace

BoardConformanceDialog::BoardConformanceDialog(ConformanceService &service, QWidget *parent)
    : QDialog(parent), m_service(service)
{
    setObjectName(QStringLiteral("boardConformanceDialog"));
    setWindowTitle(tr("Board conformance - ReLoki Station"));
    setModal(false);

    m_board = new QComboBox(this);
    m_board->setObjectName(QStringLiteral("conformanceBoard"));
    m_board->setToolTip(tr("The board to check: one the station is connected to"));
    m_listen = new QSpinBox(this);
    m_listen->setObjectName(QStringLiteral("conformanceListen"));
    m_listen->setRange(2, 600);
    m_listen->setValue(10);
    m_listen->setSuffix(tr(" s"));
    m_listen->setToolTip(tr("How long the board's stream is watched (framing, CRC, sequence, time, rates) "
                            "before the requests, as reloki conform --duration"));
    m_allowWrites = new QCheckBox(tr("Allow writes (parameters restored afterwards)"), this);
    m_allowWrites->setObjectName(QStringLiteral("conformanceAllowWrites"));
    m_allowWrites->setChecked(false);
    m_allowWrites->setToolTip(tr("Also set a parameter (in range, out of range, wrong type, read-only), save, "
                                 "reset and reboot the board; every parameter and the flash are put back "
                                 "at the end. Off: the check only reads."));
    auto *form = new QFormLayout;
    form->addRow(tr("Board:"), m_board);
    form->addRow(tr("Listen first:"), m_listen);
    form->addRow(QString(), m_allowWrites);

    m_run = new QPushButton(tr("&Run"), this);
    m_run->setObjectName(QStringLiteral("conformanceRun"));
    m_run->setDefault(true);
    m_stop = new QPushButton(tr("&Stop"), this);
    m_stop->setObjectName(QStringLiteral("conformanceStop"));
    m_stop->setToolTip(tr("Ends the check at once; what it wrote is put back first"));
    auto *buttons = new QHBoxLayout;
    buttons->addWidget(m_run);
    buttons->addWidget(m_stop);
    buttons->addStretch(1);

    m_progress = new QProgressBar(this);
    m_progress->setObjectName(QStringLiteral("conformanceProgress"));
    m_progress->setRange(0, 1);
    m_progress->setValue(0);
    m_stage = wizardLabel(QStringLiteral("conformanceStage"), this, true);

    const std::span<const std::string_view> ids = ConformanceSuite::requirementIds();
    m_report = new QTableWidget(static_cast<int>(ids.size()), ColumnCount, this);
    m_report->setObjectName(QStringLiteral("conformanceReport"));
    m_report->setHorizontalHeaderLabels({tr("Requirement"), tr("Result"), tr("What was seen")});
    m_report->verticalHeader()->hide();
    m_report->setEditTriggers(QAbstractItemView::NoEditTriggers);
    m_report->setSelectionBehavior(QAbstractItemView::SelectRows);
    m_report->setWordWrap(true);
    m_report->horizontalHeader()->setSectionResizeMode(RequirementColumn, QHeaderView::ResizeToContents);
    m_report->horizontalHeader()->setSectionResizeMode(ResultColumn, QHeaderView::ResizeToContents);
    m_report->horizontalHeader()->setStretchLastSection(true);
    for (std::size_t row = 0; row < ids.size(); ++row) {
        m_report->setItem(
            static_cast<int>(row), RequirementColumn,
            new QTableWidgetItem(QString::fromUtf8(ids[row].data(), static_cast<qsizetype>(ids[row].size()))));
        setRow(static_cast<int>(row), QString(), tr("see docs/protocol.md"));
    }
    m_status = wizardLabel(QStringLiteral("conformanceStatus"), this, true);
    m_status->setText(tr("Checks a board against the numbered requirements of docs/protocol.md, beside the "
                         "live session."));

    auto *close = new QDialogButtonBox(QDialogButtonBox::Close, this);
    connect(close, &QDialogButtonBox::rejected, this, &BoardConformanceDialog::reject);

    auto *layout = new QVBoxLayout(this);
    layout->addLayout(form);
    layout->addLayout(buttons);
    layout->addWidget(m_progress);
    layout->addWidget(m_stage);
    layout->addWidget(m_report, 1);
    layout->addWidget(m_status);
    layout->addWidget(close);
    resize(760, 640);

    connect(m_run, &QPushButton::clicked, this, &BoardConformanceDialog::run);
    connect(m_stop, &QPushButton::clicked, &m_service, &ConformanceService::stop);
    connect(&m_service, &ConformanceService::stageStarted, this, &BoardConformanceDialog::onStage);
    connect(&m_service, &ConformanceService::finished, this, &BoardConformanceDialog::onFinished);
    connect(&m_service, &ConformanceService::failed, this, &BoardConformanceDialog::onFailed);
    setRunning(false);
}

void BoardConformanceDialog::refresh(const StationSnapshot &snapshot)
{
    m_boardIds.clear();
    for (const BoardView &board : snapshot.boards) {
        if (board.info)
            m_boardIds[board.slot] = board.info->boardId;
    }
    refreshWizardBoards(*m_board, snapshot, m_boardsKey);
    m_run->setEnabled(!m_running && wizardBoardSlot(*m_board).has_value());
}

void BoardConformanceDialog::showFor(const StationSnapshot &snapshot, std::optional<int> slot)
{
    if (isVisible()) {
        raise();
        activateWindow();
        return;
    }
    refresh(snapshot);
    if (slot && !m_running)
        selectBoard(*slot);
    show();
}

void BoardConformanceDialog::selectBoard(int slot) { selectWizardBoard(*m_board, slot); }

std::optional<int> BoardConformanceDialog::selectedSlot() const { return wizardBoardSlot(*m_board); }

QString BoardConformanceDialog::boardName() const
{
    if (m_runBoardId != 0)
        return tr("Board %1").arg(m_runBoardId);
    return tr("The board");
}

void BoardConformanceDialog::run()
{
    const std::optional<int> slot = selectedSlot();
    if (!slot || m_running)
        return;
    m_runSlot = *slot;
    const auto id = m_boardIds.find(*slot);
    m_runBoardId = id != m_boardIds.end() ? id->second : 0;
    const bool allowWrites = m_allowWrites->isChecked();
    m_stages = ConformanceSuite::stages(allowWrites);
    m_progress->setRange(0, static_cast<int>(m_stages.size()) + 1);
    m_progress->setValue(0);
    for (int row = 0; row < m_report->rowCount(); ++row)
        setRow(row, tr("waiting"), QString());
    m_status->setText(tr("%1: checking…").arg(boardName()));
    setRunning(true);
    m_service.start(*slot, m_listen->value(), allowWrites);
}

void BoardConformanceDialog::onStage(int slot, int stage)
{
    if (!m_running || slot != m_runSlot || stage < 0 || stage >= static_cast<int>(m_stages.size()))
        return;
    const ConformanceStage &current = m_stages[static_cast<std::size_t>(stage)];
    m_progress->setValue(stage + 1);
    m_stage->setText(
        tr("Stage %1 of %2: %3").arg(stage + 1).arg(m_stages.size()).arg(QString::fromStdString(current.what)));
    for (int row = 0; row < m_report->rowCount(); ++row) {
        const std::string id = m_report->item(row, RequirementColumn)->text().toStdString();
        if (std::find(current.requirements.begin(), current.requirements.end(), id) != current.requirements.end())
            setRow(row, tr("checking…"), QString());
    }
}

void BoardConformanceDialog::onFinished(int slot, const std::vector<RequirementResult> &results)
{
    if (!m_running || slot != m_runSlot)
        return;
    int passed = 0;
    QStringList failing;
    for (const RequirementResult &result : results) {
        const QString id = QString::fromStdString(result.id);
        for (int row = 0; row < m_report->rowCount(); ++row) {
            if (m_report->item(row, RequirementColumn)->text() == id)
                setRow(row, result.ok ? kPass : kFail, QString::fromStdString(result.seen));
        }
        if (result.ok)
            ++passed;
        else
            failing << id;
    }
    m_progress->setValue(m_progress->maximum());
    m_stage->setText(tr("Done."));
    QString text = tr("%1: %2 of %3 requirements pass").arg(boardName()).arg(passed).arg(results.size());
    if (!failing.isEmpty())
        text += tr("; failing: %1").arg(failing.join(QStringLiteral(", ")));
    m_status->setText(text + QLatin1Char('.'));
    setRunning(false);
}

void BoardConformanceDialog::onFailed(int slot, const QString &reason)
{
    if (!m_running || slot != m_runSlot)
        return;
    for (int row = 0; row < m_report->rowCount(); ++row)
        setRow(row, tr("not run"), QString());
    m_stage->setText(QString());
    m_status->setText(tr("%1: the check did not finish: %2").arg(boardName(), reason));
    setRunning(false);
}

void BoardConformanceDialog::setRow(int row, const QString &result, const QString &seen)
{
    auto *resultItem = new QTableWidgetItem(result);
    if (result == kPass)
        resultItem->setForeground(QColor(0x1b, 0x7f, 0x3b));
    else if (result == kFail)
        resultItem->setForeground(QColor(0xc0, 0x1c, 0x28));
    m_report->setItem(row, ResultColumn, resultItem);
    auto *seenItem = new QTableWidgetItem(seen);
    seenItem->setToolTip(seen);
    m_report->setItem(row, SeenColumn, seenItem);
}

void BoardConformanceDialog::setRunning(bool running)
{
    m_running = running;
    m_board->setEnabled(!running);
    m_listen->setEnabled(!running);
    m_allowWrites->setEnabled(!running);
    m_run->setEnabled(!running && selectedSlot().has_value());
    m_stop->setEnabled(running);
}

void BoardConformanceDialog::reject()
{
    if (m_running)
        m_service.stop();
    QDialog::reject();
}

} // namespace reloki
