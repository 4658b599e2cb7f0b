// The Connections dock of the station window on real ports: pseudo-terminals
// from `reloki sim --pty` (a ReLoki board) and from openpty() here (a port
// with no board behind it), driven through the dock's own widgets; and what
// the window says and shows while a board is away.

#include "ConnectionsPanel.h"
#include "LogPanel.h"
#include "MainWindow.h"
#include "MaskedRowsView.h"
#include "NeighbourTableModel.h"
#include "PipelineHost.h"
#include "SimProcess.h"
#include "StationState.h"

#include <QCompleter>
#include <QDateTime>
#include <QLabel>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QRegularExpression>
#include <QScrollBar>
#include <QTabBar>
#include <QTableView>
#include <QTableWidget>
#include <QTest>
#include <QTreeWidget>

#include <pty.h>
#include <unistd.h>

#include <memory>

using namespace reloki;

namespace {

constexpr int kBoardTimeoutMs = 20000;

/// A pseudo-terminal held open by the test: its far end is a port that no
/// board writes to unless the test does.
class QuietTerminal {
public:
    QuietTerminal()
    {
        char name[256] = {};
        if (::openpty(&m_master, &m_slave, name, nullptr, nullptr) == 0)
            m_path = QString::fromLocal8Bit(name);
    }
    ~QuietTerminal()
    {
        if (m_master >= 0)
            ::close(m_master);
        if (m_slave >= 0)
            ::close(m_slave);
    }
    QuietTerminal(const QuietTerminal &) = delete;
    QuietTerminal &operator=(const QuietTerminal &) = delete;
    const QString &path() const { return m_path; }
    /// Bytes as a console would send them, toward the station.
    bool send(const QByteArray &bytes) const
    {
        return ::write(m_master, bytes.constData(), static_cast<std::size_t>(bytes.size())) == bytes.size();
    }

private:
    int m_master = -1;
    int m_slave = -1;
    QString m_path;
};

/// The window on its own pipeline, with the placeholder scene.
struct Station {
    Station()
    {
        pipeline = std::make_unique<PipelineHost>(state);
        window = std::make_unique<MainWindow>(StationOptions{}, state, *pipeline, SceneBackend::Placeholder);
        window->resize(1366, 768);
        window->show();
    }
    ~Station()
    {
        window.reset();
        pipeline->shutdown();
    }
    ConnectionsPanel &panel() const { return *window->connectionsPanel(); }
    QTreeWidget &boards() const { return *panel().findChild<QTreeWidget *>(QStringLiteral("boardList")); }
    QStringList logLines() const { return window->findChild<LogPanel *>()->shownLines(); }
    bool logHas(const QString &text) const { return logLines().join(QLatin1Char('\n')).contains(text); }
    /// The board list's text in `column` of the row of `slot`.
    QString boardCell(int slot, const QString &header) const
    {
        QTreeWidget &list = boards();
        int column = -1;
        for (int c = 0; c < list.columnCount(); ++c)
            if (list.headerItem()->text(c) == header)
                column = c;
        for (int row = 0; row < list.topLevelItemCount(); ++row) {
            QTreeWidgetItem *item = list.topLevelItem(row);
            if (item->data(0, Qt::UserRole).toInt() == slot && column >= 0)
                return item->text(column);
        }
        return {};
    }

    StationState state;
    std::unique_ptr<PipelineHost> pipeline;
    std::unique_ptr<MainWindow> window;
};

} // namespace

class TestStationConnections : public QObject {
    Q_OBJECT
private slots:
    void aPortWithNoBoardSaysSoWithWhatItSent();
    void opensATypedPathAndTakesBackABoardUnderANewName();
    void movesABoardToAnotherPort();
    void theLogFollowsNewLinesUnlessScrolledUp();
    void aBoardAwayIsSaidInPlainWordsAndItsDataGreyed();
};

