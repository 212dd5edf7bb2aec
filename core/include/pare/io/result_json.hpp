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
  /// Superpoints and superpoint matches, the owning superpoint match of each point match, the
  /// engine of each hypothesis and the sizes: with the hypotheses and matches, everything
  /// resultFromJson() needs to rebuild the result (the workbench's workspace saves it so).
  bool includeLayers = false;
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
/// @brief Rebuilds a result from resultToJson() text (what it holds: lists it was written without
///        come back empty; null numbers come back NaN). Transforms come back as written (between
///        file coordinates when the text has origins).
/// @throws pare::InvalidInput naming @p what and the member for invalid JSON or a member of the
///         wrong type or shape.
[[nodiscard]] RegistrationResult resultFromJson(const std::string& text, const std::string& what);
/// @brief Writes resultToJson() atomically. @throws pare::IoError.
void writeResultJson(const std::filesystem::path& file, const RegistrationResult& result,
                     const ResultJsonOptions& options = {});

}  // namespace pare::io
