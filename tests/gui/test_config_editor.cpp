// The board configuration editor on its own (offscreen): the tree over the
// schema, inline validation, undo and redo, the filters, per-parameter
// states from the board's outcomes, the reboot prompt, reset with
// confirmation, files offline and the diff with a board, the geometry
// editor's checks and the what-if preview. The board's side is played
// through the document's outcome calls (boardReadFinished, ...); the
// window test drives a real simulated board through the pipeline.

#include "BoardEstimator.h"
#include "ConfigDiffDialog.h"
#include "ConfigEditor.h"
#include "ConfigEditorSupport.h"
#include "ConfigFilterModel.h"
#include "ConfigTreeModel.h"
#include "GeometryEditor.h"
#include "StationSamples.h"
#include "WhatIfView.h"

#include <QAbstractItemModelTester>
#include <QAction>
#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QFile>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSignalSpy>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <QTreeView>

using namespace reloki;
using reloki::test::answerMessageBox;
using reloki::test::boardDefaults;

namespace {

constexpr const char *kThreshold = "pdoa.threshold_deg";

QStringList strings(std::initializer_list<const char *> items)
{
    QStringList list;
    for (const char *item : items)
        list.append(QString::fromLatin1(item));
    return list;
}

double real(const ParameterValue &value) { return std::get<double>(value); }

/// An editor attached to board 3 in slot 0, with its values read.
struct OnlineEditor {
    NeighbourSelection selection;
    ConfigEditor editor{selection};
    ConfigDocument &document = editor.document();

    explicit OnlineEditor(const ParameterValues &values = boardDefaults())
    {
        editor.selectBoard(0);
        document.setIdentity(ConfigBoardIdentity{3, "0.4.0"});
        document.setConnected(true);
        document.boardReadFinished(0, true, {}, values);
    }
};

QString stateText(ConfigEditor &editor, const QString &name)
{
    return editor.model()->indexOf(name, ConfigTreeModel::StateColumn).data().toString();
}

QString valueText(ConfigEditor &editor, const QString &name)
{
    return editor.model()->indexOf(name, ConfigTreeModel::ValueColumn).data().toString();
}

void writeText(const QString &path, const QByteArray &text)
{
    QFile file(path);
    QVERIFY(file.open(QIODevice::WriteOnly | QIODevice::Truncate));
    file.write(text);
}

} // namespace

class TestConfigEditor : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() { QVERIFY(m_dir.isValid()); }
    void treeGroupsTheSchemaAndPassesTheModelTester();
    void showsValueAndDefaultInDisplayUnits();
    void outOfRangeValueIsRefusedWithAnInlineMessage();
    void typedValueInDisplayUnitIsStoredInTheSchemaUnit();
    void editsUndoAndRedo();
    void modifiedFilterAndSearch();
    void writeGoesPendingWritingSynced();
    void failedWriteKeepsTheEditWithTheBoardsReason();
    void writeRefusesAConfigurationThatFailsTheChecks();
    void rebootRequiredWriteShowsTheRebootPrompt();
    void resetOneAndAllAskFirst();
    void pendingWritesAskBeforeTheyAreLost();
    void offlineEditsSaveAndOpenAgain();
    void badFilesAreRefusedWithTheReason();
    void fileWithABoardOpensADiffThatWritesOnlyCheckedRows();
    void fileFromAnotherBoardWarns();
    void geometryEditorShowsRankCheckAndAmbiguousPairs();
    void geometryEditorEditsPositionsAndBiases();
    void whatIfShowsALoweredThresholdMaskingRows();

private:
    QTemporaryDir m_dir;
};

void TestConfigEditor::treeGroupsTheSchemaAndPassesTheModelTester()
{
    OnlineEditor online;
    QAbstractItemModelTester treeTester(online.editor.model(), QAbstractItemModelTester::FailureReportingMode::QtTest);
    QAbstractItemModelTester filterTester(online.editor.filterModel(),
                                          QAbstractItemModelTester::FailureReportingMode::QtTest);
    ConfigTreeModel &model = *online.editor.model();
    QStringList groups;
    for (int row = 0; row < model.rowCount(); ++row)
        groups.append(model.index(row, 0).data().toString());
    QCOMPARE(groups, strings({"board", "radio", "array", "pdoa", "twr", "rpp", "csma", "report", "filter"}));
    int parameters = 0;
    for (int row = 0; row < model.rowCount(); ++row)
        parameters += model.rowCount(model.index(row, 0));
    QCOMPARE(parameters, int(ParameterSchema::board().size()));
    const QModelIndex threshold = model.indexOf(QString::fromLatin1(kThreshold));
    QCOMPARE(threshold.parent().data().toString(), QStringLiteral("pdoa"));
    QCOMPARE(threshold.data().toString(), QStringLiteral("threshold_deg"));
    QVERIFY(threshold.data(Qt::ToolTipRole).toString().contains(QStringLiteral("90 deg to 180 deg")));
    // Read-only parameters cannot be edited.
    QVERIFY(!(model.indexOf(QStringLiteral("board.schema_version"), ConfigTreeModel::ValueColumn).flags() &
              Qt::ItemIsEditable));
    QVERIFY(model.indexOf(QString::fromLatin1(kThreshold), ConfigTreeModel::ValueColumn).flags() & Qt::ItemIsEditable);
    // The document's edits reach the testers' checks too.
    QVERIFY(online.document.setValueText(kThreshold, QStringLiteral("150")));
    online.editor.filterModel()->setModifiedOnly(true);
    online.editor.filterModel()->setSearchText(QStringLiteral("threshold"));
}

