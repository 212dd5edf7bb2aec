#pragma once
// Private: builds the workbench menus and attaches their actions.

namespace pare::ui {
class MainWindow;
}

namespace pare::ui::detail {

struct WorkbenchDocks;

/// File (open source / target / ground truth / workspace, save workspace, Export, Quit), Edit
/// (Undo, Redo), Registration (Run FPFH + RANSAC, Refine with ICP, Engine settings, Cancel),
/// Alignment (Accept, Show runner-up, Set / Load transform, Reset), View (Overlay, Side by
/// side, Reset view, the docks).
void buildWorkbenchMenus(MainWindow& window, const WorkbenchDocks& docks);

}  // namespace pare::ui::detail
