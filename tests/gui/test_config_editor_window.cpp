// The board configuration editor in the station window (label gl, a real
// X server): against the in-process simulated boards through the
// PipelineHost it reads all with progress, writes with read-back (the
// board's own echo follows), saves to flash, applies only the checked rows
// of a file's diff and previews a lowered threshold on the live masked
// rows; against a fake board in the pipeline thread a nack and a silent
// board show as failed with the reason; closing or disconnecting with
// writes pending asks first; the geometry preview draws the edited array.

#include "BoardSession.h"
#include "ConfigDiffDialog.h"
#include "ConfigEditor.h"
#include "ConfigEditorSupport.h"
#include "ConfigFilterModel.h"
#include "ConfigTreeModel.h"
#include "ConnectionsPanel.h"
#include "FakeLink.h"
#include "FrameDecoder.h"
#include "GeometryEditor.h"
#include "MainWindow.h"
#include "PipelineHost.h"
#include "SceneView.h"
#include "SimLink.h"
#include "SimProcess.h"
#include "StationSamples.h"
#include "StationState.h"
#include "WhatIfView.h"

#include <QAction>
#include <QCheckBox>
#include <QDate>
#include <QDockWidget>
#include <QFileInfo>
#include <QLabel>
#include <QToolBar>
#include <QTreeView>
#include <QFile>
#include <QPushButton>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>

#include <functional>
#include <memory>

using namespace reloki;
using reloki::test::answerMessageBox;

namespace {

constexpr const char *kThreshold = "pdoa.threshold_deg";
constexpr int kBoardTimeoutMs = 20000;

/// A board behind a FakeLink that lives in the pipeline thread: it answers
/// the handshake and reads with the schema's defaults (board id 7), keeps
/// the link alive with health reports, acknowledges and echoes sets, except
/// that it refuses pdoa.threshold_deg with a flash error and never answers
/// for filter.lowpass_alpha.
class RefusingBoard : public QObject {
public:
    explicit RefusingBoard(test::FakeLink &link) : QObject(&link), m_link(link)
    {
        for (const ParameterSpec &spec : ParameterSchema::board().parameters())
            m_values.emplace_back(spec.name, spec.defaultValue);
        m_values[0].second = std::int32_t{7};
        connect(&m_poll, &QTimer::timeout, this, &RefusingBoard::poll);
        m_poll.start(5);
        connect(&m_health, &QTimer::timeout, this, [this] { reply(proto::Health{}); });
        m_health.start(300);
    }

private:
    void poll()
    {
        while (m_consumed < m_link.written.size()) {
            const QByteArray bytes = m_link.written[m_consumed++];
            m_decoder.feed(
                std::span(reinterpret_cast<const std::uint8_t *>(bytes.constData()), std::size_t(bytes.size())),
                [this](proto::DecodedFrame &&frame) { answer(frame); });
        }
    }
    void reply(const proto::Message &message) { m_link.deliver(message, m_seq++, m_timeUs += 1000); }
    proto::ParamValue valueAt(std::size_t index) const
    {
        return proto::ParamValue{std::uint16_t(index), std::uint16_t(m_values.size()), m_values[index].first,
                                 m_values[index].second};
    }
    void answer(const proto::DecodedFrame &frame)
    {
        const auto type = static_cast<std::uint8_t>(frame.type);
        if (std::holds_alternative<proto::BoardInfoRequest>(frame.message)) {
            reply(test::rtaBoardInfo(7));
        } else if (std::holds_alternative<proto::ParamListRequest>(frame.message)) {
            for (std::size_t i = 0; i < m_values.size(); ++i)
                reply(valueAt(i));
        } else if (const auto *get = std::get_if<proto::ParamGet>(&frame.message)) {
            for (std::size_t i = 0; i < m_values.size(); ++i) {
                if (m_values[i].first == get->name)
                    reply(valueAt(i));
            }
        } else if (const auto *set = std::get_if<proto::ParamSet>(&frame.message)) {
            if (set->name == kThreshold) {
                reply(proto::Ack{type, frame.seq, proto::AckCode::FlashError, "flash write failed"});
                return;
            }
            if (set->name == "filter.lowpass_alpha")
                return; // a board that has stopped listening
            for (std::size_t i = 0; i < m_values.size(); ++i) {
                if (m_values[i].first == set->name) {
                    m_values[i].second = set->value;
                    reply(proto::Ack{type, frame.seq, proto::AckCode::Ok, ""});
                    reply(valueAt(i));
                }
            }
        }
    }

