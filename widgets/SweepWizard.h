#pragma once

#include "StationState.h"
#include "SweepRun.h"

#include <QWizard>

#include <cstdint>
#include <map>
#include <optional>
#include <utility>
#include <vector>

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QRadioButton;
class QSpinBox;

namespace reloki {

/// A pan/tilt sweep of one board, the covariance map's experiment, step by
/// step: the board and the source (the neighbour on the rig, whose readings
/// alone the cells take), how the rig is set (by hand, cell by cell, or by the
/// board itself, whose cell markers it follows), the grid (the paper's by
/// default, editable) and the session file the sweep lives in (a new one,
/// or one to resume); then cell by cell the next cell, the capture of its
/// readings with progress and the time left, pause and resume, and redo of
/// a cell; then the finished file, ready for Tools > Covariance maps.
///
/// Like the calibration wizard it never talks to a board or a file itself:
/// it emits requests (startRequested, captureRequested, ...) that the
/// window routes to the pipeline, and the sweep's progress comes back
/// through onProgress(). Closing it mid-sweep closes the file with every
/// reading so far: Resume picks the sweep up from it.
class SweepWizard : public QWizard {
    Q_OBJECT
public:
    enum PageId { SetupPage, CapturePage, DonePage };
    enum class Run { Idle, Starting, Running, Stopped, Failed };

    /// objectNames: "sweepWizard"; setup: "sweepBoard", "sweepSource", "sweepManualRig",
    /// "sweepBoardMarkers", "sweepGridPreset", "sweepPanMin", "sweepPanMax",
    /// "sweepPanStep", "sweepTiltMin", "sweepTiltMax", "sweepTiltStep",
    /// "sweepRangeMin", "sweepRangeMax", "sweepRangeStep", "sweepReadings",
    /// "sweepCells", "sweepFile", "sweepBrowse", "sweepResume",
    /// "sweepSetupProblem"; capture: "sweepCellText", "sweepInstruction",
    /// "sweepCellProgress", "sweepOverallProgress", "sweepTimeLeft",
    /// "sweepCellChoice", "sweepCapture", "sweepRedoPrevious", "sweepPause",
    /// "sweepRebootBoard", "sweepSourceText", "sweepStatus"; done:
    /// "sweepSummary", "sweepOpenMap".
    explicit SweepWizard(QWidget *parent = nullptr);

    /// Follows the boards of the snapshot and the neighbours they hear (the pickers).
    void refresh(const StationSnapshot &snapshot);
    /// Picks the board, and the neighbour as its source when it hears it
    /// (nullopt: the source stays, or the first the board hears).
    void selectBoard(int slot, std::optional<std::uint16_t> neighbour = std::nullopt);
    std::optional<int> selectedSlot() const;
    /// The board and neighbour picked (nullopt: no board id or no neighbour heard yet).
    std::optional<SweepSource> selectedSource() const;
    /// The grid the setup page describes (nullopt: the page has a problem).
    std::optional<SweepGrid> grid() const;
    void setGrid(const SweepGrid &grid);
    void setFilePath(const QString &path);

    // From the pipeline (PipelineHost's signals).
    void onProgress(const reloki::SweepProgress &progress);
    void onFailed(const QString &reason);
    void onStopped(const QString &path);

    Run run() const { return m_run; }
    /// The last progress (empty before the sweep started).
    const std::optional<SweepProgress> &progress() const { return m_progress; }
    QString statusText() const;
    /// The cell Capture would capture now.
    std::optional<std::uint32_t> cellToCapture() const;

    // The capture page's buttons, for scripts and tests.
    void capture();
    void redoPrevious();
    /// Pause ends the cell's capture; Resume captures the cell again.
    void togglePause();
    /// Cancel or closing mid-sweep: the file is closed with what it holds.
    void reject() override;

signals:
    void startRequested(const reloki::SweepRunOptions &options);
    void captureRequested(std::uint32_t cell);
    void pauseRequested();
    /// Following the board: reboot it (a rig that homes at boot, as the
    /// simulated one does, starts its sweep again).
    void rebootRequested(int slot);
    void stopRequested();
    /// The done page's "Show covariance map".
    void openMapRequested(const QString &path);

private:
    QWizardPage *createSetupPage();
    void connectSetupPage(QWizardPage *page);
    QWizardPage *createCapturePage();
    QWizardPage *createDonePage();
    /// The setup page's grid as typed, usable or not.
    SweepGrid editedGrid() const;
    /// The grid picker names the preset the boxes hold, or Custom.
    void syncPreset();
    bool setupComplete() const;
    QString setupProblem() const;
    void updateSetup();
    /// The source picker lists the neighbours the chosen board hears.
    void updateSources();
    void startSweep();
    void stopSweep();
    void showProgress();
    QString cellText(std::uint32_t cell) const;
    /// "neighbour 2 as board 3 hears it", or every neighbour's (a file's
    /// sweep recorded before its source was).
    QString sourceText(const std::optional<SweepSource> &source) const;

    // Setup.
    QComboBox *m_board = nullptr;
    QComboBox *m_source = nullptr;
    QRadioButton *m_manualRig = nullptr;
    QRadioButton *m_boardMarkers = nullptr;
    QComboBox *m_preset = nullptr;
    QDoubleSpinBox *m_panMin = nullptr, *m_panMax = nullptr, *m_panStep = nullptr;
    QDoubleSpinBox *m_tiltMin = nullptr, *m_tiltMax = nullptr, *m_tiltStep = nullptr;
    QDoubleSpinBox *m_rangeMin = nullptr, *m_rangeMax = nullptr, *m_rangeStep = nullptr;
    QSpinBox *m_readings = nullptr;
    QLabel *m_cells = nullptr;
    QLineEdit *m_file = nullptr;
    QPushButton *m_browse = nullptr;
    QRadioButton *m_newFile = nullptr;
    QRadioButton *m_resume = nullptr;
    QLabel *m_setupProblem = nullptr;
    // Capture.
    QLabel *m_cellText = nullptr;
    QLabel *m_instruction = nullptr;
    QProgressBar *m_cellProgress = nullptr;
    QProgressBar *m_overallProgress = nullptr;
    QLabel *m_timeLeft = nullptr;
    QSpinBox *m_cellChoice = nullptr;
    QPushButton *m_capture = nullptr;
    QPushButton *m_redoPrevious = nullptr;
    QPushButton *m_pause = nullptr;
    QPushButton *m_reboot = nullptr;
    QLabel *m_sourceText = nullptr;
    QLabel *m_status = nullptr;
    // Done.
    QLabel *m_summary = nullptr;
    QPushButton *m_openMap = nullptr;

    Run m_run = Run::Idle;
    std::optional<SweepProgress> m_progress;
    /// The cell captured last (Redo previous).
    std::optional<std::uint32_t> m_lastCaptured;
    /// The user picked the cell to capture; else it follows the next incomplete one.
    bool m_cellChosen = false;
    QString m_path;
    QString m_boardsKey;
    /// (slot, neighbour id) of every neighbour in the last snapshot, and
    /// each slot's board id where known.
    std::vector<std::pair<int, std::uint16_t>> m_heard;
    std::map<int, std::uint16_t> m_boardIds;
    QString m_sourcesKey;
};

} // namespace reloki
