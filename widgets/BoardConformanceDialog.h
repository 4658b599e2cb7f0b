#pragma once

#include "Conformance.h"
#include "StationState.h"

#include <QDialog>
#include <QString>

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

class QCheckBox;
class QComboBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTableWidget;

namespace reloki {

class ConformanceService;

/// Tools > Board conformance…: `reloki conform` in the window. Checks a
/// board the station is connected to against the numbered requirements of
/// docs/protocol.md while its live session goes on (ConformanceService
/// runs the suite off the GUI thread): progress by stage, then one row per
/// requirement with pass or fail and what the board did. It only reads
/// unless "Allow writes" is ticked, off by default: then it also sets,
/// saves, resets and reboots, and puts every parameter back afterwards.
class BoardConformanceDialog : public QDialog {
    Q_OBJECT
public:
    enum Column { RequirementColumn, ResultColumn, SeenColumn, ColumnCount };

    /// objectNames: "boardConformanceDialog", "conformanceBoard",
    /// "conformanceListen", "conformanceAllowWrites", "conformanceRun",
    /// "conformanceStop", "conformanceProgress", "conformanceStage",
    /// "conformanceReport", "conformanceStatus".
    explicit BoardConformanceDialog(ConformanceService &service, QWidget *parent = nullptr);

    /// Raises the dialog when open; otherwise shows it on `snapshot`'s
    /// boards with `slot` chosen (the selected neighbour's board).
    void showFor(const StationSnapshot &snapshot, std::optional<int> slot);
    /// Follows the boards of the snapshot (the picker).
    void refresh(const StationSnapshot &snapshot);
    void selectBoard(int slot);
    std::optional<int> selectedSlot() const;
    bool isRunning() const { return m_running; }

protected:
    /// Closing stops a running check (its writes are put back).
    void reject() override;

private:
    void run();
    void onStage(int slot, int stage);
    void onFinished(int slot, const std::vector<reloki::RequirementResult> &results);
    void onFailed(int slot, const QString &reason);
    void setRow(int row, const QString &result, const QString &seen);
    void setRunning(bool running);
    /// "Board 3", as the station names a board.
    QString boardName() const;

    ConformanceService &m_service;
    QComboBox *m_board = nullptr;
    QSpinBox *m_listen = nullptr;
    QCheckBox *m_allowWrites = nullptr;
    QPushButton *m_run = nullptr;
    QPushButton *m_stop = nullptr;
    QProgressBar *m_progress = nullptr;
    QLabel *m_stage = nullptr;
    QTableWidget *m_report = nullptr;
    QLabel *m_status = nullptr;

    QString m_boardsKey;
    std::map<int, std::uint16_t> m_boardIds; ///< slot -> board id, of the boards listed
    bool m_running = false;
    int m_runSlot = -1;
    std::uint16_t m_runBoardId = 0;
    std::vector<ConformanceStage> m_stages; ///< of the running check
};

} // namespace reloki