    test::FakeLink &m_link;
    std::vector<std::pair<std::string, ParameterValue>> m_values;
    proto::FrameDecoder m_decoder;
    QTimer m_poll;
    QTimer m_health;
    qsizetype m_consumed = 0;
    std::uint16_t m_seq = 1;
    std::uint64_t m_timeUs = 1000;
};

void addSimulatedBoards(PipelineHost &pipeline, std::initializer_list<std::uint16_t> ids)
{
    sim::SimLinkSettings settings;
    for (std::uint16_t id : ids) {
        settings.boardId = id;
        pipeline.addSimulatedBoard(settings);
    }
}

void addRefusingBoard(PipelineHost &pipeline)
{
    pipeline.addLink([] {
        auto link = std::make_unique<test::FakeLink>();
        new RefusingBoard(*link);
        return link;
    });
}

/// The window with its own state and pipeline, as station_main composes them.
struct Station {
    StationState state;
    PipelineHost pipeline{state};
    std::unique_ptr<MainWindow> window;
    ConfigEditor *editor = nullptr;

    explicit Station(const std::function<void(PipelineHost &)> &addBoards)
    {
        addBoards(pipeline);
        window = std::make_unique<MainWindow>(StationOptions{}, state, pipeline, SceneBackend::OpenGl);
        editor = window->configEditor();
        window->show();
    }
    ~Station()
    {
        window.reset();
        pipeline.shutdown();
    }
    ConfigDocument &document() { return editor->document(); }
    double boardThresholdDeg() const
    {
        for (const BoardView &board : window->lastSnapshot().boards) {
            if (board.slot == 0)
                return board.thresholdDeg;
        }
        return 0.0;
    }
};

/// A row the station uses now and the preview masks by the edited threshold.
bool previewMasksAUsedRow(const WhatIfView &whatIf)
{
    if (!whatIf.liveEstimate() || !whatIf.editedEstimate())
        return false;
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        if (whatIf.liveEstimate()->rows[pair].state == RowState::Used &&
            whatIf.editedEstimate()->rows[pair].state == RowState::MaskedThreshold)
            return true;
    }
    return false;
}

bool hasUsedRowAbove(const WhatIfView &whatIf, double thresholdDeg)
{
    if (!whatIf.liveEstimate())
        return false;
    for (const PairRow &row : whatIf.liveEstimate()->rows) {
        if (row.state == RowState::Used && std::abs(radToDeg(row.phaseDifferenceRad)) > thresholdDeg)
            return true;
    }
    return false;
}

} // namespace

class TestConfigEditorWindow : public QObject {
    Q_OBJECT
private slots:
    void initTestCase();
    void readsWritesAndSavesThroughThePipeline();
    void setSaveRebootAndResetABoardOnAPseudoTerminal();
    void whatIfPreviewsALoweredThresholdOnTheLiveRows();
    void nackAndSilenceShowAsFailedWithTheReason();
    void fileDiffWritesOnlyTheCheckedRowsToTheBoard();
    void closingOrDisconnectingWithPendingWritesAsksFirst();
    void geometryPreviewDrawsTheEditedArray();
    void refusedGeometryWriteLeavesNoStaleBannerOnALaptopScreen();
    void pendingFilterStepsAndFileSuggestion();

private:
    QTemporaryDir m_dir;
};

void TestConfigEditorWindow::initTestCase()
{
    QString reason;
    QVERIFY2(SceneView::isSupported(&reason), qPrintable(reason));
    QVERIFY(m_dir.isValid());
}