void TestStationConnections::aPortWithNoBoardSaysSoWithWhatItSent()
{
    QuietTerminal console;
    QVERIFY(!console.path().isEmpty());
    Station station;
    SerialLinkSettings settings;
    settings.portName = console.path();
    station.pipeline->addSerialBoard(settings);
    QTRY_COMPARE_WITH_TIMEOUT(station.boardCell(0, QStringLiteral("State")), QStringLiteral("handshaking"), 5000);
    QVERIFY(console.send(QByteArrayLiteral("\r\nlogin: ")));

    const QString expected = QStringLiteral("no frames from this port for");
    QTRY_VERIFY2_WITH_TIMEOUT(station.logHas(expected), qPrintable(station.logLines().join(QLatin1Char('\n'))),
                              kBoardTimeoutMs);
    QVERIFY(station.logHas(QStringLiteral("is a ReLoki board on it?")));
    QVERIFY2(station.logHas(QStringLiteral("9 byte(s) received, 9 of them garbage")),
             qPrintable(station.logLines().join(QLatin1Char('\n'))));
    // The dock says it on the board's row too, not only the log.
    QVERIFY(station.boardCell(0, QStringLiteral("Last error")).contains(expected));
}

namespace {

QStringList simArguments()
{
    // The same seed serves the same board (id and USB serial) from every process.
    return {QStringLiteral("--seed"), QStringLiteral("7"), QStringLiteral("--duration"), QStringLiteral("120")};
}

/// Types `path` into the dock's path field as a user does.
void typePath(ConnectionsPanel &panel, const QString &path)
{
    auto *edit = panel.findChild<QLineEdit *>(QStringLiteral("portPathEdit"));
    QVERIFY(edit);
    edit->clear();
    QTest::keyClicks(edit, path);
    QCOMPARE(edit->text(), path);
}

/// Adds the simulated board's port to the station and waits until it is connected.
void connectBoard(Station &station, test::SimProcess &board)
{
    QVERIFY2(!board.path().isEmpty(), qPrintable(board.firstLine()));
    SerialLinkSettings settings;
    settings.portName = board.path();
    station.pipeline->addSerialBoard(settings);
    QTRY_COMPARE_WITH_TIMEOUT(station.boardCell(0, QStringLiteral("State")), QStringLiteral("connected"),
                              kBoardTimeoutMs);
}

void clickButton(ConnectionsPanel &panel, const char *name)
{
    auto *button = panel.findChild<QPushButton *>(QString::fromLatin1(name));
    QVERIFY(button);
    QVERIFY(button->isEnabled());
    QTest::mouseClick(button, Qt::LeftButton);
}

} // namespace

void TestStationConnections::opensATypedPathAndTakesBackABoardUnderANewName()
{
    Station station;
    auto *edit = station.panel().findChild<QLineEdit *>(QStringLiteral("portPathEdit"));
    QVERIFY2(edit, "the dock has no field to type a port into");
    // The field completes paths the port list does not show.
    QVERIFY(edit->completer());
    edit->setFocus();
    QTest::keyClicks(edit, QStringLiteral("/dev/pt"));
    QTRY_VERIFY_WITH_TIMEOUT(edit->completer()->completionCount() > 0, 5000);
    QStringList completions;
    for (int row = 0; edit->completer()->setCurrentRow(row); ++row)
        completions << edit->completer()->currentCompletion();
    QVERIFY2(completions.contains(QStringLiteral("/dev/pts")), qPrintable(completions.join(QLatin1Char(' '))));

    auto first = std::make_unique<test::SimProcess>(simArguments());
    QVERIFY2(!first->path().isEmpty(), qPrintable(first->firstLine()));
    typePath(station.panel(), first->path());
    clickButton(station.panel(), "openPathButton");
    QTRY_COMPARE_WITH_TIMEOUT(station.boardCell(0, QStringLiteral("State")), QStringLiteral("connected"),
                              kBoardTimeoutMs);
    QCOMPARE(station.boardCell(0, QStringLiteral("Board")), QStringLiteral("3"));
    // The protocol as docs/protocol.md names it, not the raw number.
    QVERIFY2(station.boardCell(0, QStringLiteral("Firmware")).contains(QStringLiteral("(protocol 1.0)")),
             qPrintable(station.boardCell(0, QStringLiteral("Firmware"))));

    // The board goes away; it comes back on a pseudo-terminal of another
    // name (started first, so that it cannot take the old one's number).
    test::SimProcess second(simArguments());
    QVERIFY2(!second.path().isEmpty(), qPrintable(second.firstLine()));
    first.reset();
    QTRY_COMPARE_WITH_TIMEOUT(station.boardCell(0, QStringLiteral("State")), QStringLiteral("reconnecting"), 10000);
    QVERIFY(second.path() != station.boardCell(0, QStringLiteral("Link")));
    typePath(station.panel(), second.path());
    clickButton(station.panel(), "openPathButton");

    // Same board id and USB serial: it takes its slot again, on the new port.
    QTRY_COMPARE_WITH_TIMEOUT(station.boardCell(0, QStringLiteral("Link")), second.path(), kBoardTimeoutMs);
    QTRY_COMPARE_WITH_TIMEOUT(station.boardCell(0, QStringLiteral("State")), QStringLiteral("connected"),
                              kBoardTimeoutMs);
    QCOMPARE(station.boards().topLevelItemCount(), 1);
    QVERIFY(station.logHas(QStringLiteral("it takes its place again")));
}

