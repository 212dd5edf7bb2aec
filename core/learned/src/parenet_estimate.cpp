// Cost prediction of a PARE-Net run from the pair alone (no torch).

#include <pare/learned/parenet.hpp>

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

}  // namespace pare