void TestConfigEditorWindow::readsWritesAndSavesThroughThePipeline()
{
    Station station([](PipelineHost &pipeline) { addSimulatedBoards(pipeline, {3}); });
    ConfigDocument &document = station.document();
    QSignalSpy progress(&document, &ConfigDocument::readProgress);
    // The first connected board is edited and read at once.
    QTRY_VERIFY_WITH_TIMEOUT(document.hasBoardValues(), kBoardTimeoutMs);
    QCOMPARE(document.boardSlot(), std::optional<int>(0));
    QCOMPARE(document.identity().boardId, std::optional<std::int32_t>(3));
    QVERIFY(progress.count() >= 2);
    QCOMPARE(progress.last().at(0).toInt(), int(ParameterSchema::board().size()));
    QCOMPARE(progress.last().at(1).toInt(), int(ParameterSchema::board().size()));
    QCOMPARE(std::get<std::int32_t>(*document.baselineValue("board.node_id")), 3);
    QTRY_COMPARE_WITH_TIMEOUT(station.boardThresholdDeg(), 165.0, kBoardTimeoutMs);

    QVERIFY(document.setValueText(kThreshold, QStringLiteral("150")));
    QCOMPARE(document.state(kThreshold), ParameterSyncState::Pending);
    station.editor->findChild<QAction *>(QStringLiteral("configWriteAction"))->trigger();
    QTRY_COMPARE_WITH_TIMEOUT(document.state(kThreshold), ParameterSyncState::Synced, kBoardTimeoutMs);
    QCOMPARE(std::get<double>(*document.baselineValue(kThreshold)), 150.0);
    // The board took it: its echo reaches the station's recomputation.
    QTRY_COMPARE_WITH_TIMEOUT(station.boardThresholdDeg(), 150.0, kBoardTimeoutMs);
    QVERIFY(station.editor->pendingText().contains(QStringLiteral("not saved to flash")));

    QSignalSpy commands(&document, &ConfigDocument::commandFinished);
    station.editor->findChild<QAction *>(QStringLiteral("configSaveFlashAction"))->trigger();
    QTRY_COMPARE_WITH_TIMEOUT(commands.count(), 1, kBoardTimeoutMs);
    QCOMPARE(commands.at(0).at(0).toString(), QStringLiteral("param_save"));
    QVERIFY2(commands.at(0).at(1).toBool(), qPrintable(commands.at(0).at(2).toString()));
    QCOMPARE(station.editor->pendingText(), QStringLiteral("\u2713 Synced"));
}

void TestConfigEditorWindow::setSaveRebootAndResetABoardOnAPseudoTerminal()
{
    // The simulated board behind a real pseudo-terminal (`reloki sim
    // --pty`), reached through the station's serial link as a board on USB.
    test::SimProcess sim(
        {QStringLiteral("--seed"), QStringLiteral("21"), QStringLiteral("--duration"), QStringLiteral("240")});
    QVERIFY2(!sim.path().isEmpty(), qPrintable(sim.firstLine()));
    Station station([&sim](PipelineHost &pipeline) {
        SerialLinkSettings settings;
        settings.portName = sim.path();
        pipeline.addSerialBoard(settings);
    });
    ConfigDocument &document = station.document();
    QTRY_VERIFY_WITH_TIMEOUT(document.hasBoardValues(), kBoardTimeoutMs);
    QCOMPARE(std::get<double>(*document.baselineValue(kThreshold)), 165.0);
    const auto trigger = [&station](const char *action) {
        station.editor->findChild<QAction *>(QLatin1String(action))->trigger();
    };

    // Set: written, then verified by read-back.
    QVERIFY(document.setValueText(kThreshold, QStringLiteral("140")));
    trigger("configWriteAction");
    QTRY_COMPARE_WITH_TIMEOUT(document.state(kThreshold), ParameterSyncState::Synced, kBoardTimeoutMs);
    QCOMPARE(std::get<double>(*document.baselineValue(kThreshold)), 140.0);

    // Save to flash, then reboot: the board comes back on its flash with
    // the saved value, and the editor reads it again.
    QSignalSpy commands(&document, &ConfigDocument::commandFinished);
    trigger("configSaveFlashAction");
    QTRY_COMPARE_WITH_TIMEOUT(commands.count(), 1, kBoardTimeoutMs);
    QCOMPARE(commands.at(0).at(0).toString(), QStringLiteral("param_save"));
    QVERIFY2(commands.at(0).at(1).toBool(), qPrintable(commands.at(0).at(2).toString()));
    QSignalSpy reads(&document, &ConfigDocument::readFinished);
    test::answerMessageBox(QStringLiteral("configRebootConfirm"), QMessageBox::Yes);
    trigger("configRebootAction");
    QTRY_COMPARE_WITH_TIMEOUT(commands.count(), 2, kBoardTimeoutMs);
    QCOMPARE(commands.at(1).at(0).toString(), QStringLiteral("reboot"));
    QVERIFY2(commands.at(1).at(1).toBool(), qPrintable(commands.at(1).at(2).toString()));
    QTRY_VERIFY_WITH_TIMEOUT(!reads.isEmpty(), kBoardTimeoutMs);
    QVERIFY2(reads.last().at(0).toBool(), qPrintable(reads.last().at(1).toString()));
    QCOMPARE(std::get<double>(*document.baselineValue(kThreshold)), 140.0);

    // Reset: the default again, once confirmed, written and verified.
    station.editor->selectParameter(QString::fromLatin1(kThreshold));
    test::answerMessageBox(QStringLiteral("configResetConfirm"), QMessageBox::Yes);
    trigger("configResetAction");
    QTRY_COMPARE_WITH_TIMEOUT(document.state(kThreshold), ParameterSyncState::Pending, 10000);
    trigger("configWriteAction");
    QTRY_COMPARE_WITH_TIMEOUT(document.state(kThreshold), ParameterSyncState::Synced, kBoardTimeoutMs);
    QCOMPARE(std::get<double>(*document.baselineValue(kThreshold)), 165.0);
}

