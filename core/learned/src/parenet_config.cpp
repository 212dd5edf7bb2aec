#include <pare/error.hpp>
#include <pare/learned/parenet_config.hpp>

#include <cmath>

namespace pare {

double ParenetConfig::levelVoxel(int level) const {
  return initVoxelSize * std::pow(voxelRatio, level);
}

ParenetConfig parenetConfigByName(const std::string& name) {
  ParenetConfig c;
  if (name == "3dmatch") return c;
  if (name == "3dmatch-5cm") {
    // Our extra indoor configuration: the same network on a 5 cm input voxel (about 4x fewer
    // points, so about 4x cheaper to train on a CPU). Every geometric length of the 3DMatch
    // configuration scales with the voxel; the benchmark's IR radius (0.1 m) does not.
    c.name = "3dmatch-5cm";
    c.initVoxelSize = 0.05;
    c.sigmaD = 0.2;
    c.acceptanceRadius = 0.2;
    c.gtMatchingRadius = 0.1;
    c.finePositiveRadius = 0.1;
    c.fineNegativeRadius = 0.4;
    return c;
  }
  if (name == "3dmatch-5cm-dense") {
    // The 5 cm input with the paper's superpoint spacing (about 20 cm, as its 2.5 cm input gives):
    // the levels are 5, 8, 12.8 and 20.5 cm, about four times the superpoints of 3dmatch-5cm, so
    // a 10-30 % overlap holds more than a handful of them. Every other length is 3dmatch-5cm's, so
    // its weights keep their metric meaning here.
    c = parenetConfigByName("3dmatch-5cm");
    c.name = "3dmatch-5cm-dense";
    c.voxelRatio = 1.6;
    return c;
  }
  if (name != "kitti") {
    std::string known;
    for (const std::string& n : parenetConfigNames()) known += (known.empty() ? "" : ", ") + n;
    throw InvalidInput("unknown PARE-Net config '" + name + "' (known: " + known + ")");
  }
  c.name = "kitti";
  c.initVoxelSize = 0.3;
  c.voxelRatio = 2.5;
  c.outputDim = 64;
  c.transformerHiddenDim = 96;
  c.transformerOutputDim = 128;
  c.sigmaD = 4.8;
  c.numPointsInPatch = 128;
  c.fineTopK = 2;
  c.numHypotheses = 1000;
  c.acceptanceRadius = 0.6;
  c.gtMatchingRadius = 0.6;
  c.circleLogScale = 40.0;
  c.finePositiveRadius = 0.6;
  c.fineNegativeRadius = 1.2;
  c.evalInlierRadius = 1.0;
  return c;
}

std::vector<std::string> parenetConfigNames() {
  return {"3dmatch", "3dmatch-5cm", "3dmatch-5cm-dense", "kitti"};
}

std::vector<std::string> validate(const ParenetConfig& c) {
  std::vector<std::string> p;
  if (!(c.initVoxelSize > 0.0)) p.push_back("initVoxelSize must be > 0");
  if (!(c.voxelRatio > 1.0)) p.push_back("voxelRatio must be > 1");
  if (c.numNeighbors < 1) p.push_back("numNeighbors must be >= 1");
  if (c.outputDim < 6) p.push_back("outputDim must be >= 6");
  if (c.numKernels < 1) p.push_back("numKernels must be >= 1");
  if (c.numHeads < 1 || c.transformerHiddenDim < 1 || c.transformerHiddenDim % c.numHeads != 0) {
    p.push_back("transformerHiddenDim must be a positive multiple of numHeads");
  }
  if (c.transformerInputDim < 1 || c.transformerOutputDim < 1)
    p.push_back("transformer dims must be >= 1");
  if (!(c.sigmaD > 0.0) || !(c.sigmaA > 0.0) || !std::isfinite(c.sigmaD) ||
      !std::isfinite(c.sigmaA)) {
    p.push_back("sigmaD and sigmaA must be > 0");
  }
  if (c.angleK < 1 || c.fineTopK < 1 || c.numRefinementSteps < 0)
    p.push_back("angleK and fineTopK must be >= 1");
  if (!(c.confidenceThreshold >= 0.0) || !(c.gtMatchingRadius > 0.0) ||
      !(c.evalInlierRadius > 0.0)) {
    p.push_back("thresholds and radii must be positive numbers");
  }
  if (!std::isfinite(c.initVoxelSize) || !std::isfinite(c.voxelRatio) ||
      !std::isfinite(c.acceptanceRadius)) {
    p.push_back("voxel sizes and radii must be finite");
  }
  if (c.numPointsInPatch < 1 || c.numCorrespondences < 1 || c.numHypotheses < 1)
    p.push_back("counts must be >= 1");
  if (!(c.acceptanceRadius > 0.0)) p.push_back("acceptanceRadius must be > 0");
  if (c.queryChunk < 1) p.push_back("queryChunk must be >= 1");
  return p;
}

}  // namespace pare