void TestConfigEditor::showsValueAndDefaultInDisplayUnits()
{
    OnlineEditor online;
    QCOMPARE(valueText(online.editor, QString::fromLatin1(kThreshold)), QStringLiteral("165 deg"));
    QCOMPARE(online.editor.model()
                 ->indexOf(QString::fromLatin1(kThreshold), ConfigTreeModel::DefaultColumn)
                 .data()
                 .toString(),
             QStringLiteral("165 deg"));
    QCOMPARE(valueText(online.editor, QStringLiteral("twr.range_offset_m")), QStringLiteral("0 cm"));
    QCOMPARE(valueText(online.editor, QStringLiteral("radio.channel")), QStringLiteral("5"));
    QCOMPARE(valueText(online.editor, QStringLiteral("report.raw_iq")), QStringLiteral("true"));
    // The board's id differs from the schema default, so it shows modified.
    const QModelIndex nodeId =
        online.editor.model()->indexOf(QStringLiteral("board.node_id"), ConfigTreeModel::ValueColumn);
    QCOMPARE(nodeId.data().toString(), QStringLiteral("3"));
    QVERIFY(nodeId.data(ConfigTreeModel::ModifiedRole).toBool());
    QVERIFY(stateText(online.editor, QStringLiteral("board.node_id")).contains(QStringLiteral("needs reboot")));
    QCOMPARE(stateText(online.editor, QString::fromLatin1(kThreshold)), QStringLiteral("synced"));
}

void TestConfigEditor::outOfRangeValueIsRefusedWithAnInlineMessage()
{
    OnlineEditor online;
    ConfigEditor &editor = online.editor;
    editor.show();
    QVERIFY(QTest::qWaitForWindowExposed(&editor));
    QTreeView *tree = editor.tree();
    editor.selectParameter(QString::fromLatin1(kThreshold));
    const QModelIndex value = editor.filterModel()->mapFromSource(
        editor.model()->indexOf(QString::fromLatin1(kThreshold), ConfigTreeModel::ValueColumn));
    tree->setCurrentIndex(value);
    tree->edit(value);
    auto *field = tree->findChild<QLineEdit *>(QStringLiteral("configValueEdit"));
    QVERIFY(field);
    field->selectAll();
    QTest::keyClicks(field, QStringLiteral("200"));
    QTest::keyClick(field, Qt::Key_Return);
    // The delegate commits from a queued call.
    QTRY_VERIFY(!online.document.validationMessage(kThreshold).isEmpty());

    QCOMPARE(real(online.document.value(kThreshold)), 165.0);
    QCOMPARE(online.document.undoStack().count(), 0);
    const QString state = stateText(editor, QString::fromLatin1(kThreshold));
    QVERIFY2(state.contains(QStringLiteral("must be within 90..180 deg, got 200 deg")), qPrintable(state));
    auto *details = editor.findChild<QLabel *>(QStringLiteral("configDetails"));
    QVERIFY(details->text().contains(QStringLiteral("got 200 deg")));

    // Text that is no number says so; a good value clears the message.
    QVERIFY(!online.document.setValueText(kThreshold, QStringLiteral("steep")));
    QVERIFY(stateText(editor, QString::fromLatin1(kThreshold)).contains(QStringLiteral("takes a number")));
    QVERIFY(online.document.setValueText(kThreshold, QStringLiteral("150 deg")));
    QVERIFY(online.document.validationMessage(kThreshold).isEmpty());
    QCOMPARE(stateText(editor, QString::fromLatin1(kThreshold)), QStringLiteral("pending"));
    QCOMPARE(real(online.document.value(kThreshold)), 150.0);
}

void TestConfigEditor::typedValueInDisplayUnitIsStoredInTheSchemaUnit()
{
    OnlineEditor online;
    QVERIFY(online.document.setValueText("twr.range_offset_m", QStringLiteral("12.5")));
    QCOMPARE(real(online.document.value("twr.range_offset_m")), 0.125);
    QCOMPARE(valueText(online.editor, QStringLiteral("twr.range_offset_m")), QStringLiteral("12.5 cm"));
    // Out of range in cm: the message gives the limits in cm as well.
    QVERIFY(!online.document.setValueText("twr.range_offset_m", QStringLiteral("300")));
    QVERIFY2(online.document.validationMessage("twr.range_offset_m").contains(QStringLiteral("-200 cm to 200 cm")),
             qPrintable(online.document.validationMessage("twr.range_offset_m")));
    // Enums by name.
    QVERIFY(online.document.setValueText("pdoa.incidence_model", QStringLiteral("paper")));
    QCOMPARE(std::get<std::int32_t>(online.document.value("pdoa.incidence_model")), 1);
    QVERIFY(!online.document.setValueText("radio.channel", QStringLiteral("7")));
}