void TestConfigEditorWindow::whatIfPreviewsALoweredThresholdOnTheLiveRows()
{
    Station station([](PipelineHost &pipeline) { addSimulatedBoards(pipeline, {3, 1, 2}); });
    ConfigDocument &document = station.document();
    auto *whatIf = station.window->findChild<WhatIfView *>(QStringLiteral("whatIfView"));
    QVERIFY(whatIf);
    QTRY_VERIFY_WITH_TIMEOUT(document.hasBoardValues(), kBoardTimeoutMs);
    station.window->selection().select(NeighbourKey{0, 1});
    // Wait for an RPP that has a row the station uses above 95 deg.
    QTRY_VERIFY_WITH_TIMEOUT(hasUsedRowAbove(*whatIf, 100.0), 60000);
    QVERIFY(whatIf->summaryText().contains(QStringLiteral("No unwritten edits")));

    QVERIFY(document.setValueText(kThreshold, QStringLiteral("95")));
    // New RPPs keep coming: each is previewed with the edit.
    QTRY_VERIFY_WITH_TIMEOUT(previewMasksAUsedRow(*whatIf), 60000);
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        const PairRow &now = whatIf->liveEstimate()->rows[pair];
        const bool aboveEdited = std::abs(radToDeg(now.phaseDifferenceRad)) > 95.0;
        if (now.state == RowState::Used)
            QCOMPARE(whatIf->editedEstimate()->rows[pair].state == RowState::MaskedThreshold, aboveEdited);
    }
    QVERIFY(whatIf->editedEstimate()->mask != whatIf->liveEstimate()->mask);
    QVERIFY(whatIf->summaryText().contains(QStringLiteral("1 unwritten edit")));
    // Nothing was written: the board and the live rows still use 165 deg.
    QCOMPARE(document.state(kThreshold), ParameterSyncState::Pending);
    QCOMPARE(station.boardThresholdDeg(), 165.0);
}

void TestConfigEditorWindow::nackAndSilenceShowAsFailedWithTheReason()
{
    Station station(addRefusingBoard);
    ConfigDocument &document = station.document();
    QTRY_VERIFY_WITH_TIMEOUT(document.hasBoardValues(), kBoardTimeoutMs);
    QCOMPARE(document.identity().boardId, std::optional<std::int32_t>(7));

    QVERIFY(document.setValueText(kThreshold, QStringLiteral("150")));
    QVERIFY(document.setValueText("filter.lowpass_alpha", QStringLiteral("0.5")));
    QVERIFY(document.setValueText("csma.backoff_max_ms", QStringLiteral("20")));
    QString error;
    QVERIFY2(document.writePending(&error), qPrintable(error));
    QTRY_COMPARE_WITH_TIMEOUT(document.state("csma.backoff_max_ms"), ParameterSyncState::Synced, kBoardTimeoutMs);
    QTRY_COMPARE_WITH_TIMEOUT(document.state(kThreshold), ParameterSyncState::Failed, kBoardTimeoutMs);
    QCOMPARE(document.failureReason(kThreshold), QStringLiteral("flash error: flash write failed"));
    // A silent board: a second, retried twice, then failed (about 3 s).
    QTRY_COMPARE_WITH_TIMEOUT(document.state("filter.lowpass_alpha"), ParameterSyncState::Failed, kBoardTimeoutMs);
    QVERIFY2(document.failureReason("filter.lowpass_alpha").contains(QStringLiteral("no answer from the board")),
             qPrintable(document.failureReason("filter.lowpass_alpha")));
    // Both edits stay pending writes; the value shown is still the edit.
    QCOMPARE(document.pendingCount(), 2);
    QCOMPARE(std::get<double>(document.value(kThreshold)), 150.0);
    QVERIFY(station.editor->pendingText().contains(QStringLiteral("2 write(s) pending")));
}

