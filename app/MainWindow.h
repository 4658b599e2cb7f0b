#pragma once

#include "BenchWindow.h"
#include "BoardEstimator.h"
#include "NeighbourSelection.h"
#include "SceneNeighbours.h"
#include "SerialPortCatalog.h"
#include "StationOptions.h"
#include "StationState.h"
#include "WindowLayout.h"

#include <QByteArray>
#include <QElapsedTimer>
#include <QMainWindow>
#include <QTimer>
#include <QVariantMap>

#include <functional>
#include <map>
#include <optional>
#include <vector>

class QAction;
class QActionGroup;
class QComboBox;
class QDockWidget;
class QDoubleSpinBox;
class QLabel;
class QMenu;
class QSettings;
class QToolBar;

namespace reloki {

class ArrayGeometry;
class ArrayPairsTable;
class CalibrationWizard;
class SweepWizard;
class CovarianceMapView;
class FoxgloveDialog;
class FoxgloveServing;
class LinkCounters;
class ConfigEditor;
class ConnectionsPanel;
class PairPhaseChart;
class PipelineHost;
class RecordingController;
class ReplayController;
class SceneView;

/// What the central 3D area is built from.
enum class SceneBackend {
    OpenGl,      ///< the VTK SceneView
    Placeholder, ///< a plain widget, for platforms without usable OpenGL
                 ///< (Qt's offscreen and minimal platforms)
};

/// The station window: the 3D view in the middle, panels in docks, and the
/// File and View menus. It reads the StationState through one snapshot per
/// refresh tick (30 Hz) and hands it to every view; it asks the pipeline
/// for connections through the PipelineHost and never touches a link.
/// Layouts (geometry, dock state, camera, every view's settings) go to and
/// come from QSettings, either the remembered session or a layout file.
class MainWindow : public QMainWindow, public BenchWindow {
    Q_OBJECT
public:
    /// Version of the saveState() blob; bump when docks change incompatibly.
    static constexpr int kStateVersion = 2;
    /// Version of the layout format as a whole.
    static constexpr int kLayoutFormat = 1;
    static constexpr int kRefreshIntervalMs = 33;
    static constexpr double kDefaultTrailS = 10.0;

    /// `placeholderReason` is shown in the 3D area with the Placeholder
    /// backend and ignored otherwise.
    MainWindow(const StationOptions &options, const StationState &state, PipelineHost &pipeline, SceneBackend backend,
               const QString &placeholderReason = {}, QWidget *parent = nullptr);
    ~MainWindow() override;

    /// Shows `array` in the 3D view and the pairs panel; `source` says where
    /// it comes from (e.g. "simulated boards"). Replaced by the frame
    /// board's own array once it reports one.
    void setBoardArray(const ArrayGeometry &array, const QString &source);

    /// Writes window geometry, dock state, camera and view settings under
    /// "layout/", "window/", "scene/" and "views/" keys.
    void saveLayout(QSettings &settings) const;
    /// Applies a layout written by saveLayout(). On failure leaves the
    /// window as it was and says why in `error`.
    bool restoreLayout(const QSettings &settings, QString *error = nullptr);
    bool saveLayoutFile(const QString &path, QString *error = nullptr) const;
    bool loadLayoutFile(const QString &path, QString *error = nullptr);

