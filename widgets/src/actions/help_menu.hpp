#pragma once
// Private: Help > User guide, Keyboard shortcuts, About.

#include <QString>

class QMainWindow;

namespace pare::ui::detail {

/// The Help menu. Call last: the shortcut list is read from the menus built before it.
void buildHelpMenu(QMainWindow& window);

/// Every action of the window's menus that has a shortcut, as HTML table rows
/// ("Menu > Action", "Ctrl+R"), in menu order.
[[nodiscard]] QString shortcutTable(const QMainWindow& window);

}  // namespace pare::ui::detail
