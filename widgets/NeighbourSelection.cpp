#include "NeighbourSelection.h"

namespace reloki {

void NeighbourSelection::select(const std::optional<NeighbourKey> &key)
{
    if (key == m_selected)
        return;
    m_selected = key;
    emit selectionChanged();
}

void NeighbourSelection::setFrameSlot(int slot)
{
    if (slot == m_frameSlot)
        return;
    m_frameSlot = slot;
    emit frameSlotChanged(slot);
}

} // namespace reloki