void TestConfigEditor::editsUndoAndRedo()
{
    OnlineEditor online;
    ConfigEditor &editor = online.editor;
    auto *undo = editor.findChild<QAction *>(QStringLiteral("configUndoAction"));
    auto *redo = editor.findChild<QAction *>(QStringLiteral("configRedoAction"));
    QVERIFY(undo && redo);
    QVERIFY(!undo->isEnabled());
    QVERIFY(online.document.setValueText(kThreshold, QStringLiteral("150")));
    QVERIFY(online.document.setValueText(kThreshold, QStringLiteral("140")));
    QVERIFY(online.document.setValueText("filter.lowpass_alpha", QStringLiteral("0.5")));
    QCOMPARE(online.document.pendingCount(), 2);
    QVERIFY(undo->isEnabled());
    QVERIFY(undo->toolTip().contains(QStringLiteral("filter.lowpass_alpha")));

    undo->trigger();
    QCOMPARE(online.document.pendingCount(), 1);
    undo->trigger();
    QCOMPARE(real(online.document.value(kThreshold)), 150.0);
    undo->trigger();
    QCOMPARE(real(online.document.value(kThreshold)), 165.0);
    QCOMPARE(online.document.state(kThreshold), ParameterSyncState::Synced);
    QCOMPARE(online.document.pendingCount(), 0);
    QVERIFY(!undo->isEnabled());
    redo->trigger();
    QCOMPARE(real(online.document.value(kThreshold)), 150.0);
    QCOMPARE(online.document.state(kThreshold), ParameterSyncState::Pending);

    // An undone write is a pending write back to the old value.
    QVERIFY(online.document.writePending());
    online.document.boardWriteFinished(0, QString::fromLatin1(kThreshold), true, {}, ParameterValue{150.0});
    QCOMPARE(online.document.state(kThreshold), ParameterSyncState::Synced);
    undo->trigger();
    QCOMPARE(real(online.document.value(kThreshold)), 165.0);
    QCOMPARE(online.document.state(kThreshold), ParameterSyncState::Pending);
    QCOMPARE(real(*online.document.baselineValue(kThreshold)), 150.0);
}

void TestConfigEditor::modifiedFilterAndSearch()
{
    OnlineEditor online;
    ConfigEditor &editor = online.editor;
    ConfigFilterModel &filter = *editor.filterModel();
    const int all = filter.shownParameterCount();
    QCOMPARE(all, int(ParameterSchema::board().size()));

    auto *modified = editor.findChild<QCheckBox *>(QStringLiteral("configModifiedOnly"));
    QVERIFY(modified);
    modified->setChecked(true);
    // Only the board id differs from its default on a fresh board.
    QCOMPARE(filter.shownParameterCount(), 1);
    QVERIFY(online.document.setValueText(kThreshold, QStringLiteral("150")));
    QCOMPARE(filter.shownParameterCount(), 2);
    modified->setChecked(false);

    auto *search = editor.findChild<QLineEdit *>(QStringLiteral("configSearch"));
    QVERIFY(search);
    search->setText(QStringLiteral("bias"));
    QCOMPARE(filter.shownParameterCount(), 6);
    // Descriptions match too, whatever the case.
    search->setText(QStringLiteral("BACKOFF"));
    QCOMPARE(filter.shownParameterCount(), 2);
    search->clear();
    QCOMPARE(filter.shownParameterCount(), all);
}

void TestConfigEditor::writeGoesPendingWritingSynced()
{
    OnlineEditor online;
    ConfigDocument &document = online.document;
    QSignalSpy writes(&document, &ConfigDocument::writeRequested);
    auto *write = online.editor.findChild<QAction *>(QStringLiteral("configWriteAction"));
    QVERIFY(!write->isEnabled());
    QVERIFY(document.setValueText(kThreshold, QStringLiteral("150")));
    QCOMPARE(document.state(kThreshold), ParameterSyncState::Pending);
    QVERIFY(write->isEnabled());
    QCOMPARE(write->text(), QStringLiteral("Write (1)"));
    QVERIFY(online.editor.pendingText().contains(QStringLiteral("1 write(s) pending")));

    write->trigger();
    QCOMPARE(writes.count(), 1);
    QCOMPARE(writes.at(0).at(0).toInt(), 0);
    QCOMPARE(document.state(kThreshold), ParameterSyncState::Writing);
    QVERIFY(stateText(online.editor, QString::fromLatin1(kThreshold)).startsWith(QStringLiteral("writing")));

    document.boardWriteFinished(0, QString::fromLatin1(kThreshold), true, {}, ParameterValue{150.0});
    QCOMPARE(document.state(kThreshold), ParameterSyncState::Synced);
    QCOMPARE(document.pendingCount(), 0);
    QCOMPARE(real(*document.baselineValue(kThreshold)), 150.0);
    QVERIFY(online.editor.pendingText().contains(QStringLiteral("not saved to flash")));
    QVERIFY(!online.editor.isRebootPromptShown());

    // Saving to flash clears the reminder.
    QSignalSpy saves(&document, &ConfigDocument::saveRequested);
    online.editor.findChild<QAction *>(QStringLiteral("configSaveFlashAction"))->trigger();
    QCOMPARE(saves.count(), 1);
    document.boardCommandFinished(0, QStringLiteral("param_save"), true, {});
    QCOMPARE(online.editor.pendingText(), QStringLiteral("\u2713 Synced"));
}