void TestStationConnections::movesABoardToAnotherPort()
{
    Station station;
    auto first = std::make_unique<test::SimProcess>(simArguments());
    connectBoard(station, *first);
    if (QTest::currentTestFailed())
        return;
    test::SimProcess second(simArguments());
    QVERIFY2(!second.path().isEmpty(), qPrintable(second.firstLine()));
    first.reset();
    QTRY_COMPARE_WITH_TIMEOUT(station.boardCell(0, QStringLiteral("State")), QStringLiteral("reconnecting"), 10000);

    QTreeWidget &boards = station.boards();
    boards.setFocus();
    QTest::keyClick(&boards, Qt::Key_Home);
    QCOMPARE(boards.currentItem(), boards.topLevelItem(0));
    typePath(station.panel(), second.path());
    clickButton(station.panel(), "movePortButton");
    QTRY_COMPARE_WITH_TIMEOUT(station.boardCell(0, QStringLiteral("Link")), second.path(), 5000);
    QTRY_COMPARE_WITH_TIMEOUT(station.boardCell(0, QStringLiteral("State")), QStringLiteral("connected"),
                              kBoardTimeoutMs);
    QCOMPARE(station.boards().topLevelItemCount(), 1);
}

namespace {

/// Clicks the tab of a tabbed dock, as a user raises it.
void raiseDockTab(QWidget &window, const QString &title)
{
    for (QTabBar *bar : window.findChildren<QTabBar *>()) {
        for (int tab = 0; tab < bar->count(); ++tab) {
            if (bar->tabText(tab) == title) {
                QTest::mouseClick(bar, Qt::LeftButton, {}, bar->tabRect(tab).center());
                return;
            }
        }
    }
    QFAIL(qPrintable(QStringLiteral("no dock tab %1").arg(title)));
}

void addLogLines(StationState &state, const QString &what, int count)
{
    for (int line = 0; line < count; ++line)
        state.addLog({QDateTime::currentMSecsSinceEpoch() * 1000, -1, proto::Severity::Info,
                      QStringLiteral("%1 %2").arg(what).arg(line)});
}

bool isGrey(const QVariant &foreground)
{
    const QColor colour = foreground.value<QBrush>().color();
    return foreground.isValid() && colour.red() == colour.green() && colour.green() == colour.blue() &&
           colour.red() > 60;
}

/// The first line of `lines` that `pattern` matches, or an empty string.
QString lineMatching(const QStringList &lines, const QRegularExpression &pattern)
{
    for (const QString &line : lines)
        if (pattern.match(line).hasMatch())
            return line;
    return {};
}

} // namespace

