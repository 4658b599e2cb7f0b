#include "ConfigEditor.h"

#include "AwayText.h"
#include "Background.h"
#include "BoardInfo.h"
#include "BoardNames.h"
#include "ConfigDiffDialog.h"
#include "ConfigFilterModel.h"
#include "ConfigTreeModel.h"
#include "ConfigValueDelegate.h"
#include "GeometryEditor.h"
#include "TableStyle.h"

#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QDate>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QFrame>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QProgressBar>
#include <QPushButton>
#include <QSplitter>
#include <QStandardPaths>
#include <QTabWidget>
#include <QToolBar>
#include <QTreeView>
#include <QUndoStack>
#include <QVBoxLayout>

namespace reloki {

namespace {

const QString kBannerStyle = QStringLiteral("QFrame#%1 { background: %2; border: 1px solid %3; border-radius: 3px; }");

QString configFileFilter() { return ConfigEditor::tr("Board configs (*.json);;All files (*)"); }

QString editedBoardName(const ConfigDocument &document)
{
    if (!document.boardSlot())
        return ConfigEditor::tr("the file");
    if (document.identity().boardId)
        return ConfigEditor::tr("board %1").arg(*document.identity().boardId);
    return ConfigEditor::tr("the board (not yet identified)");
}

ConfigBoardIdentity identityOf(const BoardView &board)
{
    ConfigBoardIdentity identity;
    if (board.info) {
        identity.boardId = board.info->boardId;
        identity.firmware = firmwareText(*board.info);
    }
    return identity;
}

QFrame *makeBanner(const QString &objectName, const QString &background, const QString &border, QWidget *parent)
{
    auto *frame = new QFrame(parent);
    frame->setObjectName(objectName);
    frame->setStyleSheet(kBannerStyle.arg(objectName, background, border));
    frame->hide();
    return frame;
}

} // namespace

ConfigEditor::ConfigEditor(NeighbourSelection &selection, QWidget *parent)
    : QWidget(parent), m_selection(selection), m_model(new ConfigTreeModel(m_document, this)),
      m_filter(new ConfigFilterModel(this)), m_board(new QComboBox(this)), m_search(new QLineEdit(this)),
      m_modifiedOnly(new QCheckBox(tr("Modified from default"), this)),
      m_pendingOnly(new QCheckBox(tr("Pending only"), this)), m_progress(new QProgressBar(this)),
      m_pending(new QLabel(this)),
      m_rebootPrompt(
          makeBanner(QStringLiteral("configRebootPrompt"), QStringLiteral("#e4efff"), QStringLiteral("#7aa0d8"), this)),
      m_rebootText(new QLabel(m_rebootPrompt)),
      m_warning(
          makeBanner(QStringLiteral("configWarning"), QStringLiteral("#ffe6cc"), QStringLiteral("#d08030"), this)),
      m_warningText(new QLabel(m_warning)), m_tabs(new QTabWidget(this)), m_tree(new QTreeView(this)),
      m_details(new QLabel(this)), m_status(new QLabel(this)), m_geometry(new GeometryEditor(m_document, this))
{
    setObjectName(QStringLiteral("configEditor"));
    m_board->setObjectName(QStringLiteral("configBoard"));
    m_search->setObjectName(QStringLiteral("configSearch"));
    m_modifiedOnly->setObjectName(QStringLiteral("configModifiedOnly"));
    m_pendingOnly->setObjectName(QStringLiteral("configPendingOnly"));
    m_progress->setObjectName(QStringLiteral("configReadProgress"));
    m_pending->setObjectName(QStringLiteral("configPending"));
    m_rebootText->setObjectName(QStringLiteral("configRebootText"));
    m_warningText->setObjectName(QStringLiteral("configWarningText"));
    m_tabs->setObjectName(QStringLiteral("configTabs"));
    m_tree->setObjectName(QStringLiteral("configTree"));
    m_details->setObjectName(QStringLiteral("configDetails"));
    m_status->setObjectName(QStringLiteral("configStatus"));

    configureWidgets();
    createActions();
    layOut();
    connectControls();
    connectDocument();

    updateActions();
    updatePendingIndicator();
    updateDetails();
}

void ConfigEditor::configureWidgets()
{
    m_board->setToolTip(tr("The board whose parameters are edited, or a file offline"));
    m_board->setSizeAdjustPolicy(QComboBox::AdjustToContents);
    m_board->addItem(tr("Offline (no board)"), -1);
    m_search->setPlaceholderText(tr("Search names and descriptions"));
    m_search->setClearButtonEnabled(true);
    m_modifiedOnly->setToolTip(tr("Show only the parameters whose value differs from the schema default"));
    m_pendingOnly->setToolTip(tr("Show only the edits not yet verified on the board (pending, writing, failed)"));
    m_progress->setMaximumWidth(160);
    m_progress->setTextVisible(true);
    m_progress->hide();
    m_pending->setMargin(3);

    m_filter->setSourceModel(m_model);
    m_tree->setModel(m_filter);
    m_tree->setItemDelegateForColumn(ConfigTreeModel::ValueColumn, new ConfigValueDelegate(m_tree));
    m_tree->setUniformRowHeights(true);
    m_tree->setAlternatingRowColors(true);
    m_tree->setEditTriggers(QAbstractItemView::DoubleClicked | QAbstractItemView::EditKeyPressed |
                            QAbstractItemView::SelectedClicked);
    m_tree->setSelectionBehavior(QAbstractItemView::SelectRows);
    m_tree->header()->setStretchLastSection(true);
    m_tree->expandAll();
    m_tree->resizeColumnToContents(ConfigTreeModel::NameColumn);
    m_tree->setColumnWidth(ConfigTreeModel::NameColumn, m_tree->columnWidth(ConfigTreeModel::NameColumn) + 12);
    m_tree->setColumnWidth(ConfigTreeModel::ValueColumn,
                           m_tree->fontMetrics().horizontalAdvance(QStringLiteral("000000000 mm")));
    m_tree->setColumnWidth(ConfigTreeModel::DefaultColumn,
                           m_tree->fontMetrics().horizontalAdvance(QStringLiteral("00000000000 mm")));
    // Whether the board holds the value is read with it: the state comes
    // next, wide enough for the usual ones, the default after it.
    m_tree->header()->moveSection(m_tree->header()->visualIndex(ConfigTreeModel::StateColumn),
                                  m_tree->header()->visualIndex(ConfigTreeModel::DefaultColumn));
    m_tree->setColumnWidth(ConfigTreeModel::StateColumn,
                           columnWidthFor(*m_tree, {QStringLiteral("pending \u00b7 needs reboot"),
                                                    QStringLiteral("writing\u2026 \u00b7 needs reboot")}));

    m_details->setWordWrap(true);
    m_details->setTextFormat(Qt::RichText);
    m_details->setAlignment(Qt::AlignTop | Qt::AlignLeft);
    m_details->setMargin(4);
    m_details->setMinimumWidth(180);
}

void ConfigEditor::layOut()
{
    auto *toolbar = new QToolBar(this);
    toolbar->setObjectName(QStringLiteral("configToolBar"));
    toolbar->setToolButtonStyle(Qt::ToolButtonTextOnly);
    toolbar->addWidget(m_board);
    toolbar->addAction(m_readAll);
    toolbar->addAction(m_write);
    toolbar->addAction(m_saveFlash);
    toolbar->addAction(m_reboot);
    toolbar->addSeparator();
    toolbar->addAction(m_undo);
    toolbar->addAction(m_redo);
    toolbar->addAction(m_reset);
    toolbar->addAction(m_resetAll);
    // The files in a toolbar of their own beside it: a narrow dock folds the
    // board's actions into the overflow menu, never Open and Save file.
    auto *fileToolbar = new QToolBar(this);
    fileToolbar->setObjectName(QStringLiteral("configFileToolBar"));
    fileToolbar->setToolButtonStyle(Qt::ToolButtonTextOnly);
    fileToolbar->addAction(m_openFile);
    fileToolbar->addAction(m_saveFile);
    auto *toolbarRow = new QHBoxLayout;
    toolbarRow->addWidget(toolbar, 1);
    toolbarRow->addWidget(fileToolbar);

    auto *filterRow = new QHBoxLayout;
    filterRow->addWidget(m_search, 1);
    filterRow->addWidget(m_modifiedOnly);
    filterRow->addWidget(m_pendingOnly);
    filterRow->addWidget(m_progress);
    filterRow->addWidget(m_pending);

    createBanners();

    auto *splitter = new QSplitter(Qt::Horizontal, this);
    splitter->addWidget(m_tree);
    splitter->addWidget(m_details);
    splitter->setStretchFactor(0, 3);
    splitter->setStretchFactor(1, 1);
    m_tabs->addTab(splitter, tr("Parameters"));
    m_tabs->addTab(m_geometry, tr("Geometry and biases"));

    auto *layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    layout->setSpacing(2);
    layout->addLayout(toolbarRow);
    layout->addLayout(filterRow);
    layout->addWidget(m_rebootPrompt);
    layout->addWidget(m_warning);
    layout->addWidget(m_tabs, 1);
    layout->addWidget(m_status);
}

void ConfigEditor::createBanners()
{
    auto *rebootNow = new QPushButton(tr("Save to flash and reboot"), m_rebootPrompt);
    rebootNow->setObjectName(QStringLiteral("configRebootNow"));
    auto *rebootLater = new QPushButton(tr("Later"), m_rebootPrompt);
    rebootLater->setObjectName(QStringLiteral("configRebootLater"));
    m_rebootText->setWordWrap(true);
    // A long reason wraps inside the dock instead of widening the window.
    for (QLabel *text : {m_rebootText, m_warningText}) {
        text->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
        text->setMinimumWidth(1);
    }
    auto *rebootLayout = new QHBoxLayout(m_rebootPrompt);
    rebootLayout->setContentsMargins(6, 2, 6, 2);
    rebootLayout->addWidget(m_rebootText, 1);
    rebootLayout->addWidget(rebootNow);
    rebootLayout->addWidget(rebootLater);
    connect(rebootNow, &QPushButton::clicked, this, [this] {
        m_rebootPrompt->hide();
        // Queued in order by the board's client: the reboot runs on flash.
        m_document.saveToFlash();
        m_document.rebootBoard();
    });
    connect(rebootLater, &QPushButton::clicked, m_rebootPrompt, &QWidget::hide);

    auto *dismiss = new QPushButton(tr("Dismiss"), m_warning);
    dismiss->setObjectName(QStringLiteral("configWarningDismiss"));
    m_warningText->setWordWrap(true);
    m_warningText->setTextInteractionFlags(Qt::TextSelectableByMouse);
    auto *warningLayout = new QHBoxLayout(m_warning);
    warningLayout->setContentsMargins(6, 2, 6, 2);
    warningLayout->addWidget(m_warningText, 1);
    warningLayout->addWidget(dismiss);
    connect(dismiss, &QPushButton::clicked, m_warning, &QWidget::hide);
    const auto dropRefusal = [this] {
        if (m_warningIsWriteRefusal)
            m_warning->hide();
        m_warningIsWriteRefusal = false;
    };
    connect(&m_document.undoStack(), &QUndoStack::indexChanged, this, dropRefusal);
    connect(&m_document, &ConfigDocument::writeFinished, this, [dropRefusal](const QString &, bool ok) {
        if (ok)
            dropRefusal();
    });
}

void ConfigEditor::connectControls()
{
    connect(m_search, &QLineEdit::textChanged, this, [this](const QString &text) {
        m_filter->setSearchText(text);
        m_tree->expandAll();
    });
    connect(m_search, &QLineEdit::textChanged, this, &ConfigEditor::updatePendingIndicator);
    connect(m_modifiedOnly, &QCheckBox::toggled, this, [this](bool on) {
        m_filter->setModifiedOnly(on);
        m_tree->expandAll();
        updatePendingIndicator();
    });
    connect(m_pendingOnly, &QCheckBox::toggled, this, [this](bool on) {
        m_filter->setPendingOnly(on);
        m_tree->expandAll();
        updatePendingIndicator();
    });
    // Rows that appear under the modified filter as edits are made.
    connect(m_filter, &QAbstractItemModel::rowsInserted, m_tree, &QTreeView::expandAll);
    connect(m_board, &QComboBox::activated, this, [this](int index) {
        m_userPickedBoard = true;
        const int slot = m_board->itemData(index).toInt();
        selectBoard(slot < 0 ? std::nullopt : std::optional<int>(slot));
    });
    connect(m_tree->selectionModel(), &QItemSelectionModel::currentChanged, this, &ConfigEditor::updateDetails);
}

void ConfigEditor::connectDocument()
{
    connect(&m_document, &ConfigDocument::message, m_status, &QLabel::setText);
    connect(&m_document, &ConfigDocument::parameterChanged, this, [this](const QString &name) {
        if (name == selectedParameter())
            updateDetails();
        updateActions();
    });
    connect(&m_document, &ConfigDocument::valuesReset, this, [this] {
        updateDetails();
        updateActions();
    });
    connect(&m_document, &ConfigDocument::boardChanged, this, [this] {
        updateActions();
        updatePendingIndicator();
    });
    connect(&m_document, &ConfigDocument::pendingCountChanged, this, [this] {
        updateActions();
        updatePendingIndicator();
    });
    connect(&m_document, &ConfigDocument::writeFinished, this, &ConfigEditor::updatePendingIndicator);
    connect(&m_document, &ConfigDocument::commandFinished, this, &ConfigEditor::updatePendingIndicator);
    connect(&m_document, &ConfigDocument::readProgress, this, [this](int received, int total) {
        m_progress->setRange(0, std::max(total, 0));
        m_progress->setValue(received);
        m_progress->setFormat(total > 0 ? tr("%v of %m") : tr("Reading\u2026"));
        m_progress->show();
        updateActions();
    });
    connect(&m_document, &ConfigDocument::readFinished, this, [this](bool ok, const QString &error) {
        m_progress->hide();
        if (!ok)
            showWarning(tr("Reading the parameters failed: %1").arg(error));
        updateActions();
        updatePendingIndicator();
    });
    connect(&m_document, &ConfigDocument::rebootAdvised, this, &ConfigEditor::showRebootPrompt);
}

ConfigEditor::~ConfigEditor()
{
    // The diff is a top-level window of its own: it goes with the editor.
    delete m_diffDialog;
    // The views and models observe the document, a member that dies before
    // the children would: they go first.
    disconnect(m_tree->selectionModel(), nullptr, this, nullptr);
    delete m_tabs;
    delete m_filter;
    delete m_model;
}

ConfigDiffDialog *ConfigEditor::diffDialog() const { return m_diffDialog; }

void ConfigEditor::createActions()
{
    const auto make = [this](const QString &text, const QString &objectName, const QString &tip) {
        auto *action = new QAction(text, this);
        action->setObjectName(objectName);
        action->setToolTip(tip);
        return action;
    };
    m_readAll = make(tr("Read all"), QStringLiteral("configReadAllAction"), tr("Read every parameter from the board"));
    m_write = make(tr("Write"), QStringLiteral("configWriteAction"),
                   tr("Write the pending edits, each verified by reading it back"));
    m_saveFlash = make(tr("Save to flash"), QStringLiteral("configSaveFlashAction"),
                       tr("Make the board keep its current values across a reboot"));
    m_reboot =
        make(tr("Reboot"), QStringLiteral("configRebootAction"), tr("Reboot the board (it runs on its flash then)"));
    m_undo = make(tr("Undo"), QStringLiteral("configUndoAction"), tr("Undo the last edit"));
    m_redo = make(tr("Redo"), QStringLiteral("configRedoAction"), tr("Redo the edit undone"));
    m_reset = make(tr("Reset"), QStringLiteral("configResetAction"), tr("Reset the selected parameter to its default"));
    m_resetAll = make(tr("Reset all"), QStringLiteral("configResetAllAction"),
                      tr("Reset every parameter but the board id to its default (as edits to write)"));
    m_openFile = make(tr("Open file\u2026"), QStringLiteral("configOpenFileAction"),
                      tr("Open a board config file: with a board, see what it changes first"));
    m_saveFile = make(tr("Save file\u2026"), QStringLiteral("configSaveFileAction"),
                      tr("Save the values shown to a board config file"));
    m_undo->setShortcut(QKeySequence::Undo);
    m_redo->setShortcut(QKeySequence::Redo);
    for (QAction *action : {m_undo, m_redo}) {
        action->setShortcutContext(Qt::WidgetWithChildrenShortcut);
        addAction(action);
    }

    QUndoStack &stack = m_document.undoStack();
    connect(m_readAll, &QAction::triggered, &m_document, &ConfigDocument::readAll);
    connect(m_write, &QAction::triggered, this, &ConfigEditor::write);
    connect(m_saveFlash, &QAction::triggered, &m_document, &ConfigDocument::saveToFlash);
    connect(m_reboot, &QAction::triggered, this, &ConfigEditor::rebootWithConfirmation);
    connect(m_undo, &QAction::triggered, &stack, &QUndoStack::undo);
    connect(m_redo, &QAction::triggered, &stack, &QUndoStack::redo);
    connect(m_reset, &QAction::triggered, this, &ConfigEditor::resetSelected);
    connect(m_resetAll, &QAction::triggered, this, &ConfigEditor::resetAll);
    connect(m_openFile, &QAction::triggered, this, &ConfigEditor::promptOpenFile);
    connect(m_saveFile, &QAction::triggered, this, &ConfigEditor::promptSaveFile);
    connect(&stack, &QUndoStack::canUndoChanged, m_undo, &QAction::setEnabled);
    connect(&stack, &QUndoStack::canRedoChanged, m_redo, &QAction::setEnabled);
    connect(&stack, &QUndoStack::undoTextChanged, m_undo, [this](const QString &text) {
        m_undo->setToolTip(text.isEmpty() ? tr("Undo") : tr("Undo: %1").arg(text));
    });
    connect(&stack, &QUndoStack::redoTextChanged, m_redo, [this](const QString &text) {
        m_redo->setToolTip(text.isEmpty() ? tr("Redo") : tr("Redo: %1").arg(text));
    });
    m_undo->setEnabled(false);
    m_redo->setEnabled(false);
}

// ---- following the boards ------------------------------------------------------

void ConfigEditor::refresh(const StationSnapshot &snapshot)
{
    updateBoardPicker(snapshot);
    followEditedBoard(snapshot);
}

void ConfigEditor::updateBoardPicker(const StationSnapshot &snapshot)
{
    // Rebuilt only when the boards change, so an open popup survives.
    QString key;
    for (const BoardView &board : snapshot.boards)
        key += boardTitle(board) + QLatin1Char(';');
    if (key != m_boardsKey) {
        m_boardsKey = key;
        while (m_board->count() > 1)
            m_board->removeItem(1);
        for (const BoardView &board : snapshot.boards)
            m_board->addItem(boardTitle(board), board.slot);
    }
    const int index = m_board->findData(m_document.boardSlot().value_or(-1));
    if (index >= 0 && index != m_board->currentIndex())
        m_board->setCurrentIndex(index);
}

void ConfigEditor::followEditedBoard(const StationSnapshot &snapshot)
{
    // A first run edits the frame board (or the first connected one) and
    // reads it, so the editor shows the board at once; after that the
    // choice is the user's, offline included.
    if (!m_userPickedBoard && !m_document.isOnline()) {
        const BoardView *pick = nullptr;
        for (const BoardView &board : snapshot.boards) {
            if (!boardIsLive(board.state))
                continue;
            if (!pick || board.slot == m_selection.frameSlot())
                pick = &board;
        }
        if (pick)
            selectBoard(pick->slot);
    }
    if (!m_document.boardSlot())
        return;
    const int slot = *m_document.boardSlot();
    const auto found = std::find_if(snapshot.boards.begin(), snapshot.boards.end(),
                                    [slot](const BoardView &b) { return b.slot == slot; });
    if (found == snapshot.boards.end())
        return;
    const BoardView &board = *found;
    if (board.info)
        m_document.setIdentity(identityOf(board));
    // A replayed board answers reads from the recording (and refuses writes).
    const bool connected = boardIsLive(board.state);
    m_document.setConnected(connected);
    // Values read from a board that is away are its last known, not synced.
    const QString away = connected || !board.info
                             ? QString()
                             : tr("%1 \u00b7 values as last read, %2")
                                   .arg(awayText(board), lastSeenText(board.lastFrameHostUs, snapshot.takenHostUs));
    if (away != std::exchange(m_awayText, away))
        updatePendingIndicator();
    if (m_wasConnected && !connected && m_document.hasPendingWrites() && !m_warnedDisconnect) {
        m_warnedDisconnect = true;
        showWarning(tr("%1 is %2 with %n write(s) pending: they are kept, and written when you press Write "
                       "once it is back (or save them to a file).",
                       nullptr, m_document.pendingCount())
                        .arg(editedBoardName(m_document), boardStateName(board.state)));
    }
    if (connected) {
        m_warnedDisconnect = false;
        if (!m_document.hasBoardValues() && !m_document.isReading())
            m_document.readAll();
    }
    m_wasConnected = connected;
}

void ConfigEditor::selectBoard(std::optional<int> slot)
{
    if (slot == m_document.boardSlot())
        return;
    const int kept = m_document.pendingCount();
    m_wasConnected = false;
    m_warnedDisconnect = false;
    m_rebootPrompt->hide();
    m_document.setBoard(slot);
    const int index = m_board->findData(slot.value_or(-1));
    if (index >= 0)
        m_board->setCurrentIndex(index);
    if (kept > 0)
        m_status->setText(tr("%n edit(s) kept as pending for %1", nullptr, kept).arg(editedBoardName(m_document)));
}

// ---- actions -----------------------------------------------------------------------

void ConfigEditor::updateActions()
{
    const bool connected = m_document.isConnected();
    const bool reading = m_document.isReading();
    m_readAll->setEnabled(connected && !reading);
    m_write->setEnabled(connected && m_document.hasBoardValues() && m_document.hasPendingWrites());
    m_write->setText(m_document.hasPendingWrites() ? tr("Write (%1)").arg(m_document.pendingCount()) : tr("Write"));
    m_saveFlash->setEnabled(connected);
    m_reboot->setEnabled(connected);
    const QString selected = selectedParameter();
    const ParameterSpec *spec = selected.isEmpty() ? nullptr : m_document.schema().find(selected.toStdString());
    m_reset->setEnabled(spec && !spec->readOnly);
}

void ConfigEditor::updatePendingIndicator()
{
    QString text;
    QString style;
    const int pending = m_document.pendingCount();
    if (!m_document.isOnline()) {
        text = pending > 0 ? tr("Offline \u00b7 %n unsaved edit(s)", nullptr, pending) : tr("Offline");
        style = pending > 0 ? QStringLiteral("background: #fff3c4;") : QString();
    } else if (pending > 0) {
        text = tr("\u25cf %n write(s) pending", nullptr, pending);
        // The count is the document's: say when the filter hides some.
        int hidden = 0;
        for (const QString &name : m_document.pendingNames())
            hidden += m_filter->mapFromSource(m_model->indexOf(name)).isValid() ? 0 : 1;
        if (hidden > 0)
            text += tr(" \u00b7 %n not shown", nullptr, hidden);
        style = QStringLiteral("background: #fff3c4; color: #805000; font-weight: bold;");
    } else if (!m_awayText.isEmpty()) {
        text = m_awayText;
        style = QStringLiteral("color: #606060;");
    } else if (!m_document.hasBoardValues()) {
        text = tr("Not read yet");
    } else {
        text = tr("\u2713 Synced");
        style = QStringLiteral("color: #1e6e32;");
        if (m_document.hasUnsavedFlashWrites()) {
            text += tr(" \u00b7 not saved to flash");
            style = QStringLiteral("color: #805000;");
        }
    }
    m_pending->setText(text);
    m_pending->setStyleSheet(QStringLiteral("QLabel { %1 }").arg(style));
}

void ConfigEditor::updateDetails()
{
    const QString name = selectedParameter();
    const ParameterSpec *spec = name.isEmpty() ? nullptr : m_document.schema().find(name.toStdString());
    updateActions();
    if (!spec) {
        m_details->setText(tr("Select a parameter to see what it does. Double-click a value to edit it; "
                              "edits are written with Write."));
        return;
    }
    const QModelIndex index = m_model->indexOf(name, ConfigTreeModel::ValueColumn);
    QString html = index.data(Qt::ToolTipRole).toString();
    html += QStringLiteral("<br>") +
            tr("Value: %1").arg(parameterDisplayText(*spec, m_document.value(spec->name)).toHtmlEscaped());
    if (const std::optional<ParameterValue> base = m_document.baselineValue(spec->name);
        base && m_document.state(spec->name) != ParameterSyncState::Synced)
        html += QStringLiteral("<br>") + tr("On the board: %1").arg(parameterDisplayText(*spec, *base).toHtmlEscaped());
    // The cross-field findings this parameter takes part in.
    const ConfigCheckResult checks = m_document.checks();
    for (const ConfigIssue &issue : checks.errors) {
        if (issue.involves(spec->name))
            html += QStringLiteral("<br><span style='color:#aa0000'>\u2717 %1</span>")
                        .arg(QString::fromStdString(issue.message).toHtmlEscaped());
    }
    for (const ConfigIssue &issue : checks.warnings) {
        if (issue.involves(spec->name))
            html += QStringLiteral("<br><span style='color:#a05a00'>\u26a0 %1</span>")
                        .arg(QString::fromStdString(issue.message).toHtmlEscaped());
    }
    m_details->setText(html);
}

QString ConfigEditor::selectedParameter() const
{
    const QModelIndex current = m_tree->currentIndex();
    if (!current.isValid())
        return {};
    return m_filter->mapToSource(current).data(ConfigTreeModel::NameRole).toString();
}

void ConfigEditor::selectParameter(const QString &name)
{
    QModelIndex index = m_filter->mapFromSource(m_model->indexOf(name));
    if (!index.isValid() && m_model->indexOf(name).isValid()) {
        m_search->clear();
        m_modifiedOnly->setChecked(false);
        index = m_filter->mapFromSource(m_model->indexOf(name));
    }
    if (!index.isValid())
        return;
    m_tabs->setCurrentIndex(0);
    m_tree->setCurrentIndex(index);
    m_tree->scrollTo(index);
}

void ConfigEditor::write()
{
    QString error;
    if (!m_document.writePending(&error)) {
        showWarning(error);
        m_warningIsWriteRefusal = true;
    }
}

bool ConfigEditor::ask(const QString &objectName, const QString &title, const QString &text)
{
    QMessageBox box(QMessageBox::Question, title, text, QMessageBox::Yes | QMessageBox::Cancel, this);
    box.setObjectName(objectName);
    box.setDefaultButton(QMessageBox::Cancel);
    return box.exec() == QMessageBox::Yes;
}

void ConfigEditor::resetSelected()
{
    const QString name = selectedParameter();
    const ParameterSpec *spec = name.isEmpty() ? nullptr : m_document.schema().find(name.toStdString());
    if (!spec || spec->readOnly)
        return;
    if (ask(QStringLiteral("configResetConfirm"), tr("Reset parameter"),
            tr("Reset %1 to its default, %2?").arg(name, parameterDisplayText(*spec, spec->defaultValue))))
        m_document.resetToDefault(spec->name);
}

void ConfigEditor::resetAll()
{
    if (ask(QStringLiteral("configResetConfirm"), tr("Reset all parameters"),
            tr("Reset every parameter to its default? The board id (board.node_id) is kept. The defaults become "
               "pending edits: nothing is written until you press Write, and Undo takes them back.")))
        m_document.resetAllToDefaults();
}

void ConfigEditor::rebootWithConfirmation()
{
    QString text = tr("Reboot %1? It comes back with the values saved in its flash.").arg(editedBoardName(m_document));
    if (m_document.hasUnsavedFlashWrites())
        text += QLatin1Char(' ') + tr("Values written since the last save to flash are lost: save to flash first.");
    if (ask(QStringLiteral("configRebootConfirm"), tr("Reboot the board"), text))
        m_document.rebootBoard();
}

void ConfigEditor::showWarning(const QString &text)
{
    m_warningText->setText(text);
    m_warningText->setToolTip(text);
    m_warningIsWriteRefusal = false;
    m_warning->show();
    m_status->setText(text);
}

void ConfigEditor::showRebootPrompt(const QStringList &names)
{
    m_rebootText->setText(tr("%1 take(s) effect after saving to flash and rebooting %2.")
                              .arg(names.join(QStringLiteral(", ")), editedBoardName(m_document)));
    m_rebootPrompt->show();
}

bool ConfigEditor::confirmDiscardPending(const QString &action)
{
    if (!m_document.hasPendingWrites())
        return true;
    const QString where =
        m_document.isOnline() ? tr("not written to %1").arg(editedBoardName(m_document)) : tr("not saved to a file");
    QMessageBox box(QMessageBox::Warning, tr("Unwritten parameter changes"),
                    tr("%n parameter change(s) %1. %2 anyway and lose them?", nullptr, m_document.pendingCount())
                        .arg(where, action),
                    QMessageBox::Discard | QMessageBox::Cancel, this);
    box.setObjectName(QStringLiteral("configPendingWarning"));
    box.setInformativeText(m_document.pendingNames().join(QStringLiteral(", ")));
    box.setDefaultButton(QMessageBox::Cancel);
    return box.exec() == QMessageBox::Discard;
}

bool ConfigEditor::confirmBoardDisconnect(int slot)
{
    if (m_document.boardSlot() != slot)
        return true;
    return confirmDiscardPending(tr("Disconnect"));
}

// ---- files ---------------------------------------------------------------------------

void ConfigEditor::promptOpenFile()
{
    const QString path = QFileDialog::getOpenFileName(this, tr("Open board config"), QString(), configFileFilter());
    if (!path.isEmpty())
        openFile(path);
}

void ConfigEditor::promptSaveFile()
{
    const QString path =
        QFileDialog::getSaveFileName(this, tr("Save board config"), suggestedFileName(), configFileFilter());
    if (!path.isEmpty())
        saveFile(path);
}

QString ConfigEditor::suggestedFileName() const
{
    const QString last = m_document.filePath();
    const QString board =
        m_document.identity().boardId ? tr("board-%1").arg(*m_document.identity().boardId) : tr("board-config");
    const QString name = tr("%1-%2.json").arg(board, QDate::currentDate().toString(Qt::ISODate));
    const QString folder = last.isEmpty() ? QStandardPaths::writableLocation(QStandardPaths::DocumentsLocation)
                                          : QFileInfo(last).absolutePath();
    return QDir(folder).filePath(name);
}

void ConfigEditor::saveFile(const QString &path)
{
    ConfigFile file = m_document.toFile();
    runInBackground(
        this, [file, path] { return saveConfigFile(file, path.toStdString()); },
        [this, file, path](const std::optional<Error> &failed) {
            if (failed) {
                showWarning(tr("Not saved: %1").arg(QString::fromStdString(failed->message)));
            } else {
                m_document.markSaved(file, path);
                updatePendingIndicator();
            }
            emit fileSaved(path, !failed);
        });
}

void ConfigEditor::openFile(const QString &path)
{
    runInBackground(
        this, [path] { return loadConfigFile(path.toStdString()); },
        [this, path](const Result<ConfigFile> &file) { emit fileOpened(path, openLoadedFile(file, path)); });
}

bool ConfigEditor::openLoadedFile(const Result<ConfigFile> &file, const QString &path)
{
    if (!file) {
        showWarning(tr("Cannot open %1:\n%2").arg(path, QString::fromStdString(file.error())));
        return false;
    }
    if (m_document.isOnline()) {
        if (!m_document.hasBoardValues()) {
            showWarning(
                tr("Read the board's parameters before opening a file for it: the file is compared with them."));
            return false;
        }
        openDiff(*file, path);
        return true;
    }
    if (m_document.hasPendingWrites() &&
        !ask(QStringLiteral("configDiscardConfirm"), tr("Open board config"),
             tr("Open %1 and lose the %n unsaved edit(s)?", nullptr, m_document.pendingCount()).arg(path)))
        return false;
    m_document.openFileOffline(*file, path);
    if (!file->warnings.empty()) {
        QStringList warnings;
        for (const std::string &warning : file->warnings)
            warnings.append(QString::fromStdString(warning));
        showWarning(warnings.join(QLatin1Char('\n')));
    }
    updatePendingIndicator();
    return true;
}

void ConfigEditor::openDiff(const ConfigFile &file, const QString &path)
{
    delete m_diffDialog;
    m_diffDialog = new ConfigDiffDialog(m_document.diffAgainstBoard(file), m_document.fileWarnings(file), path, this);
    m_diffDialog->setAttribute(Qt::WA_DeleteOnClose);
    connect(m_diffDialog, &ConfigDiffDialog::applyRequested, this, [this, path](const QStringList &names) {
        QString error;
        if (!m_document.applyFileRows(m_diffDialog->diff(), names, path, &error))
            showWarning(error);
    });
    m_diffDialog->show();
}

// ---- settings ------------------------------------------------------------------------

QVariantMap ConfigEditor::saveSettings() const
{
    return {{QStringLiteral("header"), m_tree->header()->saveState()},
            {QStringLiteral("modifiedOnly"), m_modifiedOnly->isChecked()},
            {QStringLiteral("tab"), m_tabs->currentIndex()}};
}

void ConfigEditor::restoreSettings(const QVariantMap &settings)
{
    const QByteArray header = settings.value(QStringLiteral("header")).toByteArray();
    if (!header.isEmpty())
        m_tree->header()->restoreState(header);
    m_modifiedOnly->setChecked(settings.value(QStringLiteral("modifiedOnly"), false).toBool());
    bool ok = false;
    const int tab = settings.value(QStringLiteral("tab")).toInt(&ok);
    if (ok && tab >= 0 && tab < m_tabs->count())
        m_tabs->setCurrentIndex(tab);
}

QString ConfigEditor::statusText() const { return m_status->text(); }

QString ConfigEditor::pendingText() const { return m_pending->text(); }

QString ConfigEditor::warningText() const { return m_warningText->text(); }

bool ConfigEditor::isRebootPromptShown() const { return !m_rebootPrompt->isHidden(); }

bool ConfigEditor::isWarningShown() const { return !m_warning->isHidden(); }

} // namespace reloki
