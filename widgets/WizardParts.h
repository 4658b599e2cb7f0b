#pragma once

// What the station's wizards (calibration, sweep) share: a step whose Next
// waits on a condition, and how a board is named in their pickers.

#include "StationState.h"

#include <QString>
#include <QWizardPage>

#include <functional>
#include <utility>

namespace reloki {

/// A wizard step whose Next waits on `complete`; onEnter runs when the
/// step is entered going forward, onBack when it is left going back.
class WizardStepPage : public QWizardPage {
public:
    explicit WizardStepPage(std::function<bool()> complete) : m_complete(std::move(complete)) {}
    bool isComplete() const override { return m_complete(); }
    void changed() { emit completeChanged(); }
    std::function<void()> onEnter;
    std::function<void()> onBack;

protected:
    void initializePage() override
    {
        if (onEnter)
            onEnter();
    }
    void cleanupPage() override
    {
        if (onBack)
            onBack();
    }

private:
    std::function<bool()> m_complete;
};

/// "Board 7 (slot 0)", or "Slot 0" while its info is not known.
inline QString wizardBoardText(const BoardView &board)
{
    if (board.info)
        return QWizardPage::tr("Board %1 (slot %2)").arg(board.info->boardId).arg(board.slot);
    return QWizardPage::tr("Slot %1").arg(board.slot);
}

} // namespace reloki
