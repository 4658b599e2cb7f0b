#pragma once

#include <QLabel>

namespace reloki {

/// A one-line plain-text label that gives way in a narrow layout: when it
/// is narrower than its text it draws the text elided at the end and its
/// tooltip shows the whole text. text() is always the whole text.
class ElidedLabel : public QLabel {
    Q_OBJECT
public:
    explicit ElidedLabel(QWidget *parent = nullptr);

    /// Whether the text is drawn cut short.
    bool isElided() const;
    /// What is drawn: the text, or its elided form.
    QString shownText() const;

    QSize minimumSizeHint() const override;

    /// The width `host`, whose layout holds this label, needs to show
    /// `text` here whole beside what else the layout holds.
    int hostWidthShowing(const QWidget &host, const QString &text) const;

protected:
    bool event(QEvent *event) override;
    void paintEvent(QPaintEvent *event) override;
};

} // namespace reloki