void TestConfigEditor::failedWriteKeepsTheEditWithTheBoardsReason()
{
    OnlineEditor online;
    ConfigDocument &document = online.document;
    QVERIFY(document.setValueText(kThreshold, QStringLiteral("150")));
    QVERIFY(document.writePending());
    document.boardWriteFinished(0, QString::fromLatin1(kThreshold), false, QStringLiteral("flash error: sector 3"),
                                ParameterValue{165.0});
    QCOMPARE(document.state(kThreshold), ParameterSyncState::Failed);
    QCOMPARE(real(document.value(kThreshold)), 150.0);
    QCOMPARE(document.pendingCount(), 1);
    QCOMPARE(stateText(online.editor, QString::fromLatin1(kThreshold)),
             QStringLiteral("failed: flash error: sector 3"));
    QVERIFY(online.editor.statusText().contains(QStringLiteral("flash error: sector 3")));
    // Writing again retries it.
    QVERIFY(document.writePending());
    QCOMPARE(document.state(kThreshold), ParameterSyncState::Writing);
    document.boardWriteFinished(0, QString::fromLatin1(kThreshold), true, {}, ParameterValue{150.0});
    QCOMPARE(document.state(kThreshold), ParameterSyncState::Synced);
}

void TestConfigEditor::writeRefusesAConfigurationThatFailsTheChecks()
{
    OnlineEditor online;
    ConfigDocument &document = online.document;
    QSignalSpy writes(&document, &ConfigDocument::writeRequested);
    // Four antennas in the z = 0 plane: the baselines do not span 3D.
    std::vector<std::pair<std::string, ParameterValue>> flat{{"array.kind", std::int32_t{2}}};
    const double xy[4][2] = {{10, 0}, {0, 10}, {-10, 0}, {0, -12}};
    for (std::size_t antenna = 0; antenna < 4; ++antenna) {
        flat.emplace_back(antennaPositionParameterName(antenna, 0), xy[antenna][0]);
        flat.emplace_back(antennaPositionParameterName(antenna, 1), xy[antenna][1]);
        flat.emplace_back(antennaPositionParameterName(antenna, 2), 0.0);
    }
    QVERIFY(document.setValues(flat, QStringLiteral("flat array")));
    QString error;
    QVERIFY(!document.writePending(&error));
    QVERIFY2(error.contains(QStringLiteral("span 3D")), qPrintable(error));
    QCOMPARE(writes.count(), 0);
    QCOMPARE(document.state("array.kind"), ParameterSyncState::Pending);
    // Through the button the refusal shows in the warning banner.
    online.editor.findChild<QAction *>(QStringLiteral("configWriteAction"))->trigger();
    QVERIFY(online.editor.isWarningShown());
    QVERIFY(online.editor.warningText().contains(QStringLiteral("span 3D")));
}

void TestConfigEditor::rebootRequiredWriteShowsTheRebootPrompt()
{
    OnlineEditor online;
    ConfigDocument &document = online.document;
    QVERIFY(document.setValueText("radio.prf_mhz", QStringLiteral("16")));
    QVERIFY(document.writePending());
    QVERIFY(!online.editor.isRebootPromptShown());
    document.boardWriteFinished(0, QStringLiteral("radio.prf_mhz"), true, {}, ParameterValue{std::int32_t{0}});
    QVERIFY(online.editor.isRebootPromptShown());
    auto *text = online.editor.findChild<QLabel *>(QStringLiteral("configRebootText"));
    QVERIFY(text->text().contains(QStringLiteral("radio.prf_mhz")));

    QSignalSpy saves(&document, &ConfigDocument::saveRequested);
    QSignalSpy reboots(&document, &ConfigDocument::rebootRequested);
    online.editor.findChild<QPushButton *>(QStringLiteral("configRebootNow"))->click();
    QCOMPARE(saves.count(), 1);
    QCOMPARE(reboots.count(), 1);
    QVERIFY(!online.editor.isRebootPromptShown());
    // After the reboot the board is read again: it runs on its flash now.
    QSignalSpy reads(&document, &ConfigDocument::readAllRequested);
    document.boardCommandFinished(0, QStringLiteral("reboot"), true, {});
    QCOMPARE(reads.count(), 1);
}

