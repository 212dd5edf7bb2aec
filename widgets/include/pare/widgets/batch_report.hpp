#pragma once
/// @file batch_report.hpp
/// @brief The report of a batch (issue 28), the same from the window (Batch -> Write report)
///        and headless (pare-workbench --batch SET --run --report DIR).

#include <pare/eval/batch_results.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace pare::ui {

/// @brief Writes into @p dir (made when absent): report.csv (a row per pair and engine: src,
///        tgt, engine, re_deg, te_m, rmse_m, ir, inliers, confidence, seconds, registered,
///        status), report.html (the summary per engine, the table, the plots) and each plot of
///        eval::batchPlot() as a PNG (drawn without OpenGL, so it works without a display).
///        Every file is written whole or not at all. @p setName heads the page.
/// @return the files written, report.csv and report.html first.
/// @throws IoError naming the file or folder.
std::vector<std::filesystem::path> writeBatchReport(const eval::BatchResults& results,
                                                    const std::filesystem::path& dir,
                                                    const std::string& setName);

}  // namespace pare::ui
