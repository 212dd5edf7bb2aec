#pragma once
/// @file auto_engine.hpp
/// @brief PARE-Net and FPFH + RANSAC on the same pair, their candidate poses refined together
///        and judged by one rule.

#include <pare/engines/fpfh_ransac.hpp>
#include <pare/learned/parenet.hpp>

#include <memory>
#include <string>

namespace pare {

struct AutoEngineConfig {
  AutoEngineConfig();
  /// FPFH + RANSAC; its own final ICP is off (the joint verification refines every candidate).
  FpfhRansacConfig fpfh;
  /// PARE-Net: one grid placement and no verification of its own, for the same reason.
  ParenetEngineConfig parenet;
  /// Distinct candidate poses each engine contributes: its pose, then its hypotheses by support.
  int startsPerEngine = 8;
  /// An engine's own pose keeps the pick against another candidate of the same engine unless
  /// that one has more than this many times its FPFH support (1: the most support wins).
  double ownPoseMargin = 1.5;
  /// Superpoints (at the model's voxel) per cloud within which the model runs; outside them
  /// (objects, LiDAR sweeps) FPFH runs alone, with its own ICP.
  std::size_t fewestSuperpoints = kFewestSuperpoints, mostSuperpoints = 1000;
};

/// @brief Runs FPFH + RANSAC and PARE-Net (the model given), refines the candidates (each engine's
///        pose and best distinct hypotheses) together with verifyPoses() at the model's input
///        voxel and returns the refined pose that most FPFH feature matches support (ties: the
///        better fit; an engine's own pose keeps the pick against its other hypotheses unless
///        they have more than AutoEngineConfig::ownPoseMargin times its support). The result
///        pools both engines'
///        point matches and hypotheses (Hypothesis::engine says whose), names the winning
///        engine and the margin in its notes and in RegistrationResult::pick, and carries the
///        fit check the confidence reads. FPFH runs first, then the network: each already
///        uses every core, so running them side by side gains next to nothing.
///        Outside the model's room scale it is FPFH alone, with a note.
class AutoEngine final : public Engine {
public:
  explicit AutoEngine(std::shared_ptr<const ParenetModel> model, AutoEngineConfig config = {});
  [[nodiscard]] std::string name() const override { return "auto"; }
  [[nodiscard]] RegistrationResult run(const RegistrationInput& input,
                                       const ProgressFn& progress = {}) const override;
  [[nodiscard]] const AutoEngineConfig& config() const noexcept { return config_; }
  [[nodiscard]] const ParenetConfig& networkConfig() const { return modelConfig(*model_); }

private:
  std::shared_ptr<const ParenetModel> model_;
  AutoEngineConfig config_;
};

}  // namespace pare
