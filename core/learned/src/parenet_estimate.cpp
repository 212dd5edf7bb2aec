// Cost prediction of a PARE-Net run from the pair alone (no torch).

#include <pare/learned/parenet.hpp>

#include <cstdio>
#include <tuple>

namespace pare {

namespace {

// Peak RSS of `pare bench SRC:TGT --engine parenet --weights random` on the 3DMatch demo pair
// tiled k = 1, 2, 4, 8 times (src+tgt superpoints² summed 0.19M .. 12.1M): 373, 409, 584,
// 1240 MB. Fit: a fixed 360 MB and 72 bytes per superpoint pair.
constexpr double kFixedBytes = 360.0 * 1024 * 1024;
constexpr double kBytesPerSuperpointPair = 72.0 * 1.048576;  // the fit was in MiB per million

}  // namespace

ParenetRunEstimate estimateParenetRun(const ParenetConfig& config, const PointCloud& source,
                                      const PointCloud& target) {
  ParenetRunEstimate e;
  // Four levels (spec §2): superpoints are level 3.
  e.source = pyramidCounts(source, config.initVoxelSize, config.voxelRatio, 3);
  e.target = pyramidCounts(target, config.initVoxelSize, config.voxelRatio, 3);
  const auto ms = static_cast<double>(e.source.superpoints);
  const auto mt = static_cast<double>(e.target.superpoints);
  e.peakMemoryBytes = kFixedBytes + kBytesPerSuperpointPair * (ms * ms + mt * mt);
  return e;
}

std::string parenetScaleProblem(const ParenetConfig& config, const PointCloud& source,
                                const PointCloud& target, std::size_t fewestSuperpoints,
                                std::size_t mostSuperpoints) {
  const ParenetRunEstimate e = estimateParenetRun(config, source, target);
  char text[400];
  for (const auto& [which, cloud, counts] :
       {std::tuple{"source", &source, e.source}, std::tuple{"target", &target, e.target}}) {
    if (counts.superpoints < fewestSuperpoints || counts.superpoints > mostSuperpoints) {
      std::snprintf(text, sizeof text,
                    "the %s cloud gives about %zu superpoints at the %g m voxel of model config %s "
                    "(it works with "
                    "%zu-%zu, room-scale scans)",
                    which, counts.superpoints, counts.superpointVoxel, config.name.c_str(),
                    fewestSuperpoints, mostSuperpoints);
      return text;
    }
    // Points far apart for the input voxel (an object in millimetres: 150 "m" across, "metres"
    // apart) give each its own superpoint, and the network sees a sparse cloud it never met.
    const double spacing = cloudStats(*cloud, 500).medianSpacing;
    if (spacing > 4.0 * config.initVoxelSize) {
      std::snprintf(text, sizeof text,
                    "the %s cloud's points are %.3g m apart (median), far coarser than the %g m "
                    "input voxel of model "
                    "config %s (wrong units, or a sparse scan?)",
                    which, spacing, config.initVoxelSize, config.name.c_str());
      return text;
    }
  }
  return {};
}

}  // namespace pare
