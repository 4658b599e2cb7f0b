#pragma once

#include <QString>

class QWidget;

namespace reloki {

/// The station's documentation read in a window: the Markdown pages of
/// `folder` (docs/, installed or of the checkout: no network needed),
/// opened on `firstPage`, their links and pictures relative to it. A
/// dialog of `parent`'s, deleted when closed.
void showDocumentationDialog(QWidget *parent, const QString &folder, const QString &firstPage);

/// Every keyboard shortcut of `window`'s actions, menus and bars alike,
/// taken from the actions themselves so that the list cannot drift from
/// them: a table of shortcut and action in a dialog deleted when closed.
void showShortcutsDialog(QWidget *window);

} // namespace reloki
