#include "ElidedLabel.h"

#include <QHelpEvent>
#include <QLayout>
#include <QPainter>
#include <QStyle>
#include <QToolTip>

#include <algorithm>

namespace reloki {

ElidedLabel::ElidedLabel(QWidget *parent) : QLabel(parent)
{
    setTextFormat(Qt::PlainText);
    setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Preferred);
}

bool ElidedLabel::isElided() const { return fontMetrics().horizontalAdvance(text()) > contentsRect().width(); }

QString ElidedLabel::shownText() const
{
    return fontMetrics().elidedText(text(), Qt::ElideRight, contentsRect().width());
}

QSize ElidedLabel::minimumSizeHint() const
{
    // A few characters and the ellipsis: the controls beside it come first.
    const QSize full = QLabel::minimumSizeHint();
    const QMargins margins = contentsMargins();
    return {std::min(full.width(),
                     fontMetrics().horizontalAdvance(QStringLiteral("Abcd\u2026")) + margins.left() + margins.right()),
            full.height()};
}

int ElidedLabel::hostWidthShowing(const QWidget &host, const QString &text) const
{
    const QMargins margins = contentsMargins();
    const int needs = fontMetrics().horizontalAdvance(text) + margins.left() + margins.right();
    const int hostHint = host.layout() ? host.layout()->sizeHint().width() : host.sizeHint().width();
    return hostHint - sizeHint().width() + needs;
}

bool ElidedLabel::event(QEvent *event)
{
    // The whole text as the tooltip, only when it is cut short (an explicit
    // tooltip wins).
    if (event->type() == QEvent::ToolTip && toolTip().isEmpty()) {
        if (isElided())
            QToolTip::showText(static_cast<QHelpEvent *>(event)->globalPos(), text(), this);
        else
            QToolTip::hideText();
        return true;
    }
    return QLabel::event(event);
}

void ElidedLabel::paintEvent(QPaintEvent *)
{
    QPainter painter(this);
    style()->drawItemText(&painter, contentsRect(), QStyle::visualAlignment(layoutDirection(), alignment()), palette(),
                          isEnabled(), shownText(), foregroundRole());
}

} // namespace reloki
