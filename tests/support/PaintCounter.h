#pragma once

// Counts the paint events of one widget and the widgets inside it (in its
// window): a whole window's, or one view's.

#include <QApplication>
#include <QEvent>
#include <QObject>
#include <QWidget>

namespace reloki::test {

class PaintCounter : public QObject {
public:
    explicit PaintCounter(QWidget &root) : m_root(root) { qApp->installEventFilter(this); }
    ~PaintCounter() override { qApp->removeEventFilter(this); }
    int count = 0;

protected:
    bool eventFilter(QObject *object, QEvent *event) override
    {
        if (event->type() == QEvent::Paint) {
            if (auto *widget = qobject_cast<QWidget *>(object);
                widget && (widget == &m_root || m_root.isAncestorOf(widget)))
                ++count;
        }
        return false;
    }

private:
    QWidget &m_root;
};

} // namespace reloki::test