void TestConfigEditorWindow::fileDiffWritesOnlyTheCheckedRowsToTheBoard()
{
    Station station([](PipelineHost &pipeline) { addSimulatedBoards(pipeline, {3}); });
    ConfigDocument &document = station.document();
    QTRY_VERIFY_WITH_TIMEOUT(document.hasBoardValues(), kBoardTimeoutMs);
    const QString path = m_dir.filePath(QStringLiteral("board-3.json"));
    {
        QFile file(path);
        QVERIFY(file.open(QIODevice::WriteOnly));
        file.write(R"({"board_id": 3, "parameters": {"filter.lowpass_alpha": 0.5, "pdoa.bias_21_deg": 2.5,
                       "pdoa.threshold_deg": 150, "radio.channel": "5"}, "schema_version": 1})");
    }
    QCOMPARE(test::openFileAndWait(*station.editor, path), test::FileOutcome::Done);
    ConfigDiffDialog *diff = station.editor->diffDialog();
    QVERIFY(diff);
    QVERIFY2(diff->countsText().startsWith(QStringLiteral("3 changed \u00b7 1 unchanged")),
             qPrintable(diff->countsText()));
    QVERIFY(diff->setChecked(QStringLiteral("pdoa.bias_21_deg"), false));
    diff->findChild<QPushButton *>(QStringLiteral("diffApplyButton"))->click();

    QTRY_COMPARE_WITH_TIMEOUT(document.state(kThreshold), ParameterSyncState::Synced, kBoardTimeoutMs);
    QTRY_COMPARE_WITH_TIMEOUT(document.state("filter.lowpass_alpha"), ParameterSyncState::Synced, kBoardTimeoutMs);
    QCOMPARE(document.pendingCount(), 0);
    // Read the board again: the unchecked row was never written.
    QSignalSpy reads(&document, &ConfigDocument::readFinished);
    station.editor->findChild<QAction *>(QStringLiteral("configReadAllAction"))->trigger();
    QTRY_COMPARE_WITH_TIMEOUT(reads.count(), 1, kBoardTimeoutMs);
    QVERIFY(reads.at(0).at(0).toBool());
    QCOMPARE(std::get<double>(*document.baselineValue(kThreshold)), 150.0);
    QCOMPARE(std::get<double>(*document.baselineValue("filter.lowpass_alpha")), 0.5);
    QCOMPARE(std::get<double>(*document.baselineValue("pdoa.bias_21_deg")), 0.0);
}

void TestConfigEditorWindow::closingOrDisconnectingWithPendingWritesAsksFirst()
{
    Station station([](PipelineHost &pipeline) { addSimulatedBoards(pipeline, {3}); });
    MainWindow &window = *station.window;
    ConfigDocument &document = station.document();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QTRY_VERIFY_WITH_TIMEOUT(document.hasBoardValues(), kBoardTimeoutMs);
    // Nothing pending: closing asks nothing.
    QVERIFY(document.setValueText(kThreshold, QStringLiteral("150")));

    answerMessageBox(QStringLiteral("configPendingWarning"), QMessageBox::Cancel);
    QVERIFY(!window.close());
    QVERIFY(window.isVisible());

    // Disconnecting the edited board asks too; Cancel keeps it connected.
    answerMessageBox(QStringLiteral("configPendingWarning"), QMessageBox::Cancel);
    emit window.connectionsPanel()->disconnectRequested(0);
    QTest::qWait(300);
    QCOMPARE(window.lastSnapshot().boards.at(0).state, BoardState::Connected);

    // The board going away by itself: a warning that keeps the edits.
    station.pipeline.closeBoard(0);
    QTRY_VERIFY_WITH_TIMEOUT(station.editor->isWarningShown(), kBoardTimeoutMs);
    QVERIFY2(station.editor->warningText().contains(QStringLiteral("1 write(s) pending")),
             qPrintable(station.editor->warningText()));
    QCOMPARE(document.pendingCount(), 1);
    QVERIFY(!document.writePending());

    answerMessageBox(QStringLiteral("configPendingWarning"), QMessageBox::Discard);
    QVERIFY(window.close());
    QVERIFY(!window.isVisible());
}

