// The Connections dock of the station window on real ports: pseudo-terminals
// from `reloki sim --pty` (a ReLoki board) and from openpty() here (a port
// with no board behind it), driven through the dock's own widgets.

#include "ConnectionsPanel.h"
#include "LogPanel.h"
#include "MainWindow.h"
#include "PipelineHost.h"
#include "SimProcess.h"
#include "StationState.h"

#include <QCompleter>
#include <QLineEdit>
#include <QPushButton>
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
    QVERIFY2(!first->path().isEmpty(), qPrintable(first->firstLine()));
    SerialLinkSettings settings;
    settings.portName = first->path();
    station.pipeline->addSerialBoard(settings);
    QTRY_COMPARE_WITH_TIMEOUT(station.boardCell(0, QStringLiteral("State")), QStringLiteral("connected"),
                              kBoardTimeoutMs);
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

QTEST_MAIN(TestStationConnections)
#include "test_station_connections.moc"