void TestConfigEditor::resetOneAndAllAskFirst()
{
    OnlineEditor online([] {
        ParameterValues values = boardDefaults();
        values[kThreshold] = 150.0;
        values["csma.backoff_max_ms"] = std::int32_t{40};
        return values;
    }());
    ConfigEditor &editor = online.editor;
    ConfigDocument &document = online.document;
    editor.selectParameter(QString::fromLatin1(kThreshold));
    QCOMPARE(editor.selectedParameter(), QString::fromLatin1(kThreshold));
    auto *reset = editor.findChild<QAction *>(QStringLiteral("configResetAction"));
    QVERIFY(reset->isEnabled());

    answerMessageBox(QStringLiteral("configResetConfirm"), QMessageBox::Cancel);
    reset->trigger();
    QCOMPARE(real(document.value(kThreshold)), 150.0);
    answerMessageBox(QStringLiteral("configResetConfirm"), QMessageBox::Yes);
    reset->trigger();
    QCOMPARE(real(document.value(kThreshold)), 165.0);
    QCOMPARE(document.state(kThreshold), ParameterSyncState::Pending);

    auto *resetAll = editor.findChild<QAction *>(QStringLiteral("configResetAllAction"));
    answerMessageBox(QStringLiteral("configResetConfirm"), QMessageBox::Yes);
    resetAll->trigger();
    QCOMPARE(std::get<std::int32_t>(document.value("csma.backoff_max_ms")), 12);
    // The board keeps its id; one undo takes the whole reset back.
    QCOMPARE(std::get<std::int32_t>(document.value("board.node_id")), 3);
    QCOMPARE(document.pendingCount(), 2);
    document.undoStack().undo();
    QCOMPARE(std::get<std::int32_t>(document.value("csma.backoff_max_ms")), 40);
    QCOMPARE(real(document.value(kThreshold)), 165.0);
}

void TestConfigEditor::pendingWritesAskBeforeTheyAreLost()
{
    OnlineEditor online;
    QVERIFY(online.editor.confirmDiscardPending(QStringLiteral("Quit")));
    QVERIFY(online.document.setValueText(kThreshold, QStringLiteral("150")));
    answerMessageBox(QStringLiteral("configPendingWarning"), QMessageBox::Cancel);
    QVERIFY(!online.editor.confirmDiscardPending(QStringLiteral("Quit")));
    answerMessageBox(QStringLiteral("configPendingWarning"), QMessageBox::Discard);
    QVERIFY(online.editor.confirmDiscardPending(QStringLiteral("Quit")));
    // Another board's disconnect loses nothing: no question.
    QVERIFY(online.editor.confirmBoardDisconnect(1));
}

void TestConfigEditor::offlineEditsSaveAndOpenAgain()
{
    const QString path = m_dir.filePath(QStringLiteral("offline.json"));
    {
        NeighbourSelection selection;
        ConfigEditor editor(selection);
        ConfigDocument &document = editor.document();
        QVERIFY(!document.isOnline());
        QVERIFY(editor.pendingText().startsWith(QStringLiteral("Offline")));
        QVERIFY(document.setValueText(kThreshold, QStringLiteral("150")));
        QVERIFY(document.setValueText("array.spacing_factor", QStringLiteral("0.9")));
        QCOMPARE(stateText(editor, QString::fromLatin1(kThreshold)), QStringLiteral("edited"));
        QVERIFY(editor.pendingText().contains(QStringLiteral("2 unsaved edit(s)")));
        // Offline there is nothing to write to.
        QVERIFY(!document.writePending());
        QCOMPARE(test::saveFileAndWait(editor, path), test::FileOutcome::Done);
        QCOMPARE(document.pendingCount(), 0);
        QCOMPARE(editor.pendingText(), QStringLiteral("Offline"));
    }
    const Result<ConfigFile> saved = loadConfigFile(path.toStdString());
    QVERIFY2(saved, saved ? "" : saved.error().c_str());
    QCOMPARE(real(saved->parameters.at(kThreshold)), 150.0);
    QVERIFY(saved->array.has_value());
    QCOMPARE(saved->arrayKind, std::string("rta"));

    NeighbourSelection selection;
    ConfigEditor editor(selection);
    QCOMPARE(test::openFileAndWait(editor, path), test::FileOutcome::Done);
    QCOMPARE(real(editor.document().value(kThreshold)), 150.0);
    QCOMPARE(real(editor.document().value("array.spacing_factor")), 0.9);
    QCOMPARE(editor.document().pendingCount(), 0);
    QCOMPARE(editor.document().filePath(), path);
    // Opening another file over unsaved edits asks first.
    QVERIFY(editor.document().setValueText(kThreshold, QStringLiteral("120")));
    answerMessageBox(QStringLiteral("configDiscardConfirm"), QMessageBox::Cancel);
    QCOMPARE(test::openFileAndWait(editor, path), test::FileOutcome::Refused);
    QCOMPARE(real(editor.document().value(kThreshold)), 120.0);
}