void TestConfigEditorWindow::geometryPreviewDrawsTheEditedArray()
{
    Station station([](PipelineHost &pipeline) { addSimulatedBoards(pipeline, {3}); });
    ConfigDocument &document = station.document();
    auto *preview = station.window->findChild<SceneView *>(QStringLiteral("geometryPreview"));
    QVERIFY(preview);
    GeometryEditor *geometry = station.editor->geometryEditor();
    QCOMPARE(geometry->previewWidget(), preview);
    QVERIFY(preview->arrayDisplayScale() > 1.0);
    QTRY_VERIFY_WITH_TIMEOUT(document.hasBoardValues(), kBoardTimeoutMs);

    QSignalSpy previews(geometry, &GeometryEditor::previewArrayChanged);
    QVERIFY(document.setValueText("array.kind", QStringLiteral("orthogonal")));
    QCOMPARE(previews.count(), 1);
    QVERIFY(geometry->shownArray());
    const ArrayGeometry &drawn = *geometry->shownArray();
    QCOMPARE(drawn.kind(), ArrayKind::Orthogonal);
    // The orthogonal array's pair (4,1) lies along x.
    QVERIFY(std::abs(std::abs(drawn.rows()(3, 0)) - 1.0) < 1e-9);
    document.undoStack().undo();
    QCOMPARE(previews.count(), 2);
}

void TestConfigEditorWindow::refusedGeometryWriteLeavesNoStaleBannerOnALaptopScreen()
{
    Station station([](PipelineHost &pipeline) { addSimulatedBoards(pipeline, {3}); });
    MainWindow &window = *station.window;
    ConfigDocument &document = station.document();
    ConfigEditor &editor = *station.editor;
    window.resize(1366, 768);
    auto *dock = window.findChild<QDockWidget *>(QStringLiteral("boardConfigDock"));
    QVERIFY(dock);
    dock->raise();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QTRY_VERIFY_WITH_TIMEOUT(document.hasBoardValues(), kBoardTimeoutMs);
    QTest::qWait(200);
    const QSize before = window.size();

    // Open and Save file stay on screen in the editor's toolbars, not in
    // an overflow menu.
    for (const char *name : {"configOpenFileAction", "configSaveFileAction"}) {
        QAction *action = editor.findChild<QAction *>(QString::fromLatin1(name));
        QWidget *button = nullptr;
        for (QToolBar *toolbar : editor.findChildren<QToolBar *>()) {
            if (QWidget *shown = toolbar->widgetForAction(action);
                shown && shown->isVisible() && toolbar->rect().contains(shown->geometry()))
                button = shown;
        }
        QVERIFY2(button, name);
    }

    GeometryEditor *geometry = editor.geometryEditor();
    std::optional<ArrayKind> previewKind;
    connect(geometry, &GeometryEditor::previewArrayChanged, this,
            [&previewKind](const ArrayGeometry &array) { previewKind = array.kind(); });
    auto *makeCustom = geometry->findChild<QPushButton *>(QStringLiteral("geometryMakeCustom"));
    QVERIFY(makeCustom);
    editor.findChild<QTabWidget *>(QStringLiteral("configTabs"))->setCurrentIndex(1);
    QTest::mouseClick(makeCustom, Qt::LeftButton);
    QVERIFY(document.setValueText("array.a4_z_mm", QStringLiteral("30")));
    QAction *write = editor.findChild<QAction *>(QStringLiteral("configWriteAction"));
    write->trigger();
    QVERIFY(editor.isWarningShown());
    QVERIFY2(editor.warningText().startsWith(QStringLiteral("Not written")), qPrintable(editor.warningText()));
    QTest::qWait(200);
    QCOMPARE(window.size(), before);

    // Undo takes the refused edit back, and the refusal with it.
    QAction *undo = editor.findChild<QAction *>(QStringLiteral("configUndoAction"));
    undo->trigger();
    QVERIFY(!editor.isWarningShown());
    undo->trigger();
    QCOMPARE(document.pendingCount(), 0);
    // The preview (and its caption) shows the array in force again.
    QCOMPARE(previewKind, std::optional<ArrayKind>(ArrayKind::Rta));

    // Refused again, then mended by a typed value: the write that succeeds
    // clears the banner.
    QTest::mouseClick(makeCustom, Qt::LeftButton);
    QVERIFY(document.setValueText("array.a4_z_mm", QStringLiteral("30")));
    write->trigger();
    QVERIFY(editor.isWarningShown());
    const ParameterSpec &a4z = *ParameterSchema::board().find("array.a4_z_mm");
    QVERIFY(document.setValue("array.a4_z_mm", a4z.defaultValue));
    write->trigger();
    QTRY_COMPARE_WITH_TIMEOUT(document.pendingCount(), 0, kBoardTimeoutMs);
    QVERIFY(!editor.isWarningShown());
    QCOMPARE(window.size(), before);
    if (const QString shot = qEnvironmentVariable("RELOKI_CONFIG_SCREENSHOT"); !shot.isEmpty())
        QVERIFY(window.grab().save(shot));
}

