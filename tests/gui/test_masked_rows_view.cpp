// MaskedRowsView: the six rows of the selected neighbour's latest estimate
// and the board's own mask and bearing beside the station's.

#include "MaskedRowsView.h"
#include "StationSamples.h"

#include <QLabel>
#include <QTableWidget>
#include <QTest>

#include <optional>
#include <utility>
#include <vector>

using namespace reloki;
using namespace reloki::test;

namespace {

constexpr qint64 kStartUs = 1'700'000'000'000'000;

struct Fixture {
    Fixture() { state.updateBoard(connectedBoard(0)); }
    QString cell(int row, int column) const
    {
        return view.findChild<QTableWidget *>(QStringLiteral("maskedRowsTable"))->item(row, column)->text();
    }
    QString label(const char *name) const { return view.findChild<QLabel *>(QString::fromLatin1(name))->text(); }
    void show(const NeighbourSample &sample)
    {
        state.addSample(sample);
        view.refresh(state.snapshot(sample.hostTimeUs, 0));
    }
    StationState state;
    NeighbourSelection selection;
    MaskedRowsView view{selection};
};

} // namespace

class TestMaskedRowsView : public QObject {
    Q_OBJECT
private slots:
    void showsNothingWithoutSelection();
    void showsSixRowsWhenBoardAndStationAgree();
    void marksRowsMaskedByTheThreshold();
    void highlightsABoardThatDisagrees();
    void showsNoDataWithoutRawIq();
    void followsTheSelection();
    void keepsItsLayoutWhileTheBearingChanges();
    void keepsItsLayoutWhenAgreementFlips();
};

void TestMaskedRowsView::showsNothingWithoutSelection()
{
    Fixture f;
    f.show(sampleAt(0, 1, kStartUs, 30.0, 10.0, 2.0));
    QVERIFY(f.label("maskedRowsTitle").contains(QStringLiteral("No neighbour")));
    QCOMPARE(f.cell(0, MaskedRowsView::PairColumn), QStringLiteral("(2,1)"));
    QCOMPARE(f.cell(0, MaskedRowsView::PhaseColumn), QString());
}

void TestMaskedRowsView::showsSixRowsWhenBoardAndStationAgree()
{
    Fixture f;
    f.selection.select(NeighbourKey{0, 1});
    const NeighbourSample sample = sampleAt(0, 1, kStartUs, 30.0, 25.0, 2.0);
    f.show(sample);
    const double edgeMm = 0.95 * Carrier::forChannel(5)->wavelength() / 2.0 * 1000.0;
    for (int row = 0; row < 6; ++row) {
        const PairRow &r = sample.station.rows[std::size_t(row)];
        QCOMPARE(f.cell(row, MaskedRowsView::PairColumn), QString::fromStdString(pairLabel(std::size_t(row))));
        QCOMPARE(f.cell(row, MaskedRowsView::BaselineColumn), QString::number(edgeMm, 'f', 1));
        QCOMPARE(f.cell(row, MaskedRowsView::PhaseColumn), QString::number(radToDeg(r.phaseDifferenceRad), 'f', 1));
        QCOMPARE(f.cell(row, MaskedRowsView::IncidenceColumn),
                 QString::number(radToDeg(std::asin(r.sinIncidence)), 'f', 1)
                     .replace(QStringLiteral("-0.0"), QStringLiteral("0.0")));
        QCOMPARE(f.cell(row, MaskedRowsView::StateColumn), QStringLiteral("used"));
        QVERIFY(!f.cell(row, MaskedRowsView::ResidualColumn).isEmpty());
    }
    QCOMPARE(f.label("maskedRowsBoardMask"), QStringLiteral("111111"));
    QCOMPARE(f.label("maskedRowsStationMask"), QStringLiteral("111111"));
    QVERIFY(f.label("maskedRowsStationBearing").contains(QStringLiteral("az 30.0")));
    QVERIFY(f.label("maskedRowsBoardBearing").contains(QStringLiteral("el 25.0")));
    QVERIFY(f.label("maskedRowsBadge").contains(QStringLiteral("agree")));
    QVERIFY(!f.view.showsDisagreement());
    QVERIFY(f.label("maskedRowsTitle").contains(QStringLiteral("2.00 m")));
}

void TestMaskedRowsView::marksRowsMaskedByTheThreshold()
{
    Fixture f;
    f.selection.select(NeighbourKey{0, 1});
    // 120 deg masks pair (1,3) of this bearing (pipeline test's geometry).
    const NeighbourSample sample = sampleAt(0, 1, kStartUs, 30.0, 25.0, 3.0, 120.0);
    QCOMPARE(sample.station.rows[2].state, RowState::MaskedThreshold);
    f.show(sample);
    QCOMPARE(f.cell(2, MaskedRowsView::StateColumn), QStringLiteral("masked (threshold)"));
    QCOMPARE(f.label("maskedRowsStationMask")[2], QLatin1Char('0'));
    QVERIFY(!f.view.showsDisagreement());
}

