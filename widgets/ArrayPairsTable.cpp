#include "ArrayPairsTable.h"

#include "ArrayPairsModel.h"

#include <QHeaderView>
#include <QLabel>
#include <QTableView>
#include <QVBoxLayout>

namespace reloki {

namespace {

QString kindTitle(ArrayKind kind)
{
    switch (kind) {
    case ArrayKind::Rta:
        return ArrayPairsTable::tr("RTA");
    case ArrayKind::Orthogonal:
        return ArrayPairsTable::tr("Orthogonal");
    case ArrayKind::Custom:
        break;
    }
    return ArrayPairsTable::tr("Custom");
}

} // namespace

ArrayPairsTable::ArrayPairsTable(QWidget *parent)
    : QWidget(parent), m_model(new ArrayPairsModel(this)), m_summary(new QLabel(this)), m_view(new QTableView(this))
{
    m_summary->setObjectName(QStringLiteral("arraySummary"));
    m_summary->setWordWrap(true);
    m_summary->setTextInteractionFlags(Qt::TextSelectableByMouse);

    m_view->setObjectName(QStringLiteral("arrayPairsView"));
    m_view->setModel(m_model);
    m_view->setEditTriggers(QAbstractItemView::NoEditTriggers);
    m_view->setSelectionBehavior(QAbstractItemView::SelectRows);
    m_view->setAlternatingRowColors(true);
    m_view->setWordWrap(false);
    m_view->verticalHeader()->setVisible(false);
    m_view->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    m_view->horizontalHeader()->setStretchLastSection(true);

    auto *layout = new QVBoxLayout(this);
    layout->setContentsMargins(4, 4, 4, 4);
    layout->addWidget(m_summary);
    layout->addWidget(m_view, 1);

    updateSummary();
}

void ArrayPairsTable::setArray(const ArrayGeometry &array)
{
    m_model->setArray(array);
    updateSummary();
}

void ArrayPairsTable::setSource(const QString &source)
{
    m_source = source;
    updateSummary();
}

void ArrayPairsTable::updateSummary()
{
    const auto &array = m_model->array();
    if (!array) {
        m_summary->setText(tr("No array"));
        return;
    }
    const double lambdaMm = array->carrier().wavelength() * 1e3;
    QString text = tr("%1 array, channel %2: lambda = %3 mm, pairs longer than %4 mm are ambiguous")
                       .arg(kindTitle(array->kind()))
                       .arg(array->carrier().channel)
                       .arg(QString::number(lambdaMm, 'f', 2), QString::number(lambdaMm / 2.0, 'f', 2));
    if (!m_source.isEmpty())
        text = tr("%1 (%2)").arg(text, m_source);
    m_summary->setText(text);
}

} // namespace reloki
