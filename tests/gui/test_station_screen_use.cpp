// The station window on the screens its users have (Qt's offscreen platform
// told of one screen, with window frames; the test runs once per screen:
// 1366x768, 1600x1000 and 1920x1080): the window uses the screen, the
// columns users read first (the neighbours' range, bearing, rate, last seen
// and status, the masked rows' state and residual, a parameter's value and
// state) are wide enough for their text and in view without a horizontal
// scroll, and the Connections panel shows its ports, path field, boards
// and their buttons without scrolling.

#include "ConfigEditor.h"
#include "ConfigTreeModel.h"
#include "MainWindow.h"
#include "MaskedRowsView.h"
#include "NeighbourTableModel.h"
#include "PaperStation.h"

#include <QAbstractItemModel>
#include <QDockWidget>
#include <QHeaderView>
#include <QPushButton>
#include <QScreen>
#include <QScrollArea>
#include <QScrollBar>
#include <QStyle>
#include <QTableView>
#include <QTableWidget>
#include <QTest>
#include <QTreeView>
#include <QTreeWidget>

#include <algorithm>
#include <memory>

using namespace reloki;

namespace {

using Station = test::PaperStation;

QString sizeText(const QSize &size) { return QStringLiteral("%1x%2").arg(size.width()).arg(size.height()); }

/// The room an item view gives a cell's text: the style's margin either
/// side of it.
int textMargins(const QWidget &view)
{
    return 2 * (view.style()->pixelMetric(QStyle::PM_FocusFrameHMargin, nullptr, &view) + 1);
}

/// The widest line of `text` in `font`.
int textWidth(const QFont &font, const QString &text)
{
    const QFontMetrics metrics(font);
    int widest = 0;
    for (const QString &line : text.split(QLatin1Char('\n')))
        widest = std::max(widest, metrics.horizontalAdvance(line));
    return widest;
}

/// Empty when each of `columns` of `view` is wide enough for its header and
/// every cell's text, and ends inside the viewport (no horizontal scroll
/// needed to read it); else what does not fit.
QString columnProblems(const QAbstractItemView &view, QHeaderView &header, const std::vector<int> &columns)
{
    QStringList problems;
    const QAbstractItemModel &model = *view.model();
    const int headerMargins = 2 * view.style()->pixelMetric(QStyle::PM_HeaderMargin, nullptr, &header);
    const int viewport = view.viewport()->width();
    const int scrolled = header.offset();
    for (int column : columns) {
        const QString title = model.headerData(column, Qt::Horizontal).toString();
        const int size = header.sectionSize(column);
        const int end = header.sectionViewportPosition(column) + scrolled + size;
        if (header.isSectionHidden(column)) {
            problems << QStringLiteral("\"%1\" is hidden").arg(title);
            continue;
        }
        if (end > viewport)
            problems << QStringLiteral("\"%1\" ends at %2, the view is %3 wide").arg(title).arg(end).arg(viewport);
        const int headerNeeds = textWidth(header.font(), title) + headerMargins;
        if (size < headerNeeds)
            problems << QStringLiteral("\"%1\" is %2 wide, its header needs %3").arg(title).arg(size).arg(headerNeeds);
        std::vector<QModelIndex> cells;
        for (int row = 0; row < model.rowCount(); ++row) {
            const QModelIndex index = model.index(row, column);
            cells.push_back(index);
            for (int child = 0; child < model.rowCount(model.index(row, 0)); ++child)
                cells.push_back(model.index(child, column, model.index(row, 0)));
        }
        for (const QModelIndex &index : cells) {
            const QString text = index.data().toString();
            if (text.isEmpty())
                continue;
            const QVariant fontData = index.data(Qt::FontRole);
            const QFont font = fontData.isValid() ? fontData.value<QFont>() : view.font();
            const int needs = textWidth(font, text) + textMargins(view);
            const int has = view.visualRect(index).width();
            if (has < needs) {
                problems << QStringLiteral("\"%1\" is %2 wide where \"%3\" needs %4")
                                .arg(title)
                                .arg(has)
                                .arg(text)
                                .arg(needs);
                break;
            }
        }
    }
    return problems.join(QStringLiteral("; "));
}

QDockWidget *dock(const QMainWindow &window, const char *name)
{
    return window.findChild<QDockWidget *>(QLatin1String(name));
}

/// Whether `widget` is wholly inside `area`'s viewport.
bool inView(const QScrollArea &area, const QWidget &widget)
{
    const QRect rect(widget.mapTo(area.viewport(), QPoint(0, 0)), widget.size());
    return widget.isVisible() && area.viewport()->rect().contains(rect);
}

} // namespace

class TestStationScreenUse : public QObject {
    Q_OBJECT
private slots:
    void initTestCase();
    void theWindowUsesTheScreen();
    void theKeyColumnsFitTheirText();
    void theConnectionsPanelNeedsNoScrolling();

private:
    std::unique_ptr<Station> m_station;
};

