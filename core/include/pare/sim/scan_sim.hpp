#pragma once
/// @file scan_sim.hpp
/// @brief ScanSim: procedural indoor RGB-D scans cut into 3DMatch-like fragments, with exact
///        ground-truth poses, for training registration networks without a real training set.
///
/// A scene is a random room (room.hpp) walked through by a handheld depth camera
/// (trajectory.hpp, depth_sensor.hpp). The trajectory is cut into consecutive segments of
/// framesPerFragment frames; each segment is fused into one cloud expressed in the frame of its
/// first camera (like the 3DMatch fragments) and voxelised. Pairs of fragments of one scene whose
/// overlap lies in [minOverlap, maxOverlap] get T_target_source from the known camera poses.
///
/// Fusion: 3DMatch fuses its 50 frames into a TSDF volume, which averages each surface point's
/// measurements along the viewing rays. ScanSim emulates that cheaply: every measurement is
/// filed under the fusionCell-sized cell of the surface point it measured, the cell's measurements
/// are averaged, and the averages are voxelised with gridSubsample(voxelSize). The cloud is
/// fused with slightly wrong camera poses (a random walk of driftRotationDeg /
/// driftTranslation per frame, reset at each fragment start), as real fragments carry the
/// odometry error of their capture; the ground truth is the exact pose of the first camera.
///
/// Determinism: everything is drawn from std::mt19937_64 streams derived from the seed; results
/// are identical whatever the OpenMP thread count.

#include <pare/io/pairs_file.hpp>
#include <pare/point_cloud.hpp>
#include <pare/progress.hpp>
#include <pare/sim/depth_sensor.hpp>
#include <pare/sim/room.hpp>
#include <pare/sim/trajectory.hpp>

#include <Eigen/Geometry>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace pare::sim {

/// @brief Everything ScanSim can vary. Defaults reproduce 3DMatch fragment statistics.
struct ScanSimConfig {
  RoomConfig room;
  TrajectoryConfig trajectory;
  DepthCamera camera;
  SensorConfig sensor;
  int numFragments = 10;           ///< fragments per scene
  int framesPerFragment = 50;      ///< 3DMatch: 50 depth frames per fragment
  int frameStride = 1;             ///< fuse every n-th frame of a segment (n x faster, sparser)
  int framesBetweenFragments = 0;  ///< frames skipped between consecutive segments
  float fusionCell = 0.01f;        ///< [m] cell of the fusion average (about a TSDF voxel)
  /// [m] fusion volume in the fragment frame; measurements outside are dropped (empty box: keep
  /// all). Default: 3DMatch's TSDF volume, 512^3 voxels of 6 mm in front of the first camera,
  /// as the extents of the real redkitchen fragments show (x in [-1.49, 1.50], z <= 3.49 m).
  Eigen::AlignedBox3f fusionVolume{Eigen::Vector3f(-1.5f, -1.5f, 0.5f),
                                   Eigen::Vector3f(1.5f, 1.5f, 3.57f)};
  bool averageObservations = true;  ///< false: voxelise the raw noisy points (thicker surfaces)
  float voxelSize = 0.025f;         ///< [m] 3DMatch / PARE-Net voxel size
  float overlapRadius = 0.0375f;    ///< [m] 1.5 voxels, the 3DMatch / Predator overlap threshold
  int overlapSamples = 5000;        ///< overlap measured on about this many evenly spread source
                                    ///< points (0 = all): standard error < 0.0071, 40 x faster than
                                    ///< all points of a 50k-point fragment
  double minOverlap = 0.1;          ///< pairs below are dropped (3DLoMatch starts at 0.1)
  double maxOverlap = 0.9;          ///< pairs above are dropped (nearly identical views)
  int minFragmentPoints = 2000;     ///< smaller fragments (camera facing a wall) get no pairs
  float driftRotationDeg = 0.01f;   ///< [deg/frame] odometry error random walk of the fusion
  float driftTranslation = 0.0005f;  ///< [m/frame]
};

