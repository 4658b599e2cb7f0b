#pragma once

#include "ConfigChecks.h"
#include "ConfigFile.h"
#include "EstimationSettings.h"
#include "ParameterSchema.h"
#include "Result.h"

#include <QObject>
#include <QString>
#include <QStringList>
#include <QUndoStack>

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace reloki {

class ParameterService;

/// Where one parameter stands between the editor and the board.
enum class ParameterSyncState : std::uint8_t {
    Synced,  ///< the value shown is the board's (offline: the file's)
    Pending, ///< edited and not written yet
    Writing, ///< sent; waiting for the board's read-back
    Failed,  ///< the last write failed (the board's reason is kept); the edit stays
};

/// Who the edited values belong to: the board's id and firmware, as its
/// board info reports them (offline: as the file says).
struct ConfigBoardIdentity {
    std::optional<std::int32_t> boardId;
    std::string firmware; ///< "1.2.0"; empty when unknown
    bool operator==(const ConfigBoardIdentity &) const = default;
};

/// One parameter value set by an edit: the name and the value shown
/// before and after.
struct ConfigChange {
    std::string name;
    ParameterValue before;
    ParameterValue after;
};

/// The board configuration editor's state, its one owner: the board's
/// values (or, offline, a file's), the user's edits on top, each
/// parameter's sync state and the undo stack of edits. Views observe it
/// through its signals; every edit is a QUndoCommand.
///
/// It never talks to a board itself: it emits requests (readAllRequested,
/// writeRequested, ...) and takes the outcomes through the board*()
/// methods. observe() routes both through the board's ParameterModel (the
/// window's way); a test can wire it to a ParameterClient directly.
class ConfigDocument : public QObject {
    Q_OBJECT
public:
    explicit ConfigDocument(QObject *parent = nullptr);

    const ParameterSchema &schema() const { return ParameterSchema::board(); }
    QUndoStack &undoStack() { return m_undo; }

    // ---- the board edited ------------------------------------------------
    /// The board's slot, or nullopt when editing offline.
    const std::optional<int> &boardSlot() const { return m_slot; }
    const ConfigBoardIdentity &identity() const { return m_identity; }
    /// Attaches to the board in `slot` (nullopt: offline). Edits are kept
    /// and become pending writes for the new board; its values are unknown
    /// until readAll(). Offline, what was shown becomes the baseline.
    void setBoard(std::optional<int> slot, const ConfigBoardIdentity &identity = {});
    void setIdentity(const ConfigBoardIdentity &identity);
    /// Whether the board's link is up; writes wait for it.
    void setConnected(bool connected);
    bool isOnline() const { return m_slot.has_value(); }
    bool isConnected() const { return m_slot && m_connected; }
    /// A read all has completed for this board.
    bool hasBoardValues() const { return m_haveBoardValues; }
    bool isReading() const { return m_reading; }

    // ---- values ------------------------------------------------------------
    /// The value shown: the edit, else the board's (or file's), else the default.
    ParameterValue value(std::string_view name) const;
    /// The board's value (offline: the file's); nullopt when not known.
    std::optional<ParameterValue> baselineValue(std::string_view name) const;
    /// Every schema parameter as shown, plus the board's unknown ones.
    ParameterValues values() const;
    /// The board's values with only the named edits applied: what the board
    /// holds once those are written.
    ParameterValues valuesWithEdits(const std::set<std::string, std::less<>> &names) const;
    ParameterSyncState state(std::string_view name) const;
    /// The board's reason for the last failed write of `name`.
    QString failureReason(std::string_view name) const;
    /// Why the last value typed for `name` was refused; empty when it was not.
    QString validationMessage(std::string_view name) const;
    bool isModifiedFromDefault(std::string_view name) const;
    /// Edits not yet verified on the board (pending, writing or failed).
    int pendingCount() const { return static_cast<int>(m_edits.size()); }
    bool hasPendingWrites() const { return !m_edits.empty(); }
    QStringList pendingNames() const;
    /// Written and verified since the last save to flash.
    bool hasUnsavedFlashWrites() const { return m_flashDirty; }
    /// The edited values as estimation settings, or why they make none
    /// (degenerate geometry, ...).
    Result<EstimationSettings> editedSettings() const;
    /// The cross-field checks (model/ConfigChecks) of the values shown.
    ConfigCheckResult checks() const { return checkConfig(values()); }

    // ---- edits: each one an undoable command -------------------------------
    /// Parses `typed` in the display unit and validates it against the
    /// schema; when refused, validationMessage() says why and nothing changes.
    bool setValueText(const std::string &name, const QString &typed);
    bool setValue(const std::string &name, const ParameterValue &value);
    /// Several values as one undo step (all validated first: none or all).
    bool setValues(const std::vector<std::pair<std::string, ParameterValue>> &values, const QString &description);
    void resetToDefault(const std::string &name);
    /// Every writable parameter to its schema default as one undo step,
    /// except board.node_id: the board's id is not a setting to lose.
    void resetAllToDefaults();
    /// Applies changes (from an undo command): sets each shown value.
    void applyChanges(const std::vector<ConfigChange> &changes, bool forward);

    // ---- the board ---------------------------------------------------------
    void readAll();
    /// Writes every pending edit (or those named), after checking that the
    /// board's configuration with them passes checkConfig() without errors
    /// (a usable geometry, ...). False, with `error`, when refused or when
    /// there is no connected board.
    bool writePending(QString *error = nullptr);
    bool write(const QStringList &names, QString *error = nullptr);
    void saveToFlash();
    void rebootBoard();

    /// Sends this document's requests to the board's model in `parameters`
    /// and takes back the answers to them alone; what the board holds after
    /// another's requests (the calibration wizard's writes) becomes the
    /// baseline through boardValuesChanged().
    void observe(ParameterService &parameters);

    // Outcomes, from the board's ParameterModel or a test's client.
    void boardReadProgress(int slot, int received, int total);
    void boardReadFinished(int slot, bool ok, const QString &error, const reloki::ParameterValues &values);
    void boardWriteFinished(int slot, const QString &name, bool ok, const QString &reason,
                            const std::optional<reloki::ParameterValue> &boardValue);
    void boardCommandFinished(int slot, const QString &request, bool ok, const QString &reason);
    /// The board in `slot` reported `changed` (whoever asked): the baseline
    /// follows, the edits stay.
    void boardValuesChanged(int slot, const reloki::ParameterValues &changed);

    // ---- files -------------------------------------------------------------
    /// The values shown as a config file, with this board's id and firmware.
    ConfigFile toFile() const;
    /// `saved` (a toFile() of earlier) is now in `path`: offline those
    /// values become the baseline (what was saved is no longer unsaved;
    /// edits made while the file was written stay); with a board the edits
    /// stay pending writes. The writing itself is the caller's, off the GUI
    /// thread.
    void markSaved(const ConfigFile &saved, const QString &path);
    /// Offline: the file becomes what is edited (baseline = its values,
    /// defaults for what it leaves out); the edits and undo history go.
    void openFileOffline(const ConfigFile &file, const QString &path);
    /// The board's values against a file (file vs board).
    ConfigDiff diffAgainstBoard(const ConfigFile &file) const;
    /// Why `file` may not be meant for this board: another board id,
    /// firmware or array kind, plus the file's own load warnings.
    QStringList fileWarnings(const ConfigFile &file) const;
    /// The file's values for `names` as one undo step, then written when a
    /// board is connected. Rows the diff does not mark Changed are skipped.
    /// Once the board has answered every row, message() says "PATH: N of M
    /// verified" (naming the rows that failed).
    bool applyFileRows(const ConfigDiff &diff, const QStringList &names, const QString &path, QString *error = nullptr);
    /// The file last opened or saved ("" when none).
    const QString &filePath() const { return m_filePath; }

signals:
    /// The value, state or validation message of one parameter changed.
    void parameterChanged(const QString &name);
    /// Everything may have changed (values read, file opened, board switched).
    void valuesReset();
    void pendingCountChanged(int count);
    void boardChanged();
    void readProgress(int received, int total);
    void readFinished(bool ok, const QString &error);
    void writeFinished(const QString &name, bool ok, const QString &reason);
    /// Verified writes of parameters that take effect after save and reboot.
    void rebootAdvised(const QStringList &names);
    void commandFinished(const QString &request, bool ok, const QString &reason);
    /// Something worth a line in the status: a refusal, an outcome.
    void message(const QString &text);

    // Requests to the board, for the window to route to the pipeline.
    void readAllRequested(int slot);
    void writeRequested(int slot, const std::string &name, const reloki::ParameterValue &value);
    void saveRequested(int slot);
    void rebootRequested(int slot);

private:
    /// Sets the shown value of `name`: an edit where it differs from the
    /// baseline, none where it does not.
    void setShown(const std::string &name, const ParameterValue &value);
    void dropEditsMatchingBaseline();
    void emitPendingCount();

    std::optional<int> m_slot;
    ConfigBoardIdentity m_identity;
    bool m_connected = false;
    bool m_haveBoardValues = false;
    bool m_reading = false;
    bool m_flashDirty = false;
    /// The board's values (offline: the file's or the defaults).
    ParameterValues m_baseline;
    ParameterValues m_edits;
    std::map<std::string, ParameterValue, std::less<>> m_writing;
    std::map<std::string, QString, std::less<>> m_failures;
    std::map<std::string, QString, std::less<>> m_validation;
    QStringList m_rebootAdvice;
    QString m_filePath;
    /// The rows of a file being written: what is still unanswered.
    struct FileWrite {
        QString path;
        std::set<std::string, std::less<>> waiting;
        int total = 0;
        QStringList failed;
    };
    std::optional<FileWrite> m_fileWrite;
    int m_lastPendingCount = 0;
    QUndoStack m_undo;
};

/// "165" for 165 deg: the value in the display unit without the unit, as
/// an editor field holds it.
QString parameterEditText(const ParameterSpec &spec, const ParameterValue &value);
/// "165 deg", "paper", "true".
QString parameterDisplayText(const ParameterSpec &spec, const ParameterValue &value);
/// parameterDisplayText for a table cell: a real to six significant
/// digits (a derived antenna position has a long exact form); the edit
/// text keeps every digit.
QString parameterCellText(const ParameterSpec &spec, const ParameterValue &value);

} // namespace reloki