void TestConfigEditor::badFilesAreRefusedWithTheReason()
{
    NeighbourSelection selection;
    ConfigEditor editor(selection);
    const QString truncated = m_dir.filePath(QStringLiteral("truncated.json"));
    writeText(truncated, R"({"schema_version": 1, "parameters": {"pdoa.threshold_deg": 1)");
    QCOMPARE(test::openFileAndWait(editor, truncated), test::FileOutcome::Refused);
    QVERIFY(editor.isWarningShown());
    QVERIFY2(editor.warningText().contains(QStringLiteral("truncated JSON")), qPrintable(editor.warningText()));

    const QString outOfRange = m_dir.filePath(QStringLiteral("range.json"));
    writeText(outOfRange, R"({"schema_version": 1, "parameters": {"pdoa.threshold_deg": 200}})");
    QCOMPARE(test::openFileAndWait(editor, outOfRange), test::FileOutcome::Refused);
    QVERIFY(editor.warningText().contains(QStringLiteral("pdoa.threshold_deg")));
    QVERIFY(editor.warningText().contains(QStringLiteral("200")));

    const QString otherSchema = m_dir.filePath(QStringLiteral("schema.json"));
    writeText(otherSchema, R"({"schema_version": 7, "parameters": {}})");
    QCOMPARE(test::openFileAndWait(editor, otherSchema), test::FileOutcome::Refused);
    QVERIFY(editor.warningText().contains(QStringLiteral("schema version 7")));
    QCOMPARE(test::openFileAndWait(editor, m_dir.filePath(QStringLiteral("missing.json"))), test::FileOutcome::Refused);
    QCOMPARE(real(editor.document().value(kThreshold)), 165.0);
}

void TestConfigEditor::fileWithABoardOpensADiffThatWritesOnlyCheckedRows()
{
    OnlineEditor online;
    const QString path = m_dir.filePath(QStringLiteral("for-board-3.json"));
    writeText(path, R"({
  "board_id": 3,
  "firmware": "0.4.0",
  "parameters": {
    "board.node_id": 3,
    "filter.lowpass_alpha": 0.5,
    "future.setting": 12,
    "pdoa.bias_21_deg": 2.5,
    "pdoa.threshold_deg": 150
  },
  "schema_version": 1
})");
    QSignalSpy writes(&online.document, &ConfigDocument::writeRequested);
    QCOMPARE(test::openFileAndWait(online.editor, path), test::FileOutcome::Done);
    // Nothing is written until asked.
    QCOMPARE(writes.count(), 0);
    QCOMPARE(online.document.pendingCount(), 0);
    ConfigDiffDialog *diff = online.editor.diffDialog();
    QVERIFY(diff && diff->isVisible());
    QVERIFY2(diff->countsText().startsWith(
                 QStringLiteral("3 changed \u00b7 1 unchanged \u00b7 1 unknown \u00b7 0 read-only")),
             qPrintable(diff->countsText()));
    QVERIFY(diff->warningsText().contains(QStringLiteral("parameter(s) not in the schema")));
    QCOMPARE(diff->checkedNames(), strings({"filter.lowpass_alpha", "pdoa.bias_21_deg", "pdoa.threshold_deg"}));
    // Unknown and unchanged rows have no checkbox.
    QVERIFY(!diff->setChecked(QStringLiteral("future.setting"), true));
    QVERIFY(!diff->setChecked(QStringLiteral("board.node_id"), true));
    QVERIFY(diff->setChecked(QStringLiteral("pdoa.bias_21_deg"), false));
    auto *apply = diff->findChild<QPushButton *>(QStringLiteral("diffApplyButton"));
    QCOMPARE(apply->text(), QStringLiteral("Write 2 checked"));
    apply->click();

    QCOMPARE(writes.count(), 2);
    QStringList written;
    for (const QList<QVariant> &write : writes)
        written.append(QString::fromStdString(write.at(1).value<std::string>()));
    QCOMPARE(written, strings({"pdoa.threshold_deg", "filter.lowpass_alpha"}));
    QCOMPARE(real(online.document.value("pdoa.bias_21_deg")), 0.0);
    QCOMPARE(online.document.state("pdoa.bias_21_deg"), ParameterSyncState::Synced);
    QCOMPARE(online.document.state(kThreshold), ParameterSyncState::Writing);
    // One undo step for the applied rows.
    QCOMPARE(online.document.undoStack().count(), 1);
}

void TestConfigEditor::fileFromAnotherBoardWarns()
{
    OnlineEditor online;
    const QString path = m_dir.filePath(QStringLiteral("for-board-9.json"));
    writeText(path, R"({"array_kind": "orthogonal", "board_id": 9, "firmware": "0.3.1",
                        "parameters": {"array.kind": "orthogonal", "board.node_id": 9}, "schema_version": 1})");
    QCOMPARE(test::openFileAndWait(online.editor, path), test::FileOutcome::Done);
    ConfigDiffDialog *diff = online.editor.diffDialog();
    QVERIFY(diff);
    const QString warnings = diff->warningsText();
    QVERIFY2(warnings.contains(QStringLiteral("from board 9; this is board 3")), qPrintable(warnings));
    QVERIFY(warnings.contains(QStringLiteral("firmware 0.3.1; this board runs 0.4.0")));
    QVERIFY(warnings.contains(QStringLiteral("orthogonal array; this board has rta")));
    diff->reject();
}