void TestConfigEditorWindow::pendingFilterStepsAndFileSuggestion()
{
    Station station([](PipelineHost &pipeline) { addSimulatedBoards(pipeline, {3}); });
    ConfigDocument &document = station.document();
    ConfigEditor &editor = *station.editor;
    QTRY_VERIFY_WITH_TIMEOUT(document.hasBoardValues(), kBoardTimeoutMs);

    // Two pending writes, one of them back at its default: the modified
    // filter hides it, the pending one shows both, and the indicator says
    // what the filter hides.
    QVERIFY(document.setValueText("pdoa.bias_21_deg", QStringLiteral("2")));
    QVERIFY(document.setValueText(kThreshold, QStringLiteral("150")));
    QVERIFY(document.write({QString::fromLatin1(kThreshold)}));
    QTRY_COMPARE_WITH_TIMEOUT(document.state(kThreshold), ParameterSyncState::Synced, kBoardTimeoutMs);
    QVERIFY(document.setValueText(kThreshold, QStringLiteral("165")));
    QCOMPARE(document.pendingCount(), 2);
    auto *pendingOnly = editor.findChild<QCheckBox *>(QStringLiteral("configPendingOnly"));
    QVERIFY(pendingOnly);
    QTest::mouseClick(pendingOnly, Qt::LeftButton);
    QCOMPARE(editor.filterModel()->shownParameterCount(), 2);
    QTest::mouseClick(pendingOnly, Qt::LeftButton);
    editor.findChild<QCheckBox *>(QStringLiteral("configModifiedOnly"))->setChecked(true);
    // The threshold is back at its default: the modified filter hides it.
    QVERIFY(!editor.filterModel()->mapFromSource(editor.model()->indexOf(QString::fromLatin1(kThreshold))).isValid());
    QVERIFY2(editor.pendingText().contains(QStringLiteral("1 not shown")), qPrintable(editor.pendingText()));
    editor.findChild<QCheckBox *>(QStringLiteral("configModifiedOnly"))->setChecked(false);

    // The limits shown are the ones a write is held to: no step the board
    // does not keep.
    editor.selectParameter(QString::fromLatin1(kThreshold));
    const QString details = editor.findChild<QLabel *>(QStringLiteral("configDetails"))->text();
    QVERIFY2(details.contains(QStringLiteral("90 deg to 180 deg")), qPrintable(details));
    QVERIFY2(!details.contains(QStringLiteral("step")), qPrintable(details));

    // Save board config suggests the board's id and today's date.
    const QString suggested = QFileInfo(editor.suggestedFileName()).fileName();
    QCOMPARE(suggested, QStringLiteral("board-3-%1.json").arg(QDate::currentDate().toString(Qt::ISODate)));

    // A file's rows written: how many were verified, of how many.
    const QString path = m_dir.filePath(QStringLiteral("board-3-summary.json"));
    {
        QFile file(path);
        QVERIFY(file.open(QIODevice::WriteOnly));
        file.write(R"({"board_id": 3, "parameters": {"filter.lowpass_alpha": 0.5, "pdoa.bias_32_deg": 1.5},
                       "schema_version": 1})");
    }
    QCOMPARE(test::openFileAndWait(editor, path), test::FileOutcome::Done);
    editor.diffDialog()->findChild<QPushButton *>(QStringLiteral("diffApplyButton"))->click();
    QTRY_VERIFY_WITH_TIMEOUT(editor.statusText().contains(QStringLiteral("2 of 2 verified")), kBoardTimeoutMs);
}

QTEST_MAIN(TestConfigEditorWindow)
#include "test_config_editor_window.moc"
