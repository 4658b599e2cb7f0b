#pragma once

// What the station's wizards (calibration, sweep) share: a step whose Next
// waits on a condition, their board picker, their named labels.

#include "NeighbourSelection.h"
#include "StationState.h"

#include <QString>
#include <QWizardPage>

#include <functional>
#include <optional>
#include <utility>

class QComboBox;
class QLabel;
class QWidget;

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

/// The boards a wizard can work with (connected or stale), each as "Board
/// 7 (slot 0)" ("Slot 0" while its info is not known) with its slot as the
/// item's data. Keeps the board chosen; `listed` remembers what was listed
/// so an unchanged list is left alone (true when the list changed).
bool refreshWizardBoards(QComboBox &picker, const StationSnapshot &snapshot, QString &listed);
/// The slot of the board chosen in such a picker (nullopt: none listed).
std::optional<int> wizardBoardSlot(const QComboBox &picker);
/// Chooses `slot` in such a picker, when it is listed.
void selectWizardBoard(QComboBox &picker, int slot);

/// Raises a wizard already open; otherwise starts it afresh on `snapshot`,
/// on the selected neighbour's board, and shows it.
template <typename Wizard>
void openWizard(Wizard &wizard, const StationSnapshot &snapshot, const NeighbourSelection &selection)
{
    if (wizard.isVisible()) {
        wizard.raise();
        wizard.activateWindow();
        return;
    }
    wizard.restart();
    wizard.refresh(snapshot);
    if (const std::optional<NeighbourKey> selected = selection.selected())
        wizard.selectBoard(selected->slot);
    wizard.show();
}

/// A label tests and scripts find by `objectName`.
QLabel *wizardLabel(const QString &objectName, QWidget *parent, bool wrap = false);

} // namespace reloki
