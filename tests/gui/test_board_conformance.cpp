// Tools > Board conformance… in the station window, on a board served by
// `reloki sim --pty`: the dialog checks the board the window is connected
// to against docs/protocol.md, with progress, while the live session goes
// on; the clean simulator passes every requirement, and a misbehaving one
// fails its own.

#include "BoardConformanceDialog.h"
#include "MainWindow.h"
#include "PipelineHost.h"
#include "SimProcess.h"
#include "StationState.h"

#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QDateTime>
#include <QImage>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QTest>

#include <map>
#include <memory>

using namespace reloki;

namespace {

constexpr int kBoardTimeoutMs = 20000;

struct Station {
    explicit Station(const QString &port)
    {
        pipeline = std::make_unique<PipelineHost>(state);
        window = std::make_unique<MainWindow>(StationOptions{}, state, *pipeline, SceneBackend::Placeholder);
        window->resize(1366, 768);
        window->show();
        SerialLinkSettings settings;
        settings.portName = port;
        pipeline->addSerialBoard(settings);
    }
    ~Station()
    {
        window.reset();
        pipeline->shutdown();
    }
    /// The board in slot 0 is connected and the window lists it.
    bool boardConnected() const
    {
        const StationSnapshot snapshot = now();
        return !snapshot.boards.empty() && snapshot.boards.front().state == BoardState::Connected &&
               snapshot.boards.front().info.has_value();
    }
    StationSnapshot now() const { return state.snapshot(QDateTime::currentMSecsSinceEpoch() * 1000, 1'000'000); }
    /// Tools > Board conformance… as the menu bar holds it.
    BoardConformanceDialog *openDialog() const
    {
        QMenu *tools = nullptr;
        for (QAction *entry : window->menuBar()->actions()) {
            if (entry->menu() && entry->text().remove(QLatin1Char('&')) == QStringLiteral("Tools"))
                tools = entry->menu();
        }
        if (!tools)
            return nullptr;
        for (QAction *action : tools->actions()) {
            if (action->text().remove(QLatin1Char('&')) == QStringLiteral("Board conformance…")) {
                action->trigger();
                return window->findChild<BoardConformanceDialog *>(QStringLiteral("boardConformanceDialog"));
            }
        }
        return nullptr;
    }

    StationState state;
    std::unique_ptr<PipelineHost> pipeline;
    std::unique_ptr<MainWindow> window;
};

QStringList simArguments(const QStringList &more = {})
{
    return QStringList{QStringLiteral("--seed"), QStringLiteral("7"), QStringLiteral("--duration"),
                       QStringLiteral("120")} +
           more;
}

/// Rows of the report: "R7" -> (result, seen).
std::map<QString, std::pair<QString, QString>> reportRows(const QTableWidget &report)
{
    std::map<QString, std::pair<QString, QString>> rows;
    for (int row = 0; row < report.rowCount(); ++row) {
        const auto text = [&](int column) {
            return report.item(row, column) ? report.item(row, column)->text() : QString();
        };
        rows[text(0)] = {text(1), text(2)};
    }
    return rows;
}

QString describe(const QTableWidget &report)
{
    QStringList lines;
    for (const auto &[id, row] : reportRows(report))
        lines << id + QLatin1Char(' ') + row.first + QLatin1Char(' ') + row.second;
    return lines.join(QLatin1Char('\n'));
}

/// Sets the dialog up for a short listen and runs it on the board listed.
void runChecks(BoardConformanceDialog &dialog, bool allowWrites)
{
    auto *board = dialog.findChild<QComboBox *>(QStringLiteral("conformanceBoard"));
    QVERIFY(board);
    QTRY_VERIFY_WITH_TIMEOUT(board->count() == 1, 5000);
    QVERIFY2(board->currentText().contains(QStringLiteral("Board 3")), qPrintable(board->currentText()));
    auto *writes = dialog.findChild<QCheckBox *>(QStringLiteral("conformanceAllowWrites"));
    QVERIFY(writes);
    QVERIFY2(!writes->isChecked(), "writes are allowed only when the user says so");
    QCOMPARE(writes->text(), QStringLiteral("Allow writes (parameters restored afterwards)"));
    if (allowWrites)
        QTest::mouseClick(writes, Qt::LeftButton, {}, QPoint(8, writes->height() / 2));
    QCOMPARE(writes->isChecked(), allowWrites);
    auto *listen = dialog.findChild<QSpinBox *>(QStringLiteral("conformanceListen"));
    QVERIFY(listen);
    listen->setValue(4);
    auto *run = dialog.findChild<QPushButton *>(QStringLiteral("conformanceRun"));
    QVERIFY(run);
    QVERIFY(run->isEnabled());
    QTest::mouseClick(run, Qt::LeftButton);
}

/// The window at each laptop and desktop size with the dialog over it,
/// as DIR/board-conformance-WxH.png (docs/station.md's pictures).
void saveScreenshots(Station &station, BoardConformanceDialog &dialog, const QString &dir)
{
    for (const QSize size : {QSize(1366, 768), QSize(1920, 1080)}) {
        station.window->resize(size);
        const QSize dialogSize = size.width() < 1600 ? QSize(820, 620) : QSize(1000, 780);
        dialog.resize(dialogSize);
        QTest::qWait(400);
        QImage image(size, QImage::Format_ARGB32);
        image.fill(Qt::white);
        station.window->render(&image);
        dialog.render(&image,
                      QPoint((size.width() - dialogSize.width()) / 2, (size.height() - dialogSize.height()) / 2));
        const QString path = dir + QStringLiteral("/board-conformance-%1x%2.png").arg(size.width()).arg(size.height());
        QVERIFY2(image.save(path), qPrintable(path));
    }
}

} // namespace

