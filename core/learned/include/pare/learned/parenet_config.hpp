#pragma once
/// @file parenet_config.hpp
/// @brief PARE-Net settings for the 3DMatch and KITTI configurations (parenet-spec.md §1).
///        Defaults are the 3DMatch values of the reference experiments/3DMatch/config.py.

#include <string>
#include <vector>

namespace pare {

struct ParenetConfig {
  std::string name = "3dmatch";  ///<     "3dmatch" or "kitti"
  // Preprocessing / backbone (spec §2, §3.9)
  double initVoxelSize = 0.025;  ///< [m] backbone.init_voxel_size (input voxel v0)
  double voxelRatio = 2.0;       ///<     level voxel ratio (KITTI 2.5)
  int numNeighbors = 35;         ///<     k of every k-NN table
  int numKernels = 4;            ///<     shadow kernels per conv
  int outputDim = 256;           ///<     backbone.output_dim (KITTI 64) -> VN channels /3
  // Geometric transformer (spec §4)
  int transformerInputDim = 768;   ///<     geotransformer.input_dim
  int transformerHiddenDim = 192;  ///<     geotransformer.hidden_dim (KITTI 96)
  int transformerOutputDim = 192;  ///<     geotransformer.output_dim (KITTI 128)
  int numHeads = 4;                ///<     geotransformer.num_heads
  double sigmaD = 0.1;             ///< [m] geotransformer.sigma_d (KITTI 4.8)
  double sigmaA = 15.0;            ///< [deg] geotransformer.sigma_a
  int angleK = 3;                  ///<     geotransformer.angle_k
  // Matching (spec §4.5-§5)
  int numPointsInPatch = 64;                 ///<     model.num_points_in_patch (KITTI 128)
  int numCorrespondences = 256;              ///<     coarse_matching.num_correspondences
  int fineTopK = 3;                          ///<     fine_matching.topk (KITTI 2)
  double confidenceThreshold = 0.005;        ///<     fine_matching.confidence_threshold
  int numHypotheses = 2000;                  ///<     fine_matching.num_hypotheses (KITTI 1000)
  double acceptanceRadius = 0.1;             ///< [m] fine_matching.acceptance_radius (KITTI 0.6)
  int numRefinementSteps = 5;                ///<     weighted Procrustes solves
  bool encoderFeaturesForHypotheses = true;  ///< eval: use encoder S1.3 features (spec §3.9)
  bool unionVoters = false;                  ///<     voters: column top-k OR row top-k (spec §5.3)
  // Training (spec §6, §7)
  double gtMatchingRadius = 0.05;       ///< [m] model.ground_truth_matching_radius (KITTI 0.6)
  int numGtCorrespondences = 128;       ///<     training GT patch pairs
  double gtOverlapThreshold = 0.1;      ///<     positive-pair overlap threshold
  double circlePositiveMargin = 0.1;    ///<     coarse_loss.positive_margin
  double circleNegativeMargin = 1.4;    ///<     coarse_loss.negative_margin
  double circlePositiveOptimal = 0.1;   ///<     coarse_loss.positive_optimal
  double circleNegativeOptimal = 1.4;   ///<     coarse_loss.negative_optimal
  double circleLogScale = 24.0;         ///<     coarse_loss.log_scale (KITTI 40)
  double finePositiveRadius = 0.05;     ///< [m] fine_loss.positive_radius (KITTI 0.6)
  double fineNegativeRadius = 0.2;      ///< [m] (KITTI 1.2)
  double rotationPositiveMargin = 0.1;  ///<     rotation loss α
  double rotationNegativeMargin = 1.4;  ///<     rotation loss β
  int trainPointLimit = 30000;          ///<     points per cloud in training
  // Evaluation (spec §8)
  double evalInlierRadius = 0.1;  ///< [m] IR radius (KITTI 1.0)
  // Runtime
  int numThreads = 0;     ///<     0 = all cores
  int queryChunk = 4096;  ///<     conv-block query chunk (memory bound)

  /// @brief Number of VN channels of the fine features: outputDim / 3 (85 or 21).
  [[nodiscard]] int fineChannels() const { return outputDim / 3; }
  /// @brief Voxel size of pyramid level @p level (0 = input).
  [[nodiscard]] double levelVoxel(int level) const;
};

/// @brief The named configurations: the reference "3dmatch" and "kitti", and our "3dmatch-5cm" and
///        "3dmatch-5cm-dense".
/// @throws pare::InvalidInput for another name.
[[nodiscard]] ParenetConfig parenetConfigByName(const std::string& name);

/// @brief Every name parenetConfigByName() accepts, the default ("3dmatch") first.
[[nodiscard]] std::vector<std::string> parenetConfigNames();

/// @brief Problems with @p config, empty when valid.
[[nodiscard]] std::vector<std::string> validate(const ParenetConfig& config);

}  // namespace pare
