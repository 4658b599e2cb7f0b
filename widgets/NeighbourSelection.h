#pragma once

#include <QObject>

#include <cstdint>
#include <optional>

namespace reloki {

/// A neighbour as one connected board sees it.
struct NeighbourKey {
    int slot = 0; ///< the receiving board (StationState slot)
    std::uint16_t neighbourId = 0;
    bool operator==(const NeighbourKey &) const = default;
};

/// The neighbour the user picked, shared by every view: the 3D view, the
/// table, the charts and the masked-rows view follow it. One instance per
/// window, owned by the window and passed to each view.
class NeighbourSelection : public QObject {
    Q_OBJECT
public:
    using QObject::QObject;

    const std::optional<NeighbourKey> &selected() const { return m_selected; }
    void select(const std::optional<NeighbourKey> &key);

    /// The board whose frame the 3D view shows.
    int frameSlot() const { return m_frameSlot; }
    void setFrameSlot(int slot);

signals:
    void selectionChanged();
    void frameSlotChanged(int slot);

private:
    std::optional<NeighbourKey> m_selected;
    int m_frameSlot = 0;
};

} // namespace reloki