class TestBoardConformance : public QObject {
    Q_OBJECT
private slots:
    void theCleanSimulatorPassesEveryRequirementWhileTheWindowRuns();
    void aBoardThatMisbehavesFailsItsRequirement();
};

void TestBoardConformance::theCleanSimulatorPassesEveryRequirementWhileTheWindowRuns()
{
    test::SimProcess sim(simArguments());
    QVERIFY2(!sim.path().isEmpty(), qPrintable(sim.firstLine()));
    Station station(sim.path());
    QTRY_VERIFY_WITH_TIMEOUT(station.boardConnected(), kBoardTimeoutMs);

    BoardConformanceDialog *dialog = station.openDialog();
    QVERIFY2(dialog, "Tools has no Board conformance… that opens the dialog");
    QTRY_VERIFY(dialog->isVisible());
    runChecks(*dialog, true);
    if (QTest::currentTestFailed())
        return;

    auto *progress = dialog->findChild<QProgressBar *>(QStringLiteral("conformanceProgress"));
    auto *report = dialog->findChild<QTableWidget *>(QStringLiteral("conformanceReport"));
    auto *status = dialog->findChild<QLabel *>(QStringLiteral("conformanceStatus"));
    QVERIFY(progress && report && status);
    // Progress while it runs, and the window's own views go on meanwhile.
    QTRY_VERIFY_WITH_TIMEOUT(dialog->isRunning(), 5000);
    QTRY_VERIFY_WITH_TIMEOUT(progress->value() > progress->minimum(), 10000);
    const std::uint64_t versionBefore = station.now().version;
    QTRY_VERIFY_WITH_TIMEOUT(station.now().version > versionBefore, 5000);

    QTRY_VERIFY_WITH_TIMEOUT(!dialog->isRunning(), 90000);
    const auto rows = reportRows(*report);
    QCOMPARE(rows.size(), std::size_t{22});
    for (const auto &[id, row] : rows)
        QVERIFY2(row.first == QStringLiteral("pass"), qPrintable(describe(*report)));
    QVERIFY2(rows.at(QStringLiteral("R18")).second.contains(QStringLiteral("param_save")),
             qPrintable(describe(*report)));
    QVERIFY2(status->text().contains(QStringLiteral("Board 3")) && status->text().contains(QStringLiteral("22 of 22")),
             qPrintable(status->text()));
    QCOMPARE(progress->value(), progress->maximum());
    if (const QByteArray dir = qgetenv("RELOKI_CONFORMANCE_SCREENSHOT"); !dir.isEmpty())
        saveScreenshots(station, *dialog, QString::fromLocal8Bit(dir));
    // The live session kept the board, and has it back as it was.
    QTRY_VERIFY_WITH_TIMEOUT(station.boardConnected(), kBoardTimeoutMs);
}

void TestBoardConformance::aBoardThatMisbehavesFailsItsRequirement()
{
    test::SimProcess sim(simArguments({QStringLiteral("--misbehave"), QStringLiteral("silent-on-malformed")}));
    QVERIFY2(!sim.path().isEmpty(), qPrintable(sim.firstLine()));
    Station station(sim.path());
    QTRY_VERIFY_WITH_TIMEOUT(station.boardConnected(), kBoardTimeoutMs);
    BoardConformanceDialog *dialog = station.openDialog();
    QVERIFY(dialog);
    runChecks(*dialog, false);
    if (QTest::currentTestFailed())
        return;
    QTRY_VERIFY_WITH_TIMEOUT(dialog->isRunning(), 5000);
    QTRY_VERIFY_WITH_TIMEOUT(!dialog->isRunning(), 90000);
    auto *report = dialog->findChild<QTableWidget *>(QStringLiteral("conformanceReport"));
    const auto rows = reportRows(*report);
    for (const auto &[id, row] : rows)
        QVERIFY2(row.first == (id == QStringLiteral("R17") ? QStringLiteral("fail") : QStringLiteral("pass")),
                 qPrintable(describe(*report)));
    QVERIFY2(rows.at(QStringLiteral("R15")).second.contains(QStringLiteral("Allow writes")),
             qPrintable(describe(*report)));
    auto *status = dialog->findChild<QLabel *>(QStringLiteral("conformanceStatus"));
    QVERIFY2(status->text().contains(QStringLiteral("21 of 22")), qPrintable(status->text()));
}

QTEST_MAIN(TestBoardConformance)
#include "test_board_conformance.moc"
