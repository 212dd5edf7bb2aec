#pragma once
/// @file result_json.hpp
/// @brief RegistrationResult as JSON (summary fields, transform at full precision, timings,
///        sizes, optionally the hypotheses and matches).

#include <pare/registration/result.hpp>

#include <filesystem>
#include <optional>
#include <string>

namespace pare::io {

struct ResultJsonOptions {
  bool includeHypotheses = true;  ///< every recorded hypothesis (transform + inliers)
  bool includeMatches = false;    ///< point matches (can be large)
  /// Ground truth, when known: adds "ground_truth" and "errors" {re_deg, te_m}.
  std::optional<Eigen::Isometry3d> T_groundTruth;
  /// The clouds' PointCloud::origin. When either is not zero the transforms are between file
  /// coordinates, the matches' points are relative to the origins (written as "source_origin",
  /// "target_origin"), and te_m is measured at the origins.
  Eigen::Vector3d sourceOrigin = Eigen::Vector3d::Zero(), targetOrigin = Eigen::Vector3d::Zero();
};

/// @brief The JSON text (UTF-8, numbers at %.17g).
[[nodiscard]] std::string resultToJson(const RegistrationResult& result,
                                       const ResultJsonOptions& options = {});
/// @brief Writes resultToJson() atomically. @throws pare::IoError.
void writeResultJson(const std::filesystem::path& file, const RegistrationResult& result,
                     const ResultJsonOptions& options = {});

}  // namespace pare::io