void TestStationScreenUse::initTestCase()
{
    qInfo("screen %s, available %s", qPrintable(sizeText(QGuiApplication::primaryScreen()->geometry().size())),
          qPrintable(sizeText(QGuiApplication::primaryScreen()->availableGeometry().size())));
    m_station = std::make_unique<Station>();
    MainWindow &window = *m_station->window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    // With data in every view, so that its contents are what a user sees.
    QTRY_VERIFY_WITH_TIMEOUT(window.lastSnapshot().neighbours.size() >= 4, 15000);
    QTest::qWait(1500);
}

void TestStationScreenUse::theWindowUsesTheScreen()
{
    // Inside the available geometry, frame included, and most of it: on a
    // big screen the window grows with it, as a maximised one would.
    const MainWindow &window = *m_station->window;
    const QRect available = window.screen()->availableGeometry();
    const QRect frame = window.frameGeometry();
    QVERIFY2(available.contains(frame),
             qPrintable(sizeText(frame.size()) + QStringLiteral(" outside ") + sizeText(available.size())));
    QVERIFY2(frame.width() >= available.width() * 9 / 10 && frame.height() >= available.height() * 9 / 10,
             qPrintable(
                 QStringLiteral("a %1 window on a %2 screen").arg(sizeText(frame.size()), sizeText(available.size()))));
}

void TestStationScreenUse::theKeyColumnsFitTheirText()
{
    MainWindow &window = *m_station->window;
    auto *neighbours = window.findChild<QTableView *>(QStringLiteral("neighbourTableView"));
    QVERIFY(neighbours);
    const QString neighbourProblems = columnProblems(
        *neighbours, *neighbours->horizontalHeader(),
        {NeighbourTableModel::IdColumn, NeighbourTableModel::BoardColumn, NeighbourTableModel::RangeColumn,
         NeighbourTableModel::AzimuthColumn, NeighbourTableModel::ElevationColumn, NeighbourTableModel::RateColumn,
         NeighbourTableModel::LastSeenColumn, NeighbourTableModel::StatusColumn});
    QVERIFY2(neighbourProblems.isEmpty(), qPrintable(QStringLiteral("Neighbours: ") + neighbourProblems));

    auto *masked = window.findChild<QTableWidget *>(QStringLiteral("maskedRowsTable"));
    QVERIFY(masked);
    QTRY_VERIFY(!masked->item(0, MaskedRowsView::StateColumn)->text().isEmpty());
    const QString maskedProblems = columnProblems(*masked, *masked->horizontalHeader(),
                                                  {MaskedRowsView::PairColumn, MaskedRowsView::StateColumn,
                                                   MaskedRowsView::ResidualColumn, MaskedRowsView::PhaseColumn});
    QVERIFY2(maskedProblems.isEmpty(), qPrintable(QStringLiteral("Masked rows: ") + maskedProblems));

    // The board configuration raised, once the frame board has been read.
    dock(window, "boardConfigDock")->raise();
    QTreeView *tree = window.configEditor()->tree();
    const auto stateOf = [tree](const char *needle) {
        const QModelIndexList found =
            tree->model()->match(tree->model()->index(0, ConfigTreeModel::StateColumn), Qt::DisplayRole,
                                 QString::fromLatin1(needle), 1, Qt::MatchContains | Qt::MatchRecursive);
        return !found.isEmpty();
    };
    QTRY_VERIFY_WITH_TIMEOUT(stateOf("needs reboot") && stateOf("synced"), 15000);
    QTest::qWait(100);
    const QString configProblems =
        columnProblems(*tree, *tree->header(),
                       {ConfigTreeModel::NameColumn, ConfigTreeModel::ValueColumn, ConfigTreeModel::StateColumn});
    QVERIFY2(configProblems.isEmpty(), qPrintable(QStringLiteral("Board configuration: ") + configProblems));
}

void TestStationScreenUse::theConnectionsPanelNeedsNoScrolling()
{
    MainWindow &window = *m_station->window;
    QDockWidget *connections = dock(window, "connectionsDock");
    QVERIFY(connections);
    connections->raise();
    QTest::qWait(100);
    auto *area = connections->findChild<QScrollArea *>();
    QVERIFY(area);
    auto *boards = area->findChild<QTreeWidget *>(QStringLiteral("boardList"));
    auto *move = area->findChild<QPushButton *>(QStringLiteral("movePortButton"));
    QVERIFY(boards && move);
    QVERIFY2(area->verticalScrollBar()->maximum() == 0 && area->horizontalScrollBar()->maximum() == 0,
             qPrintable(QStringLiteral("the panel scrolls in its dock: %1 shown of %2")
                            .arg(sizeText(area->viewport()->size()), sizeText(area->widget()->size()))));
    for (const char *name :
         {"portList", "portPathEdit", "openPathButton", "boardList", "disconnectButton", "movePortButton"}) {
        auto *widget = area->findChild<QWidget *>(QLatin1String(name));
        QVERIFY2(widget && inView(*area, *widget), name);
    }
    // Every board's row in view, without scrolling the list.
    QCOMPARE(boards->topLevelItemCount(), 3);
    QVERIFY2(boards->verticalScrollBar()->maximum() == 0,
             qPrintable(QStringLiteral("the board list is %1 high").arg(boards->height())));
}

QTEST_MAIN(TestStationScreenUse)
#include "test_station_screen_use.moc"
