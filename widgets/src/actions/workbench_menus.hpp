#pragma once
// Private: builds the workbench menus (File, Registration, View) and attaches their actions.

namespace pare::ui {
class MainWindow;
}

namespace pare::ui::detail {

/// Adds File > Open source..., Open target..., Quit; Registration > Run FPFH + RANSAC,
/// Refine with ICP, Cancel; View > Reset view to @p window's menu bar.
void buildWorkbenchMenus(MainWindow& window);

}  // namespace pare::ui::detail
