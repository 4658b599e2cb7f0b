#pragma once

#include "ConfigDocument.h"
#include "NeighbourSelection.h"
#include "StationState.h"

#include <QPointer>
#include <QVariantMap>
#include <QWidget>

#include <optional>

class QAction;
class QCheckBox;
class QComboBox;
class QFrame;
class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QTabWidget;
class QTreeView;

namespace reloki {

class ConfigDiffDialog;
class ConfigFilterModel;
class ConfigTreeModel;
class GeometryEditor;

/// The board configuration editor (the "Board configuration" dock): the
/// parameters of one board, grouped, searchable and filterable to those
/// modified from their default, with the default beside each value, a
/// state per parameter and inline validation; read all with progress,
/// write (verified by read-back), an explicit save to flash, a reboot
/// prompt for parameters that need one, reset one or all, undo and redo;
/// config files with a diff before anything is written; the geometry
/// editor. With no board it edits a file offline.
///
/// It owns its ConfigDocument; the window routes the document's requests
/// to the pipeline and its outcomes back (see ConfigDocument). Dialogs
/// that ask (reset, reboot, losing pending writes) are QMessageBoxes with
/// objectNames, so tests can answer them; the diff is non-modal.
class ConfigEditor : public QWidget {
    Q_OBJECT
public:
    /// objectNames: "configEditor", "configBoard" (board picker),
    /// "configSearch", "configModifiedOnly", "configPendingOnly", "configReadProgress",
    /// "configPending", "configTree", "configDetails", "configStatus",
    /// "configTabs", "configRebootPrompt" (with "configRebootNow",
    /// "configRebootLater"), "configWarning" ("configWarningText");
    /// actions "configReadAllAction", "configWriteAction",
    /// "configSaveFlashAction", "configRebootAction", "configUndoAction",
    /// "configRedoAction", "configResetAction", "configResetAllAction",
    /// "configOpenFileAction", "configSaveFileAction"; message boxes
    /// "configPendingWarning", "configResetConfirm", "configRebootConfirm",
    /// "configDiscardConfirm".
    explicit ConfigEditor(NeighbourSelection &selection, QWidget *parent = nullptr);
    ~ConfigEditor() override;

    ConfigDocument &document() { return m_document; }
    ConfigTreeModel *model() const { return m_model; }
    ConfigFilterModel *filterModel() const { return m_filter; }
    QTreeView *tree() const { return m_tree; }
    GeometryEditor *geometryEditor() const { return m_geometry; }
    /// The diff of the file being opened, while it is shown.
    ConfigDiffDialog *diffDialog() const;

    /// Follows the boards of the snapshot: the picker, the edited board's
    /// identity and link state (a first connected board is edited and read
    /// at once; a disconnect with writes pending is warned about).
    void refresh(const StationSnapshot &snapshot);
    QVariantMap saveSettings() const;
    void restoreSettings(const QVariantMap &settings);

    /// Edits the board in `slot`, or a file offline (nullopt), as the
    /// picker does. Edits are kept as pending writes for the new board.
    void selectBoard(std::optional<int> slot);
    /// Selects `name` in the tree (clearing a filter that hides it).
    void selectParameter(const QString &name);
    /// The parameter selected in the tree ("" when none).
    QString selectedParameter() const;

    /// Files, without a dialog. The file is read or written on a pool
    /// thread (no disk I/O on the GUI thread); fileOpened or fileSaved
    /// follows. With a board, opening shows the diff (file vs board) and
    /// writes nothing by itself; offline the file is opened for editing. A
    /// failure puts the reason in the warning banner.
    void openFile(const QString &path);
    void saveFile(const QString &path);
    /// The same behind a file dialog (the toolbar and File menu entries).
    void promptOpenFile();
    void promptSaveFile();
    /// What Save file offers: "board-ID-DATE.json" (the edited board's id,
    /// today's date) in the folder of the file last used, else Documents.
    QString suggestedFileName() const;

    /// Asks before pending writes are lost (closing the window,
    /// disconnecting the board): true when there are none or the user
    /// chooses to discard them.
    bool confirmDiscardPending(const QString &action);
    /// confirmDiscardPending() when `slot` is the edited board.
    bool confirmBoardDisconnect(int slot);

    QString statusText() const;
    QString pendingText() const;
    QString warningText() const;
    bool isRebootPromptShown() const;
    bool isWarningShown() const;

signals:
    void fileOpened(const QString &path, bool ok);
    void fileSaved(const QString &path, bool ok);

private:
    /// openFile's second half, on the GUI thread with the file read.
    bool openLoadedFile(const Result<ConfigFile> &file, const QString &path);
    // The constructor's parts, in order.
    void configureWidgets();
    void createActions();
    void layOut();
    void createBanners();
    void connectControls();
    void connectDocument();
    void updateBoardPicker(const StationSnapshot &snapshot);
    void followEditedBoard(const StationSnapshot &snapshot);
    void updateActions();
    void updatePendingIndicator();
    void updateDetails();
    void showWarning(const QString &text);
    void showRebootPrompt(const QStringList &names);
    void resetSelected();
    void resetAll();
    void rebootWithConfirmation();
    void write();
    void openDiff(const ConfigFile &file, const QString &path);
    bool ask(const QString &objectName, const QString &title, const QString &text);

    NeighbourSelection &m_selection;
    ConfigDocument m_document;
    ConfigTreeModel *m_model;
    ConfigFilterModel *m_filter;
    QComboBox *m_board;
    QLineEdit *m_search;
    QCheckBox *m_modifiedOnly;
    QCheckBox *m_pendingOnly;
    QProgressBar *m_progress;
    QLabel *m_pending;
    QFrame *m_rebootPrompt;
    QLabel *m_rebootText;
    QFrame *m_warning;
    QLabel *m_warningText;
    QTabWidget *m_tabs;
    QTreeView *m_tree;
    QLabel *m_details;
    QLabel *m_status;
    GeometryEditor *m_geometry;
    QPointer<ConfigDiffDialog> m_diffDialog;

    QAction *m_readAll = nullptr;
    QAction *m_write = nullptr;
    QAction *m_saveFlash = nullptr;
    QAction *m_reboot = nullptr;
    QAction *m_undo = nullptr;
    QAction *m_redo = nullptr;
    QAction *m_reset = nullptr;
    QAction *m_resetAll = nullptr;
    QAction *m_openFile = nullptr;
    QAction *m_saveFile = nullptr;

    QString m_boardsKey;
    bool m_userPickedBoard = false;
    bool m_wasConnected = false;
    bool m_warnedDisconnect = false;
    /// The edited board is away: what the indicator says instead of "Synced".
    QString m_awayText;
    /// The banner says why a write was refused: it goes once the edits
    /// change (undo, redo) or a write succeeds.
    bool m_warningIsWriteRefusal = false;
};

} // namespace reloki
