#include "RollingWindow.h"

#include "TimeChartView.h"

#include <QBoxLayout>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QToolButton>

#include <algorithm>
#include <cmath>
#include <limits>

namespace reloki {

RollingWindow::RollingWindow(const QString &namePrefix, double seconds, const QString &clearTip, QWidget *parent)
    : QObject(parent), m_seconds(std::clamp(seconds, kMinSeconds, TimeChartView::kMaxWindowSeconds)), m_parent(parent),
      m_spin(new QDoubleSpinBox(parent)), m_freezeButton(new QToolButton(parent)),
      m_liveButton(new QToolButton(parent)), m_clearButton(new QToolButton(parent))
{
    m_spin->setObjectName(namePrefix + QStringLiteral("Window"));
    m_spin->setRange(kMinSeconds, TimeChartView::kMaxWindowSeconds);
    m_spin->setDecimals(0);
    m_spin->setSuffix(tr(" s"));
    m_spin->setValue(m_seconds);
    m_spin->setToolTip(tr("Rolling window: the seconds of history shown while live"));
    m_freezeButton->setObjectName(namePrefix + QStringLiteral("Freeze"));
    m_freezeButton->setText(tr("Freeze"));
    m_freezeButton->setCheckable(true);
    m_freezeButton->setToolTip(tr("Stop redrawing; samples keep buffering and appear on unfreeze"));
    m_liveButton->setObjectName(namePrefix + QStringLiteral("Live"));
    m_liveButton->setText(tr("Live"));
    m_liveButton->setToolTip(tr("Jump to live: follow the newest samples again (after a zoom or a freeze)"));
    m_clearButton->setObjectName(namePrefix + QStringLiteral("Clear"));
    m_clearButton->setText(tr("Clear"));
    m_clearButton->setToolTip(clearTip);

    connect(m_spin, &QDoubleSpinBox::valueChanged, this, &RollingWindow::setSeconds);
    connect(m_freezeButton, &QToolButton::toggled, this, &RollingWindow::setFrozen);
    connect(m_liveButton, &QToolButton::clicked, this, &RollingWindow::jumpToLive);
    connect(m_clearButton, &QToolButton::clicked, this, &RollingWindow::clearRequested);
    updateControls();
}

void RollingWindow::addControls(QBoxLayout *layout)
{
    auto *label = new QLabel(tr("Window"), m_parent);
    label->setBuddy(m_spin);
    layout->addWidget(label);
    layout->addWidget(m_spin);
    layout->addWidget(m_freezeButton);
    layout->addWidget(m_liveButton);
    layout->addWidget(m_clearButton);
}

void RollingWindow::noteOrigin(qint64 hostUs)
{
    if (hostUs > 0 && (m_originUs == 0 || hostUs < m_originUs))
        m_originUs = hostUs;
}

void RollingWindow::restart(bool keepOrigin)
{
    m_lastSampleUs = 0;
    if (!keepOrigin)
        m_originUs = 0;
    m_live = true;
    updateControls();
}

qint64 RollingWindow::toHostUs(double seconds) const
{
    return m_originUs + static_cast<qint64>(std::llround(seconds * 1e6));
}

qint64 RollingWindow::drawnUntilUs() const { return m_frozen ? m_frozenAtUs : std::max(m_nowUs, m_lastSampleUs); }

qint64 RollingWindow::shownUntilUs() const { return m_frozen ? m_frozenAtUs : std::numeric_limits<qint64>::max(); }

std::pair<double, double> RollingWindow::liveRange() const
{
    const double end = hasOrigin() ? toSeconds(drawnUntilUs()) : 0.0;
    return {end - m_seconds, end};
}

bool RollingWindow::movesByAPixel(double shownMin, double shownMax, double widthPx) const
{
    const double span = shownMax - shownMin;
    if (!(span > 0.0) || widthPx < 1.0)
        return true;
    const auto [min, max] = liveRange();
    const double pixel = span / widthPx;
    return std::abs(max - shownMax) >= pixel || std::abs(min - shownMin) >= pixel;
}

qint64 RollingWindow::maxWindowUs() { return static_cast<qint64>(TimeChartView::kMaxWindowSeconds * 1e6); }

void RollingWindow::setSeconds(double seconds)
{
    if (!std::isfinite(seconds))
        return;
    seconds = std::clamp(seconds, kMinSeconds, TimeChartView::kMaxWindowSeconds);
    if (seconds == m_seconds)
        return;
    m_seconds = seconds;
    if (m_spin->value() != seconds)
        m_spin->setValue(seconds);
    m_live = true;
    updateControls();
    emit redrawNeeded();
}

void RollingWindow::setFrozen(bool frozen)
{
    if (frozen == m_frozen)
        return;
    m_frozen = frozen;
    m_frozenAtUs = std::max(m_nowUs, m_lastSampleUs);
    if (m_freezeButton->isChecked() != frozen)
        m_freezeButton->setChecked(frozen);
    updateControls();
    if (!frozen)
        emit redrawNeeded(); // catch up with what buffered meanwhile
}

void RollingWindow::jumpToLive()
{
    m_live = true;
    updateControls();
    if (m_frozen)
        setFrozen(false);
    else
        emit redrawNeeded();
}

void RollingWindow::leaveLive()
{
    m_live = false;
    updateControls();
}

void RollingWindow::cleared()
{
    if (m_frozen)
        m_frozenAtUs = std::max(m_nowUs, m_lastSampleUs);
}

void RollingWindow::updateControls()
{
    // Frozen is not live either: Live ends a freeze too.
    m_liveButton->setEnabled(!m_live || m_frozen);
}

} // namespace reloki
