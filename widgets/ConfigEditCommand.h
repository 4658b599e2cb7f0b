#pragma once

#include "ConfigDocument.h"

#include <QUndoCommand>

#include <vector>

namespace reloki {

/// One undo step of the configuration editor: one or more parameters set
/// from the values they showed to new ones. Undo shows the old values
/// again, as edits when the board has moved on (a written value undone is
/// a pending write back).
class ConfigEditCommand : public QUndoCommand {
public:
    ConfigEditCommand(ConfigDocument &document, std::vector<ConfigChange> changes, const QString &text);

    void redo() override;
    void undo() override;

    const std::vector<ConfigChange> &changes() const { return m_changes; }

private:
    ConfigDocument &m_document;
    std::vector<ConfigChange> m_changes;
};

} // namespace reloki