    /// The 3D view, or nullptr with the Placeholder backend.
    SceneView *sceneView() const { return m_sceneView; }
    ArrayPairsTable *pairsTable() const { return m_pairsTable; }
    QDockWidget *pairsDock() const { return m_pairsDock; }
    ConnectionsPanel *connectionsPanel() const { return m_connections; }
    /// The "Board configuration" dock's editor.
    ConfigEditor *configEditor() const { return m_configEditor; }
    /// Tools > Calibrate…: the calibration wizard (modeless, hidden until asked).
    CalibrationWizard *calibrationWizard() const { return m_calibration; }
    /// Opens the calibration wizard at its first step on the selected
    /// neighbour's board (the Tools > Calibrate… action).
    void showCalibrationWizard();
    /// Tools > Sweep…: the sweep wizard (modeless, hidden until asked).
    SweepWizard *sweepWizard() const { return m_sweep; }
    /// Opens it at its first step on the selected neighbour's board.
    void showSweepWizard();
    /// Tools > Covariance maps…: the heatmap window of recorded sweeps
    /// (a window of its own, hidden until asked).
    CovarianceMapView *covarianceMapView() const { return m_covarianceMaps; }
    void showCovarianceMaps();
    /// View > Serve to Foxglove…: the dialog (hidden until asked).
    FoxgloveDialog *foxgloveDialog() const { return m_foxgloveDialog; }
    NeighbourSelection &selection() { return m_selection; }
    RecordingController *recordingController() const { return m_recording; }
    /// The replay bar's controller; nullptr unless the window runs on a recording.
    ReplayController *replayController() const { return m_replay; }
    QString connectionStatusText() const;
    /// View > Estimator: how the station estimates every RPP (saved in the layout).
    void setStationMethod(StationMethod method);
    StationMethod stationMethod() const;
    /// View > Estimator > Correction table…: read on a pool thread, then
    /// applied to every board whose array it was learned for.
    void openCorrectionTable(const QString &path);
    /// Raw or filtered tracks, ellipsoids (View menu; saved settings).
    TrackDisplay trackDisplay() const;
    /// Trail length in the 3D view (a saved setting).
    double trailSeconds() const;
    void setTrailSeconds(double seconds) override;
    /// What the window shows data from, in place of what the options say
    /// (the bench's load): the title bar says it, and the status bar.
    void setSourceDescription(const QString &description) override;
    /// The snapshot the views were last refreshed from.
    const StationSnapshot &lastSnapshot() const override { return m_snapshot; }
    QMetaObject::Connection connectRefreshed(QObject *receiver,
                                             std::function<void(qint64, qint64)> onRefreshed) override
    {
        return connect(this, &MainWindow::refreshed, receiver, std::move(onRefreshed));
    }
    QWidget &benchWidget() override { return *this; }
    int refreshIntervalMs() const override { return kRefreshIntervalMs; }
    bool showsScene3d() const override { return m_sceneView != nullptr; }
    /// Refreshes every view from a new snapshot now (the timer does this
    /// 30 times a second).
    void refreshViews();

    /// The whole window as shown, GL content included (QWidget::grab alone
    /// may miss what OpenGL drew).
    QImage grabWindowImage();
    /// Only the 3D view's framebuffer; a null image with the placeholder.
    QImage grabSceneImage();

    /// A view File > Export view as PNG offers: its menu title, the start
    /// of its file name and its picture as shown now.
    struct ExportableView {
        QString title;
        QString fileName;
        std::function<QImage()> picture;
    };
    /// The 3D view (unless it is the placeholder), the pair phases and the
    /// range and rate plots.
    std::vector<ExportableView> exportableViews();

protected:
    /// Asks before unwritten board parameter changes are lost.
    void closeEvent(QCloseEvent *event) override;

signals:
    /// After every refresh of the views: when its snapshot was taken and
    /// the host time of the newest sample in it (0: none yet). The probe
    /// `reloki-station --bench` times the window by.
    void refreshed(qint64 takenHostUs, qint64 newestSampleHostUs);
    void correctionTableApplied(const QString &path);
    void correctionTableFailed(const QString &message);

private:
    /// A view in a dock, refreshed from every snapshot, its settings saved
    /// in the layout under "views/<key>".
    struct View {
        QString key;
        std::function<void(const StationSnapshot &)> refresh;
    };