/// @brief One fused fragment.
struct SimFragment {
  PointCloud cloud;  ///< [m] voxelised points in the fragment frame (= its first camera)
  Eigen::Isometry3d T_world_fragment = Eigen::Isometry3d::Identity();  ///< exact
  int firstFrame = 0;  ///< index of its first frame in the scene's trajectory
  std::vector<Eigen::Isometry3d> T_world_camera;  ///< exact poses of its fused frames
};

/// @brief A ground-truth pair: p_target = T_target_source * p_source (fragment frames).
struct SimPair {
  int source = 0;  ///< fragment index (the later fragment)
  int target = 0;  ///< fragment index (the earlier fragment)
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();
  double overlap = 0.0;  ///< fraction of source points within overlapRadius of the target
};

/// @brief Summary of the generated room.
struct SimSceneInfo {
  Eigen::Vector3f roomSize = Eigen::Vector3f::Zero();  ///< [m] bounding box of the floor, height
  bool lShaped = false;
  bool hasCeiling = false;
  int numPrimitives = 0;
  int numFurniture = 0;
  int numOpenings = 0;
  int numKitchenRuns = 0;   ///< fitted kitchens (RoomConfig::kitchenProbability)
  int numWorkstations = 0;  ///< office desks (RoomConfig::officeProbability)
  int numSoftItems = 0;     ///< soft furniture (RoomConfig::softProbability)
};

struct SimScene {
  std::uint64_t seed = 0;
  SimSceneInfo info;
  std::vector<SimFragment> fragments;
  std::vector<SimPair> pairs;
  bool cancelled = false;  ///< progress asked to stop: fragments/pairs are incomplete
};

/// @brief Simulates one scene. Progress stages: "room", "fragment i/n", "pairs".
/// @throws pare::InvalidInput for non-positive counts or sizes in @p config.
[[nodiscard]] SimScene simulateScene(const ScanSimConfig& config, std::uint64_t seed,
                                     const ProgressFn& progress = {});

/// @brief Seed of scene @p index of a dataset generated from @p baseSeed.
[[nodiscard]] std::uint64_t sceneSeed(std::uint64_t baseSeed, int index);

/// @brief Fuses the frames [first, first + count) of a trajectory (every frameStride-th) seen by
///        @p sensor into a fragment, as simulateScene() does. @p seed drives noise and drift.
/// @throws pare::InvalidInput when the range is outside @p T_world_camera.
[[nodiscard]] SimFragment fuseFragment(const RayScene& scene, const DepthSensor& sensor,
                                       const std::vector<Eigen::Isometry3d>& T_world_camera,
                                       int first, int count, const ScanSimConfig& config,
                                       std::uint64_t seed);

/// @brief All pairs (later fragment as source) with overlap in [minOverlap, maxOverlap].
[[nodiscard]] std::vector<SimPair> findPairs(const std::vector<SimFragment>& fragments,
                                             const ScanSimConfig& config);

/// @brief "scene_0007" for index 7.
[[nodiscard]] std::string sceneName(int index);

/// @brief Writes @p dir/scene_XXXX/fragment_YYY.ply for every fragment of @p scene.
/// @return one pairs-file entry per pair (absolute paths; labels {"sim"}, overlap set).
/// @throws pare::IoError when a file cannot be written.
std::vector<io::PairEntry> writeSimSceneFiles(const std::filesystem::path& dir, int index,
                                              const SimScene& scene);

/// @brief Writes every scene (scene i as scene_XXXX with XXXX = firstIndex + i) and
///        @p dir/pairs.txt (`SRC TGT sim <overlap> T00..T33`, paths relative to @p dir).
/// @throws pare::IoError when a file cannot be written.
void writeSimDataset(const std::filesystem::path& dir, const std::vector<SimScene>& scenes,
                     int firstIndex = 0);

}  // namespace pare::sim