void TestStationConnections::theLogFollowsNewLinesUnlessScrolledUp()
{
    Station station;
    // A long log, written while its tab is behind Board health: raised, it
    // shows the newest lines, and it follows new ones...
    addLogLines(station.state, QStringLiteral("earlier line"), 300);
    QTest::qWait(200);
    raiseDockTab(*station.window, QStringLiteral("Log"));
    auto *logText = station.window->findChild<QPlainTextEdit *>(QStringLiteral("logText"));
    QVERIFY(logText);
    QScrollBar *logBar = logText->verticalScrollBar();
    QTRY_VERIFY_WITH_TIMEOUT(logBar->maximum() > 0 && logBar->value() == logBar->maximum(), 2000);
    addLogLines(station.state, QStringLiteral("later line"), 50);
    QTRY_VERIFY_WITH_TIMEOUT(station.logHas(QStringLiteral("later line 49")), 2000);
    QTRY_COMPARE_WITH_TIMEOUT(logBar->value(), logBar->maximum(), 2000);
    // ...unless the user has scrolled up to read.
    QTest::keyClick(logBar, Qt::Key_Home);
    QCOMPARE(logBar->value(), 0);
    addLogLines(station.state, QStringLiteral("read later"), 20);
    QTRY_VERIFY_WITH_TIMEOUT(station.logHas(QStringLiteral("read later 19")), 2000);
    QCOMPARE(logBar->value(), 0);
    QTest::keyClick(logBar, Qt::Key_End);
    addLogLines(station.state, QStringLiteral("after reading"), 20);
    QTRY_VERIFY_WITH_TIMEOUT(station.logHas(QStringLiteral("after reading 19")), 2000);
    QTRY_COMPARE_WITH_TIMEOUT(logBar->value(), logBar->maximum(), 2000);
}

