#pragma once

#include "CalibrationRun.h"
#include "StationState.h"

#include <QElapsedTimer>
#include <QWizard>

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QListWidget;
class QProgressBar;
class QPushButton;
class QRadioButton;
class QSpinBox;
class QTableWidget;

namespace reloki {

class ParameterService;

/// Per-pair bias (and range offset) calibration of one board, step by
/// step: the board and neighbour and the known direction (the board's
/// sweep cell markers, or a fixed pose the user enters and confirms), the
/// number of readings and the warm-up; the capture with progress, time
/// left and cancel; the biases, the bearing error before and after on the
/// same readings and the range offset; then writing them (each verified by
/// read-back, the outcome per parameter) and saving to flash.
///
/// A QWizard rather than a dock: the steps only make sense in order (no
/// results before a capture, no write before results), which Back/Next
/// enforce, and a modeless dialog leaves the window's docks and layout as
/// they are while the live views keep running beside it.
///
/// Like the configuration editor it never talks to a board: it emits
/// requests (startRequested, writeRequested, ...) that the window routes
/// to the pipeline (observe() the parameter ones), and the outcomes come
/// back through the on*() methods.
class CalibrationWizard : public QWizard {
    Q_OBJECT
public:
    enum PageId { SetupPage, CapturePage, ResultsPage };
    enum class Capture { Idle, Running, Complete, Failed, Cancelled };
    enum BiasColumn { PairColumn, NowColumn, CalibratedColumn, ChangeColumn, BiasColumnCount };
    static constexpr int kDefaultReadings = 200;
    static constexpr int kDefaultWarmUp = 10;

    /// objectNames: "calibrationWizard"; setup: "calibrationBoard",
    /// "calibrationNeighbour", "calibrationFromSweep", "calibrationFixedPose",
    /// "calibrationAzimuth", "calibrationElevation", "calibrationUseDistance",
    /// "calibrationDistance", "calibrationPoseConfirmed", "calibrationReadings",
    /// "calibrationWarmUp"; capture: "calibrationProgress",
    /// "calibrationCounts", "calibrationTimeLeft", "calibrationCaptureStatus",
    /// "calibrationCancelCapture"; results: "calibrationBiasTable",
    /// "calibrationErrorBefore", "calibrationErrorAfter", "calibrationRange",
    /// "calibrationWrite", "calibrationWriteOutcomes", "calibrationWriteStatus",
    /// "calibrationSave", "calibrationSaveStatus".
    explicit CalibrationWizard(QWidget *parent = nullptr);

    /// Follows the boards and neighbours of the snapshot (the pickers).
    void refresh(const StationSnapshot &snapshot);
    /// Picks the board (and neighbour, nullopt: the first heard).
    void selectBoard(int slot, std::optional<std::uint16_t> neighbour = std::nullopt);
    std::optional<int> selectedSlot() const;

    /// Sends the wizard's writes and save to the board's model in
    /// `parameters` and takes back the answers to them alone.
    void observe(ParameterService &parameters);

    // Outcomes, from the pipeline (CalibrationService's signals and the
    // board's ParameterModel).
    void onProgress(const reloki::CalibrationProgress &progress);
    void onFinished(int slot, const reloki::CalibrationResult &result);
    void onFailed(int slot, const QString &reason);
    void onParameterWritten(int slot, const QString &name, bool ok, const QString &reason,
                            const std::optional<reloki::ParameterValue> &boardValue);
    void onCommandFinished(int slot, const QString &request, bool ok, const QString &reason);

    Capture captureState() const { return m_capture; }
    /// The last capture's result, once complete.
    const std::optional<CalibrationResult> &result() const { return m_result; }
    /// What the capture page says (counts, or why it stopped).
    QString captureStatusText() const;
    /// The values being written or written, and each one's outcome so far
    /// (nullopt: waiting for the read-back).
    const std::vector<std::pair<std::string, ParameterValue>> &writes() const { return m_writes; }
    std::optional<bool> writeOutcome(const std::string &name) const;
    /// Every write has an outcome and all were verified.
    bool allWritesVerified() const;
    bool writesFinished() const;
    QString writeStatusText() const;
    QString saveStatusText() const;

    /// Ends a running capture (as the Cancel buttons do); nothing is written.
    void cancelCapture();

signals:
    void startRequested(int slot, const reloki::CalibrationCollectorOptions &options);
    void cancelRequested();
    void writeRequested(int slot, const std::string &name, const reloki::ParameterValue &value);
    void saveRequested(int slot);

protected:
    void reject() override;

private:
    QWizardPage *createSetupPage();
    QWizardPage *createCapturePage();
    QWizardPage *createResultsPage();
    CalibrationCollectorOptions collectorOptions() const;
    bool setupComplete() const;
    void updateNeighbours();
    void startCapture();
    void showResult();
    void writeBiases();
    void updateWriteStatus();
    void setCaptureStatus(const QString &text);
    void completeChanged();

    // Setup.
    QComboBox *m_board = nullptr;
    QComboBox *m_neighbour = nullptr;
    QRadioButton *m_fromSweep = nullptr;
    QRadioButton *m_fixedPose = nullptr;
    QDoubleSpinBox *m_azimuth = nullptr;
    QDoubleSpinBox *m_elevation = nullptr;
    QCheckBox *m_useDistance = nullptr;
    QDoubleSpinBox *m_distance = nullptr;
    QCheckBox *m_poseConfirmed = nullptr;
    QSpinBox *m_readings = nullptr;
    QSpinBox *m_warmUp = nullptr;
    // Capture.
    QProgressBar *m_progress = nullptr;
    QLabel *m_counts = nullptr;
    QLabel *m_timeLeft = nullptr;
    QLabel *m_captureStatus = nullptr;
    QPushButton *m_cancelCapture = nullptr;
    // Results.
    QTableWidget *m_biasTable = nullptr;
    QLabel *m_errorBefore = nullptr;
    QLabel *m_errorAfter = nullptr;
    QLabel *m_range = nullptr;
    QPushButton *m_write = nullptr;
    QListWidget *m_writeOutcomes = nullptr;
    QLabel *m_writeStatus = nullptr;
    QPushButton *m_save = nullptr;
    QLabel *m_saveStatus = nullptr;

    /// (slot, neighbour id) of every neighbour in the last snapshot.
    std::vector<std::pair<int, std::uint16_t>> m_heard;
    Capture m_capture = Capture::Idle;
    int m_captureSlot = -1;
    QElapsedTimer m_captureClock;
    std::optional<CalibrationResult> m_result;
    std::vector<std::pair<std::string, ParameterValue>> m_writes;
    std::map<std::string, bool, std::less<>> m_outcomeByName;
    bool m_saving = false;
    QString m_boardsKey;
    QString m_neighboursKey;
};

} // namespace reloki