void TestConfigEditor::geometryEditorShowsRankCheckAndAmbiguousPairs()
{
    OnlineEditor online;
    GeometryEditor &geometry = *online.editor.geometryEditor();
    ConfigDocument &document = online.document;
    QVERIFY(geometry.shownArray());
    QVERIFY2(geometry.rankText().contains(QStringLiteral("Rank 3")), qPrintable(geometry.rankText()));
    QVERIFY(geometry.ambiguousText().contains(QStringLiteral("No ambiguous pair")));
    // The rta positions are derived: shown, not editable.
    QVERIFY(!geometry.positionBox(0, 0)->isEnabled());

    // An orthogonal array at lambda/2: the pairs between A1..A3 are longer.
    QSignalSpy previews(&geometry, &GeometryEditor::previewArrayChanged);
    QVERIFY(
        document.setValues({{"array.kind", std::int32_t{1}}, {"array.spacing_factor", 1.0}}, QStringLiteral("ortho")));
    QVERIFY(previews.count() >= 1);
    QVERIFY2(geometry.ambiguousText().contains(QStringLiteral("(2,1), (3,2), (1,3)")),
             qPrintable(geometry.ambiguousText()));
    QVERIFY(geometry.issuesText().contains(QStringLiteral("ambiguous")));
    QCOMPARE(geometry.pairsTable()->item(0, GeometryEditor::AmbiguousColumn)->text(), QStringLiteral("yes"));
    QCOMPARE(geometry.pairsTable()->item(3, GeometryEditor::AmbiguousColumn)->text(), QStringLiteral("no"));

    // Custom positions in one plane fail the rank check.
    QVERIFY(document.setValues({{"array.kind", std::int32_t{2}},
                                {"array.a1_z_mm", 0.0},
                                {"array.a2_z_mm", 0.0},
                                {"array.a3_z_mm", 0.0},
                                {"array.a4_z_mm", 0.0}},
                               QStringLiteral("flat")));
    QVERIFY(geometry.positionBox(3, 2)->isEnabled());
    QVERIFY(!geometry.shownArray());
    QVERIFY2(geometry.rankText().contains(QStringLiteral("do not span 3D")), qPrintable(geometry.rankText()));
    // Two antennas in one place: named.
    QVERIFY(document.setValues({{"array.a2_x_mm", real(document.value("array.a1_x_mm"))},
                                {"array.a2_y_mm", real(document.value("array.a1_y_mm"))}},
                               QStringLiteral("coincide")));
    QVERIFY2(geometry.rankText().contains(QStringLiteral("A1 and A2 coincide")), qPrintable(geometry.rankText()));
}

void TestConfigEditor::geometryEditorEditsPositionsAndBiases()
{
    OnlineEditor online;
    GeometryEditor &geometry = *online.editor.geometryEditor();
    ConfigDocument &document = online.document;
    // "Edit as custom" starts from the derived positions, as one undo step.
    const ArrayGeometry::Positions rta = geometry.shownArray()->positions();
    geometry.findChild<QPushButton *>(QStringLiteral("geometryMakeCustom"))->click();
    QCOMPARE(std::get<std::int32_t>(document.value("array.kind")), 2);
    QCOMPARE(document.undoStack().count(), 1);
    QVERIFY(geometry.shownArray());
    QVERIFY(geometry.shownArray()->positions()[3].isApprox(rta[3]));

    QDoubleSpinBox *a4z = geometry.positionBox(3, 2);
    QVERIFY(a4z->isEnabled());
    QSignalSpy previews(&geometry, &GeometryEditor::previewArrayChanged);
    a4z->setValue(a4z->value() + 2.0);
    emit a4z->editingFinished();
    QCOMPARE(document.state("array.a4_z_mm"), ParameterSyncState::Pending);
    QCOMPARE(previews.count(), 1);
    // The box shows two decimals: the value typed is what is stored.
    QVERIFY(std::abs(geometry.shownArray()->positions()[3].z() * 1000.0 - a4z->value()) < 1e-9);
    QVERIFY(std::abs(a4z->value() - (rta[3].z() * 1000.0 + 2.0)) < 0.01);
    // A box left as shown is not an edit (its rounding must not be one).
    emit geometry.positionBox(0, 0)->editingFinished();
    QCOMPARE(document.state("array.a1_x_mm"), ParameterSyncState::Synced);
    QCOMPARE(document.undoStack().count(), 2);

    QTableWidget *pairs = geometry.pairsTable();
    pairs->item(0, GeometryEditor::BiasColumn)->setText(QStringLiteral("2.5"));
    QCOMPARE(real(document.value("pdoa.bias_21_deg")), 2.5);
    QCOMPARE(document.state("pdoa.bias_21_deg"), ParameterSyncState::Pending);
    pairs->item(1, GeometryEditor::BiasColumn)->setText(QStringLiteral("400"));
    QCOMPARE(real(document.value("pdoa.bias_32_deg")), 0.0);
    QCOMPARE(pairs->item(1, GeometryEditor::BiasColumn)->text(), QStringLiteral("0"));
    QVERIFY(geometry.issuesText().contains(QStringLiteral("pdoa.bias_32_deg must be within")));
}