void TestStationConnections::aBoardAwayIsSaidInPlainWordsAndItsDataGreyed()
{
    Station station;
    auto first = std::make_unique<test::SimProcess>(simArguments());
    connectBoard(station, *first);
    if (QTest::currentTestFailed())
        return;

    raiseDockTab(*station.window, QStringLiteral("Log"));
    auto *logText = station.window->findChild<QPlainTextEdit *>(QStringLiteral("logText"));
    QVERIFY(logText);
    QScrollBar *logBar = logText->verticalScrollBar();

    // The board's neighbours, one selected, and its parameters read.
    auto *model = station.window->findChild<NeighbourTableModel *>(QStringLiteral("neighbourTableModel"));
    QVERIFY(model);
    QTRY_VERIFY_WITH_TIMEOUT(model->rowCount() > 0, kBoardTimeoutMs);
    auto *tableView = station.window->findChild<QTableView *>(QStringLiteral("neighbourTableView"));
    QVERIFY(tableView);
    QTest::mouseClick(tableView->viewport(), Qt::LeftButton, {},
                      tableView->visualRect(model->index(0, NeighbourTableModel::IdColumn)).center());
    auto *badge = station.window->findChild<QLabel *>(QStringLiteral("maskedRowsBadge"));
    QVERIFY(badge);
    QTRY_VERIFY_WITH_TIMEOUT(badge->text().contains(QStringLiteral("agree")) ||
                                 badge->text().contains(QStringLiteral("DISAGREE")),
                             kBoardTimeoutMs);
    auto *configState = station.window->findChild<QLabel *>(QStringLiteral("configPending"));
    QVERIFY(configState);
    QTRY_VERIFY2_WITH_TIMEOUT(configState->text().contains(QStringLiteral("Synced")), qPrintable(configState->text()),
                              kBoardTimeoutMs);
    const auto statusOfFirstRow = [model] {
        return model->index(0, NeighbourTableModel::StatusColumn).data().toString();
    };

    // Unplugged (its pseudo-terminal goes; the one it comes back on is
    // made first, so that it cannot take the old one's number).
    test::SimProcess second(simArguments());
    QVERIFY2(!second.path().isEmpty(), qPrintable(second.firstLine()));
    first.reset();
    QTRY_COMPARE_WITH_TIMEOUT(station.boardCell(0, QStringLiteral("State")), QStringLiteral("reconnecting"), 10000);

    // Plain words, the time, and the system's own text as the detail.
    const QRegularExpression lost(QStringLiteral("board 3 lost at \\d\\d:\\d\\d:\\d\\d: .*\\(detail: (.+)\\)$"));
    QTRY_VERIFY2_WITH_TIMEOUT(!lineMatching(station.logLines(), lost).isEmpty(),
                              qPrintable(station.logLines().mid(station.logLines().size() - 8).join(QLatin1Char('\n'))),
                              2000);
    const QString lostLine = lineMatching(station.logLines(), lost);
    const QString detail = lost.match(lostLine).captured(1);
    for (const QString &line : station.logLines())
        QVERIFY2(line == lostLine || !line.contains(detail), qPrintable(line));
    QVERIFY2(station.boardCell(0, QStringLiteral("Last error")).startsWith(QStringLiteral("board 3 lost at")),
             qPrintable(station.boardCell(0, QStringLiteral("Last error"))));
    // The newest line is in view.
    QTRY_COMPARE_WITH_TIMEOUT(logBar->value(), logBar->maximum(), 2000);

    // Everything the board reported is greyed and says how old it is, at once.
    QTRY_VERIFY2_WITH_TIMEOUT(statusOfFirstRow().contains(QStringLiteral("board 3 away")),
                              qPrintable(statusOfFirstRow()), 1000);
    QVERIFY2(statusOfFirstRow().contains(QRegularExpression(QStringLiteral("last seen \\d+ s ago"))),
             qPrintable(statusOfFirstRow()));
    for (int column = 0; column < NeighbourTableModel::ColumnCount; ++column)
        QVERIFY2(isGrey(model->index(0, column).data(Qt::ForegroundRole)), qPrintable(QString::number(column)));
    QTRY_VERIFY2_WITH_TIMEOUT(badge->text().contains(QStringLiteral("board 3 away")), qPrintable(badge->text()), 1000);
    QVERIFY(!badge->text().contains(QStringLiteral("agree")));
    QVERIFY2(badge->text().contains(QRegularExpression(QStringLiteral("last seen \\d+ s ago"))),
             qPrintable(badge->text()));
    auto *maskedTable = station.window->findChild<QTableWidget *>(QStringLiteral("maskedRowsTable"));
    QVERIFY(maskedTable);
    for (int row = 0; row < maskedTable->rowCount(); ++row)
        QVERIFY2(isGrey(maskedTable->item(row, MaskedRowsView::StateColumn)->data(Qt::ForegroundRole)),
                 qPrintable(maskedTable->item(row, MaskedRowsView::StateColumn)->text()));
    QTRY_VERIFY2_WITH_TIMEOUT(configState->text().contains(QStringLiteral("board 3 away")),
                              qPrintable(configState->text()), 1000);
    QVERIFY(!configState->text().contains(QStringLiteral("Synced")));
    // The what-if of the edited board greyed the same way, and the status
    // bar counts none of its neighbours as live.
    auto *whatIf = station.window->findChild<QTableWidget *>(QStringLiteral("whatIfTable"));
    auto *whatIfSummary = station.window->findChild<QLabel *>(QStringLiteral("whatIfSummary"));
    QVERIFY(whatIf && whatIfSummary);
    QTRY_VERIFY2_WITH_TIMEOUT(whatIfSummary->text().contains(QStringLiteral("Board 3 away")),
                              qPrintable(whatIfSummary->text()), 1000);
    for (int row = 0; row < whatIf->rowCount(); ++row)
        for (int column = 0; column < whatIf->columnCount(); ++column)
            QVERIFY2(isGrey(whatIf->item(row, column)->data(Qt::ForegroundRole)),
                     qPrintable(QStringLiteral("%1, %2").arg(row).arg(column)));
    auto *status = station.window->findChild<QLabel *>(QStringLiteral("connectionStatus"));
    QVERIFY(status);
    QVERIFY2(status->text().endsWith(QStringLiteral(" 0 live neighbour(s)")), qPrintable(status->text()));

    // Back (on its new port): said with how long it was away, and live again.
    typePath(station.panel(), second.path());
    clickButton(station.panel(), "openPathButton");
    const QRegularExpression back(QStringLiteral("board 3 back at \\d\\d:\\d\\d:\\d\\d after \\d+ s"));
    QTRY_VERIFY2_WITH_TIMEOUT(!lineMatching(station.logLines(), back).isEmpty(),
                              qPrintable(station.logLines().mid(station.logLines().size() - 8).join(QLatin1Char('\n'))),
                              kBoardTimeoutMs);
    QTRY_VERIFY2_WITH_TIMEOUT(!statusOfFirstRow().contains(QStringLiteral("away")), qPrintable(statusOfFirstRow()),
                              kBoardTimeoutMs);
    QTRY_VERIFY2_WITH_TIMEOUT(!badge->text().contains(QStringLiteral("away")), qPrintable(badge->text()),
                              kBoardTimeoutMs);
    QTRY_VERIFY2_WITH_TIMEOUT(!configState->text().contains(QStringLiteral("away")), qPrintable(configState->text()),
                              kBoardTimeoutMs);
}

QTEST_MAIN(TestStationConnections)
#include "test_station_connections.moc"