void TestMaskedRowsView::highlightsABoardThatDisagrees()
{
    Fixture f;
    f.selection.select(NeighbourKey{0, 1});
    NeighbourSample sample = sampleAt(0, 1, kStartUs, 30.0, 25.0, 3.0, 120.0);
    sample.boardMask = 0x3F; // the board used the row the station masked
    f.show(sample);
    QVERIFY(f.view.showsDisagreement());
    QVERIFY(f.label("maskedRowsBadge").contains(QStringLiteral("DISAGREE: mask")));
    QVERIFY(f.cell(2, MaskedRowsView::StateColumn).contains(QStringLiteral("\u2260 board: used")));
    auto *table = f.view.findChild<QTableWidget *>(QStringLiteral("maskedRowsTable"));
    QVERIFY(table->item(2, MaskedRowsView::StateColumn)->background() !=
            table->item(0, MaskedRowsView::StateColumn)->background());
    QVERIFY(!f.view.findChild<QLabel *>(QStringLiteral("maskedRowsBoardMask"))->styleSheet().isEmpty());

    // The board found no bearing where the station did.
    NeighbourSample noBearing = sampleAt(0, 1, kStartUs + 20'000, 30.0, 10.0, 2.0);
    noBearing.boardStatus = proto::BoardBearingStatus::TooFewRows;
    f.show(noBearing);
    QVERIFY(f.label("maskedRowsBadge").contains(QStringLiteral("bearing status")));
    QVERIFY(f.label("maskedRowsBoardBearing").contains(QStringLiteral("too few rows")));

    // Agreeing again clears every mark.
    f.show(sampleAt(0, 1, kStartUs + 40'000, 30.0, 10.0, 2.0));
    QVERIFY(!f.view.showsDisagreement());
    QVERIFY(f.view.findChild<QLabel *>(QStringLiteral("maskedRowsBoardMask"))->styleSheet().isEmpty());
    QVERIFY(!f.cell(2, MaskedRowsView::StateColumn).contains(QStringLiteral("\u2260")));
}

void TestMaskedRowsView::showsNoDataWithoutRawIq()
{
    Fixture f;
    f.selection.select(NeighbourKey{0, 1});
    f.show(sampleWithoutIq(0, 1, kStartUs, 2.0));
    for (int row = 0; row < 6; ++row) {
        QCOMPARE(f.cell(row, MaskedRowsView::PhaseColumn), QStringLiteral("\u2014"));
        QCOMPARE(f.cell(row, MaskedRowsView::IncidenceColumn), QStringLiteral("\u2014"));
        QVERIFY(f.cell(row, MaskedRowsView::StateColumn).startsWith(QStringLiteral("no data")));
    }
    QVERIFY(f.label("maskedRowsStationBearing").contains(QStringLiteral("bad_input")));
    QVERIFY(f.view.showsDisagreement()); // the board had a bearing
}

void TestMaskedRowsView::followsTheSelection()
{
    Fixture f;
    f.state.addSample(sampleAt(0, 1, kStartUs, 30.0, 10.0, 2.0));
    f.state.addSample(sampleAt(0, 2, kStartUs, -60.0, 5.0, 4.0));
    f.selection.select(NeighbourKey{0, 2});
    f.view.refresh(f.state.snapshot(kStartUs, 0));
    QVERIFY(f.label("maskedRowsStationBearing").contains(QStringLiteral("az -60.0")));
    f.selection.select(NeighbourKey{0, 1});
    f.view.refresh(f.state.snapshot(kStartUs, 0));
    QVERIFY(f.label("maskedRowsStationBearing").contains(QStringLiteral("az 30.0")));
    f.selection.select(NeighbourKey{0, 7});
    f.view.refresh(f.state.snapshot(kStartUs, 0));
    QVERIFY(f.label("maskedRowsTitle").contains(QStringLiteral("Waiting")));
    f.view.restoreSettings(f.view.saveSettings());
}

namespace {

// Shows each sample in turn in a view of a fixed size; the table must stay
// where the first put it, and each sample (dis)agrees as it says.
void checkTheTableStaysPut(const std::vector<std::pair<NeighbourSample, bool>> &samples)
{
    Fixture f;
    f.selection.select(NeighbourKey{0, 1});
    f.view.resize(760, 260);
    f.view.show();
    QVERIFY(QTest::qWaitForWindowExposed(&f.view));
    auto *table = f.view.findChild<QTableWidget *>(QStringLiteral("maskedRowsTable"));
    std::optional<QRect> first;
    for (const auto &[sample, disagrees] : samples) {
        f.show(sample);
        QCOMPARE(f.view.showsDisagreement(), disagrees);
        QCoreApplication::processEvents();
        if (!first)
            first = table->geometry();
        QCOMPARE(table->geometry(), *first);
    }
}

} // namespace

void TestMaskedRowsView::keepsItsLayoutWhileTheBearingChanges()
{
    // Bearings of every width: the table beside them stays where it is.
    std::vector<std::pair<NeighbourSample, bool>> samples;
    qint64 now = kStartUs;
    for (const auto &[az, el] :
         {std::pair{1.0, 1.0}, {-179.9, -89.9}, {45.5, 3.2}, {-120.4, 60.0}, {7.0, -7.0}, {-1.0, 1.0}})
        samples.emplace_back(sampleAt(0, 1, now += 20'000, az, el, 2.0), false);
    checkTheTableStaysPut(samples);
}

void TestMaskedRowsView::keepsItsLayoutWhenAgreementFlips()
{
    // A disagreement is drawn in bold: the badge, masks and bearings keep
    // their room, so the table beside them does not move when it comes.
    NeighbourSample mask = sampleAt(0, 1, kStartUs + 20'000, -179.9, -89.9, 3.0, 120.0);
    mask.boardMask = 0x3F;
    NeighbourSample both = sampleAt(0, 1, kStartUs + 40'000, -179.9, -89.9, 3.0, 120.0);
    both.boardMask = 0x3F;
    both.boardStatus = proto::BoardBearingStatus::NoMeasurement;
    checkTheTableStaysPut({{sampleAt(0, 1, kStartUs, 30.0, 25.0, 2.0), false},
                           {mask, true},
                           {both, true},
                           {sampleWithoutIq(0, 1, kStartUs + 60'000, 2.0), true},
                           {sampleAt(0, 1, kStartUs + 80'000, 7.0, -7.0, 2.0), false}});
}

QTEST_MAIN(TestMaskedRowsView)
#include "test_masked_rows_view.moc"