void TestConfigEditor::whatIfShowsALoweredThresholdMaskingRows()
{
    OnlineEditor online;
    ConfigDocument &document = online.document;
    WhatIfView whatIf(document, online.selection);

    // A direction whose largest used phase difference is well above 90 deg.
    const auto largestUsed = [](const NeighbourSample &candidate) {
        double largestDeg = 0.0;
        for (const PairRow &row : candidate.station.rows) {
            if (row.state == RowState::Used)
                largestDeg = std::max(largestDeg, std::abs(radToDeg(row.phaseDifferenceRad)));
        }
        return largestDeg;
    };
    double az = 0.0;
    while (az < 360.0) {
        const double candidate = largestUsed(test::sampleAt(0, 1, 1'000'000, az, 10.0, 3.0));
        if (candidate > 110.0 && candidate < 160.0)
            break;
        az += 7.0;
    }
    const NeighbourSample sample = test::sampleAt(0, 1, 1'000'000, az, 10.0, 3.0);
    const double largest = largestUsed(sample);
    QVERIFY2(largest > 110.0 && largest < 160.0, qPrintable(QString::number(largest)));
    StationSnapshot snapshot;
    snapshot.boards.push_back(test::connectedBoard(0));
    NeighbourView view;
    view.slot = 0;
    view.neighbourId = 1;
    view.latest = sample;
    snapshot.neighbours.push_back(view);

    // The pipeline's side of the preview: the board's estimator, asked by
    // the view, estimates each new sample's phases with the edits too.
    BoardEstimator pipelineEstimator;
    QSignalSpy requests(&whatIf, &WhatIfView::previewRequested);
    connect(&whatIf, &WhatIfView::previewRequested, &whatIf,
            [&pipelineEstimator](int, const std::optional<EstimationSettings> &settings, quint64 generation) {
                pipelineEstimator.setWhatIf(settings, generation);
            });
    const auto nextSample = [&] {
        NeighbourSample &latest = snapshot.neighbours.front().latest;
        latest.hostTimeUs += 50'000;
        latest.whatIf.reset();
        pipelineEstimator.applyWhatIf(latest);
        whatIf.refresh(snapshot);
    };

    whatIf.refresh(snapshot);
    QVERIFY(!whatIf.liveEstimate()); // nothing selected yet
    online.selection.select(NeighbourKey{0, 1});
    whatIf.refresh(snapshot);
    QVERIFY(whatIf.liveEstimate() && whatIf.editedEstimate());
    QCOMPARE(whatIf.editedEstimate()->mask, whatIf.liveEstimate()->mask);
    QVERIFY(whatIf.summaryText().contains(QStringLiteral("No unwritten edits")));

    // Lower the threshold below the largest used difference: the preview
    // masks that row at once, before anything is written.
    const double threshold = std::floor(largest) - 5.0;
    QVERIFY(document.setValue(kThreshold, threshold));
    QVERIFY(!requests.isEmpty());
    QCOMPARE(requests.last().at(0).toInt(), 0);
    // Until a sample estimated with this version of the edits comes, the
    // view says it waits rather than showing an old preview.
    QVERIFY(!whatIf.editedEstimate());
    QVERIFY2(whatIf.summaryText().contains(QStringLiteral("Waiting for the next RPP")),
             qPrintable(whatIf.summaryText()));
    nextSample();
    QVERIFY(whatIf.editedEstimate());
    QVERIFY(whatIf.editedEstimate()->mask != whatIf.liveEstimate()->mask);
    auto *table = whatIf.findChild<QTableWidget *>(QStringLiteral("whatIfTable"));
    int maskedByThreshold = 0;
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        const PairRow &now = whatIf.liveEstimate()->rows[pair];
        const PairRow &edited = whatIf.editedEstimate()->rows[pair];
        const bool expectMasked = now.state == RowState::Used && std::abs(radToDeg(now.phaseDifferenceRad)) > threshold;
        QCOMPARE(edited.state == RowState::MaskedThreshold && now.state == RowState::Used, expectMasked);
        if (expectMasked) {
            ++maskedByThreshold;
            QCOMPARE(table->item(int(pair), WhatIfView::RowEditedColumn)->text(), QStringLiteral("masked (threshold)"));
        }
    }
    QVERIFY(maskedByThreshold >= 1);
    QVERIFY2(whatIf.summaryText().contains(QStringLiteral("%1 row(s) change").arg(maskedByThreshold)),
             qPrintable(whatIf.summaryText()));
    auto *maskNow = whatIf.findChild<QLabel *>(QStringLiteral("whatIfMaskNow"));
    auto *maskEdited = whatIf.findChild<QLabel *>(QStringLiteral("whatIfMaskEdited"));
    QVERIFY(maskNow->text() != maskEdited->text());

    // Undo: the preview is the live estimate again, and the pipeline is
    // told to stop previewing.
    document.undoStack().undo();
    QCOMPARE(whatIf.editedEstimate()->mask, whatIf.liveEstimate()->mask);
    QVERIFY(!requests.last().at(1).value<std::optional<EstimationSettings>>().has_value());
    nextSample();
    QVERIFY(!snapshot.neighbours.front().latest.whatIf);
    // Another board's neighbour is not previewed.
    online.selection.select(NeighbourKey{1, 1});
    whatIf.refresh(snapshot);
    QVERIFY(!whatIf.liveEstimate());
}

QTEST_MAIN(TestConfigEditor)
#include "test_config_editor.moc"
