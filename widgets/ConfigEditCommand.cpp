#include "ConfigEditCommand.h"

namespace reloki {

ConfigEditCommand::ConfigEditCommand(ConfigDocument &document, std::vector<ConfigChange> changes, const QString &text)
    : QUndoCommand(text), m_document(document), m_changes(std::move(changes))
{}

void ConfigEditCommand::redo() { m_document.applyChanges(m_changes, true); }

void ConfigEditCommand::undo() { m_document.applyChanges(m_changes, false); }

} // namespace reloki
