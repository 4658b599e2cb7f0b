// ArrayPairsModel and ArrayPairsTable: the six pairs of the built-in arrays.

#include "ArrayGeometry.h"
#include "ArrayPairsModel.h"
#include "ArrayPairsTable.h"
#include "Carrier.h"

#include <QAbstractItemModelTester>
#include <QLabel>
#include <QTableView>
#include <QTest>

#include <cmath>

using namespace reloki;

namespace {

ArrayGeometry rta()
{
    auto array = ArrayGeometry::rta(*Carrier::forChannel(5));
    if (!array)
        qFatal("rta: %s", array.error().c_str());
    return *array;
}

ArrayGeometry orthogonal()
{
    auto array = ArrayGeometry::orthogonal(*Carrier::forChannel(5));
    if (!array)
        qFatal("orthogonal: %s", array.error().c_str());
    return *array;
}

QString display(const ArrayPairsModel &model, int row, int column)
{
    return model.data(model.index(row, column)).toString();
}

} // namespace

class TestArrayPairsModel : public QObject {
    Q_OBJECT
private slots:
    void isEmptyWithoutArray();
    void passesModelTesterThroughResets();
    void listsSixPairsInPaperOrder();
    void rtaHasNoAmbiguousPair();
    void orthogonalHasItsFirstThreePairsAmbiguous();
    void showsRowVectorsAndBaselines();
    void isReadOnly();
    void tableShowsSixRowsAndSummary();
};

void TestArrayPairsModel::isEmptyWithoutArray()
{
    ArrayPairsModel model;
    QCOMPARE(model.rowCount(), 0);
    QCOMPARE(model.columnCount(), int(ArrayPairsModel::ColumnCount));
    QVERIFY(!model.array().has_value());
}

void TestArrayPairsModel::passesModelTesterThroughResets()
{
    ArrayPairsModel model;
    QAbstractItemModelTester tester(&model, QAbstractItemModelTester::FailureReportingMode::QtTest);
    model.setArray(rta());
    QCOMPARE(model.rowCount(), 6);
    model.setArray(orthogonal());
    QCOMPARE(model.rowCount(), 6);
    model.clear();
    QCOMPARE(model.rowCount(), 0);
    model.setArray(rta());
    QCOMPARE(model.rowCount(), 6);
}

void TestArrayPairsModel::listsSixPairsInPaperOrder()
{
    ArrayPairsModel model;
    model.setArray(rta());
    const QStringList expected{QStringLiteral("(2,1)"), QStringLiteral("(3,2)"), QStringLiteral("(1,3)"),
                               QStringLiteral("(4,1)"), QStringLiteral("(4,2)"), QStringLiteral("(4,3)")};
    QCOMPARE(model.rowCount(), 6);
    for (int row = 0; row < 6; ++row)
        QCOMPARE(display(model, row, ArrayPairsModel::PairColumn), expected.at(row));
}

void TestArrayPairsModel::rtaHasNoAmbiguousPair()
{
    ArrayPairsModel model;
    model.setArray(rta());
    for (int row = 0; row < 6; ++row) {
        QCOMPARE(display(model, row, ArrayPairsModel::AmbiguousColumn), QStringLiteral("no"));
        QCOMPARE(model.data(model.index(row, ArrayPairsModel::AmbiguousColumn), ArrayPairsModel::RawValueRole).toBool(),
                 false);
    }
}

void TestArrayPairsModel::orthogonalHasItsFirstThreePairsAmbiguous()
{
    ArrayPairsModel model;
    model.setArray(orthogonal());
    // (2,1), (3,2), (1,3) join two axis tips: d * sqrt(2) > lambda / 2.
    for (int row = 0; row < 6; ++row) {
        const bool ambiguous = row < 3;
        QCOMPARE(display(model, row, ArrayPairsModel::AmbiguousColumn),
                 ambiguous ? QStringLiteral("yes") : QStringLiteral("no"));
        QCOMPARE(model.data(model.index(row, ArrayPairsModel::AmbiguousColumn), ArrayPairsModel::RawValueRole).toBool(),
                 ambiguous);
    }
}

void TestArrayPairsModel::showsRowVectorsAndBaselines()
{
    const ArrayGeometry array = orthogonal();
    ArrayPairsModel model;
    model.setArray(array);
    const double d = 0.95 * array.carrier().wavelength() / 2.0;

    // (4,1): b_41 = p4 - p1 = (0,0,0) - (d,0,0), pointing back along x.
    QCOMPARE(display(model, 3, ArrayPairsModel::RowXColumn), QStringLiteral("-1.000"));
    QCOMPARE(display(model, 3, ArrayPairsModel::RowYColumn), QStringLiteral("0.000"));
    QCOMPARE(display(model, 3, ArrayPairsModel::RowZColumn), QStringLiteral("0.000"));
    QCOMPARE(display(model, 3, ArrayPairsModel::BaselineColumn), QString::number(d * 1e3, 'f', 2));
    // (2,1): A2 - A1 = (-d, d, 0).
    QCOMPARE(display(model, 0, ArrayPairsModel::RowXColumn), QStringLiteral("-0.707"));
    QCOMPARE(display(model, 0, ArrayPairsModel::RowYColumn), QStringLiteral("0.707"));
    const double raw =
        model.data(model.index(0, ArrayPairsModel::BaselineColumn), ArrayPairsModel::RawValueRole).toDouble();
    QVERIFY(std::abs(raw - d * std::sqrt(2.0)) < 1e-12);
}

void TestArrayPairsModel::isReadOnly()
{
    ArrayPairsModel model;
    model.setArray(rta());
    const QModelIndex index = model.index(0, ArrayPairsModel::BaselineColumn);
    QVERIFY(!(model.flags(index) & Qt::ItemIsEditable));
    QVERIFY(!model.setData(index, 1.0));
}

void TestArrayPairsModel::tableShowsSixRowsAndSummary()
{
    ArrayPairsTable table;
    table.setArray(orthogonal());
    table.setSource(QStringLiteral("test source"));
    table.resize(600, 400);
    table.show();
    QVERIFY(QTest::qWaitForWindowExposed(&table));

    auto *view = table.findChild<QTableView *>(QStringLiteral("arrayPairsView"));
    QVERIFY(view);
    QCOMPARE(view->model()->rowCount(), 6);
    QCOMPARE(view->editTriggers(), QAbstractItemView::NoEditTriggers);
    for (int row = 0; row < 6; ++row)
        QVERIFY(view->visualRect(view->model()->index(row, 0)).isValid());

    auto *summary = table.findChild<QLabel *>(QStringLiteral("arraySummary"));
    QVERIFY(summary);
    QVERIFY2(summary->text().contains(QStringLiteral("Orthogonal")), qPrintable(summary->text()));
    QVERIFY(summary->text().contains(QStringLiteral("test source")));
}

QTEST_MAIN(TestArrayPairsModel)
#include "test_array_pairs_model.moc"