    QDockWidget *addDock(QWidget *widget, const QString &title, const QString &objectName, Qt::DockWidgetArea area);
    template <typename T>
    void addView(T *view, const QString &key);
    void createDocks();
    void createConfigEditor();
    void createSceneToolBar();
    void createMenus();
    void createEstimatorMenu(QMenu *viewMenu);
    void createRecordingAndReplay();
    void createToolsMenu();
    /// View > Serve to Foxglove… (MainWindowFoxglove.cpp), started at once with --foxglove.
    void createFoxgloveServing(QMenu *viewMenu);
    void arrangeDefaultLayout();
    /// Connections above Board health (true), or tabbed with it on a short
    /// screen, the log and the message inspector then behind the phases.
    bool arrangeLeftColumn(int chartsHeight);
    /// View > Reset layout.
    void createLayoutActions(QMenu *viewMenu);
    void resetLayout();
    void selectFirstNeighbour();
    /// The swarm frame (MainWindowSwarm.cpp): Boards are upright and the
    /// top-down map beside the frame selector, its "Swarm (in board N's
    /// frame)" entries, and the 3D view drawn from the swarm's poses.
    void createSwarmControls();
    void addSwarmFrames();
    /// The frame selector's entry of the frame shown, or -1.
    int frameIndex() const;
    void chooseFrame(int index);
    /// Turns the pipeline's swarm frame on in `boardId`'s frame (with the
    /// upright constraint as ticked), or off.
    void setSwarmReference(std::optional<std::uint16_t> boardId);
    /// The snapshot's swarm while it is in the swarm frame shown, else nullptr.
    const SwarmView *shownSwarm() const;
    /// The 3D view's boards and neighbours from the snapshot.
    void refreshScene();
    QString swarmCaption() const;
    /// The swarm frame, Boards are upright and the map in a layout
    /// ("scene/swarmReference", "scene/uprightBoards", "scene/topDownMap").
    void saveSwarmSettings(QSettings &settings) const;
    /// Whether the swarm's layout entries can be restored; before any is.
    static bool checkSwarmSettings(const QSettings &settings, QString *error);
    void restoreSwarmSettings(const QSettings &settings);
    void updateFrameBoards();
    void updateFrameArray();
    void updateStatus();
    void reportErrors();
    void connectPort(const SerialPortDescription &port);
    void promptSaveLayout();
    void promptLoadLayout();
    void showAbout();
    /// Help > Documentation and Help > Keyboard shortcuts.
    void createHelpActions(QMenu *helpMenu);
    void showDocumentation();
    void showShortcuts();

    StationOptions m_options;
    const StationState &m_state;
    PipelineHost &m_pipeline;
    NeighbourSelection m_selection;
    StationSnapshot m_snapshot;
    std::vector<View> m_views;
    WindowLayout m_layout{*this, kLayoutFormat, kStateVersion};
    QTimer m_refreshTimer;
    QTimer m_portsTimer;

    SceneView *m_sceneView = nullptr;
    ArrayPairsTable *m_pairsTable = nullptr;
    QDockWidget *m_pairsDock = nullptr;
    ConnectionsPanel *m_connections = nullptr;
    QDockWidget *m_connectionsDock = nullptr;
    QDockWidget *m_healthDock = nullptr;
    QDockWidget *m_maskedDock = nullptr;
    PairPhaseChart *m_phases = nullptr;
    QDockWidget *m_phasesDock = nullptr;
    QDockWidget *m_rangeRateDock = nullptr;
    QDockWidget *m_logDock = nullptr;
    ConfigEditor *m_configEditor = nullptr;
    QDockWidget *m_configDock = nullptr;
    QDockWidget *m_whatIfDock = nullptr;
    CalibrationWizard *m_calibration = nullptr;
    SweepWizard *m_sweep = nullptr;
    CovarianceMapView *m_covarianceMaps = nullptr;
    FoxgloveServing *m_foxglove = nullptr;
    FoxgloveDialog *m_foxgloveDialog = nullptr;
    QActionGroup *m_estimators = nullptr;
    QAction *m_noCorrection = nullptr;
    QAction *m_filteredTracks = nullptr;
    QAction *m_ellipsoids = nullptr;
    std::vector<QDockWidget *> m_docks;
    QToolBar *m_sceneToolBar = nullptr;
    QComboBox *m_frameBoard = nullptr;
    QAction *m_frameSwitch = nullptr;
    std::optional<std::uint16_t> m_swarmReference; ///< set while the swarm frame is shown
    QAction *m_uprightBoards = nullptr;
    QAction *m_topDownMap = nullptr;
    QDoubleSpinBox *m_trailSeconds = nullptr;
    QLabel *m_connectionStatus = nullptr;
    LinkCounters *m_counters = nullptr;
    QMenu *m_panelsMenu = nullptr;
    RecordingController *m_recording = nullptr;
    ReplayController *m_replay = nullptr;

    // What the frame board's array was last built from.
    std::optional<proto::BoardInfo> m_shownInfo;
    int m_shownInfoSlot = -1;
    QString m_frameBoardsKey;
    QString m_sourceDescription; ///< set by setSourceDescription; empty: from the options
    std::map<int, QString> m_reportedErrors;
    bool m_refreshing = false;
    bool m_autoSelected = false;
    // A camera read from a layout while there is no 3D view, kept so that
    // saving the layout again does not lose it.
    QByteArray m_keptCamera;
    // The docks and toolbars as arrangeDefaultLayout left them, for Reset layout.
    QByteArray m_defaultState;
};

} // namespace reloki
