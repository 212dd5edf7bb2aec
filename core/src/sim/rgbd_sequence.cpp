#include <pare/engines/icp.hpp>
#include <pare/error.hpp>
#include <pare/geometry/voxel_grid.hpp>
#include <pare/sim/rgbd_sequence.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <zlib.h>

#include "cell_averager.hpp"
#include "io/text_input.hpp"

namespace pare::sim {
namespace {

namespace fs = std::filesystem;
using io::detail::LineReader;
using io::detail::parseDouble;
using io::detail::splitWords;

std::uint32_t bigEndian32(const unsigned char* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}

int paeth(int a, int b, int c) {
  const int p = a + b - c;
  const int pa = std::abs(p - a);
  const int pb = std::abs(p - b);
  const int pc = std::abs(p - c);
  if (pa <= pb && pa <= pc) return a;
  return pb <= pc ? b : c;
}

/// Undoes the PNG row filters in place (@p rows: height rows of 1 + stride bytes).
void unfilter(const fs::path& file, std::vector<unsigned char>& rows, int height,
              std::size_t stride, int bpp) {
  std::vector<unsigned char> zero(stride, 0);
  const unsigned char* previous = zero.data();
  for (int y = 0; y < height; ++y) {
    unsigned char* row = rows.data() + static_cast<std::size_t>(y) * (stride + 1);
    const int type = row[0];
    unsigned char* cur = row + 1;
    for (std::size_t i = 0; i < stride; ++i) {
      const int left = i >= static_cast<std::size_t>(bpp) ? cur[i - bpp] : 0;
      const int up = previous[i];
      const int upLeft = i >= static_cast<std::size_t>(bpp) ? previous[i - bpp] : 0;
      int predictor = 0;
      switch (type) {
        case 0:
          break;
        case 1:
          predictor = left;
          break;
        case 2:
          predictor = up;
          break;
        case 3:
          predictor = (left + up) / 2;
          break;
        case 4:
          predictor = paeth(left, up, upLeft);
          break;
        default:
          throw IoError(file, "corrupt PNG: unknown row filter " + std::to_string(type) +
                                  " in row " + std::to_string(y));
      }
      cur[i] = static_cast<unsigned char>(cur[i] + predictor);
    }
    previous = cur;
  }
}

/// A sparse truncated signed distance volume (as 3DMatch fused its fragments): each depth pixel
/// updates the voxels along its ray within the truncation band; the surface is where the
/// averaged distance changes sign between neighbouring voxels.
class SparseTsdf {
public:
  SparseTsdf(float voxel, float truncation) : voxel_(voxel), truncation_(truncation) {
    cells_.reserve(1u << 22);  // a fragment's few million voxels without rehashing
  }

  /// One measurement: the camera at @p eye saw @p surface (both in the volume's frame).
  void integrate(const Eigen::Vector3f& eye, const Eigen::Vector3f& surface) {
    const Eigen::Vector3f ray = surface - eye;
    const float depth = ray.norm();
    if (!(depth > truncation_)) return;
    const Eigen::Vector3f dir = ray / depth;
    for (float t = -truncation_; t <= truncation_; t += 0.5f * voxel_) {
      const Eigen::Vector3f p = surface + t * dir;
      Cell& c = cells_[key(p)];
      const float sdf = std::clamp(-t / truncation_, -1.0f, 1.0f);  // + in front of the surface
      c.sdf = (c.sdf * c.weight + sdf) / (c.weight + 1.0f);
      c.weight += 1.0f;
    }
  }

  /// Zero crossings between voxel centres along x, y and z where both sides were seen at least
  /// @p minWeight times.
  [[nodiscard]] std::vector<Eigen::Vector3f> surface(float minWeight) const {
    std::vector<Eigen::Vector3f> out;
    for (const auto& [k, c] : cells_) {
      if (c.weight < minWeight) continue;
      const Eigen::Vector3i i = unpackCell(k);
      for (int a = 0; a < 3; ++a) {
        Eigen::Vector3i j = i;
        j[a] += 1;
        const auto it = cells_.find(packCell(j));
        if (it == cells_.end() || it->second.weight < minWeight) continue;
        const float s0 = c.sdf, s1 = it->second.sdf;
        if ((s0 > 0) == (s1 > 0) || std::abs(s0 - s1) > 1.5f) continue;  // no crossing / a jump
        const float f = s0 / (s0 - s1);
        Eigen::Vector3f p = (i.cast<float>() + Eigen::Vector3f::Constant(0.5f)) * voxel_;
        p[a] += f * voxel_;
        out.push_back(p);
      }
    }
    return out;
  }

private:
  struct Cell {
    float sdf = 0.0f;
    float weight = 0.0f;
  };
  [[nodiscard]] std::uint64_t key(const Eigen::Vector3f& p) const {
    return packCell(Eigen::Vector3i(static_cast<int>(std::floor(p.x() / voxel_)),
                                    static_cast<int>(std::floor(p.y() / voxel_)),
                                    static_cast<int>(std::floor(p.z() / voxel_))));
  }
  float voxel_;
  float truncation_;
  std::unordered_map<std::uint64_t, Cell> cells_;
};

/// Camera pose from a TUM line's "tx ty tz qx qy qz qw".
Eigen::Isometry3d tumPose(const double* v) {
  Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return T;
}

struct StampedPose {
  double time;
  Eigen::Isometry3d pose;
};

std::vector<StampedPose> readTrajectory(const fs::path& file) {
  const std::string bytes = io::detail::readFileBytes(file);
  LineReader lines(bytes);
  std::string_view line;
  std::vector<StampedPose> poses;
  while (lines.nextContent(line)) {
    const auto words = splitWords(line);
    double v[8];
    bool ok = words.size() == 8;
    for (std::size_t i = 0; ok && i < 8; ++i)
      ok = parseDouble(words[i], v[i]) && std::isfinite(v[i]);
    const double qn = std::sqrt(v[4] * v[4] + v[5] * v[5] + v[6] * v[6] + v[7] * v[7]);
    if (!ok || !(qn > 0.5 && qn < 1.5))
      throw IoError(file, "line " + std::to_string(lines.lineNumber()) +
                              ": expected 'timestamp tx ty tz qx qy qz qw'");
    if (!poses.empty() && v[0] <= poses.back().time)
      throw IoError(file,
                    "line " + std::to_string(lines.lineNumber()) + ": timestamps must increase");
    poses.push_back({v[0], tumPose(v + 1)});
  }
  if (poses.empty()) throw IoError(file, "no poses");
  return poses;
}

/// The pose at @p t between its two neighbours (slerp), or false outside / in a gap.
bool interpolate(const std::vector<StampedPose>& poses, double t, double maxGap,
                 Eigen::Isometry3d& out) {
  const auto after = std::lower_bound(poses.begin(), poses.end(), t,
                                      [](const StampedPose& p, double x) { return p.time < x; });
  if (after == poses.end()) return false;
  if (after->time == t) {
    out = after->pose;
    return true;
  }
  if (after == poses.begin()) return false;
  const StampedPose& a = *(after - 1);
  const StampedPose& b = *after;
  if (b.time - a.time > maxGap) return false;
  const double s = (t - a.time) / (b.time - a.time);
  const Eigen::Quaterniond qa(a.pose.linear());
  const Eigen::Quaterniond qb(b.pose.linear());
  out = Eigen::Isometry3d::Identity();
  out.linear() = qa.slerp(s, qb).toRotationMatrix();
  out.translation() = (1.0 - s) * a.pose.translation() + s * b.pose.translation();
  return true;
}

void validate(const RgbdIntrinsics& k, const RgbdFusionConfig& c) {
  const auto require = [](bool ok, const std::string& what) {
    if (!ok) throw InvalidInput("fuseRgbdSequence: " + what);
  };
  require(k.fx > 0 && k.fy > 0 && std::isfinite(k.cx) && std::isfinite(k.cy),
          "intrinsics need fx, fy > 0");
  require(k.depthScale > 0, "the depth scale must be > 0");
  require(c.fusion.framesPerFragment >= 1 && c.fragmentStride >= 1 && c.pixelStride >= 1,
          "frames per fragment, fragment stride and pixel stride must be >= 1");
  require(c.minDepth > 0 && c.maxDepth > c.minDepth, "bad depth range");
  require(c.fusion.fusionCell > 0 && c.fusion.voxelSize > 0 && c.fusion.overlapRadius > 0,
          "fusion cell, voxel size and overlap radius must be > 0");
  require(!c.tsdf || (c.tsdfVoxel > 0 && c.tsdfTruncation >= c.tsdfVoxel),
          "the TSDF voxel must be > 0 and the truncation at least one voxel");
}

}  // namespace

DepthImage readDepthPng(const fs::path& file) {
  const std::string bytes = io::detail::readFileBytes(file);
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (bytes.size() < 8 || std::memcmp(p, kSignature, 8) != 0)
    throw IoError(file, "not a PNG file (no PNG signature)");
  DepthImage image;
  int bitDepth = 0;
  int colourType = -1;
  int interlace = 0;
  std::string compressed;
  bool ended = false;
  for (std::size_t at = 8; at < bytes.size() && !ended;) {
    if (bytes.size() - at < 12) throw IoError(file, "truncated PNG (a chunk header is cut off)");
    const std::uint32_t length = bigEndian32(p + at);
    const std::string type(bytes.data() + at + 4, 4);
    if (length > bytes.size() - at - 12)
      throw IoError(file, "truncated PNG (chunk " + type + " is cut off)");
    const unsigned char* data = p + at + 8;
    if (type == "IHDR") {
      if (length != 13) throw IoError(file, "corrupt PNG (bad IHDR)");
      image.width = static_cast<int>(bigEndian32(data));
      image.height = static_cast<int>(bigEndian32(data + 4));
      bitDepth = data[8];
      colourType = data[9];
      interlace = data[12];
    } else if (type == "IDAT") {
      compressed.append(reinterpret_cast<const char*>(data), length);
    } else if (type == "IEND") {
      ended = true;
    }
    at += 12 + static_cast<std::size_t>(length);
  }
  if (colourType < 0) throw IoError(file, "corrupt PNG (no IHDR chunk)");
  if (bitDepth != 16 || colourType != 0 || interlace != 0) {
    throw IoError(file, "not a 16-bit greyscale depth PNG (bit depth " + std::to_string(bitDepth) +
                            ", colour type " + std::to_string(colourType) +
                            (interlace ? ", interlaced" : "") + ")");
  }
  if (image.width <= 0 || image.height <= 0 || image.width > 16384 || image.height > 16384)
    throw IoError(file, "unusable PNG size " + std::to_string(image.width) + " x " +
                            std::to_string(image.height));
  if (!ended) throw IoError(file, "truncated PNG (no IEND chunk)");
  const std::size_t stride = static_cast<std::size_t>(image.width) * 2;
  const std::size_t rowBytes = static_cast<std::size_t>(image.height) * (stride + 1);
  // Deflate expands at most 1032-fold: a larger image cannot be in these bytes, and a few bytes
  // claiming 16384 x 16384 would otherwise allocate 512 MB before zlib finds them short.
  if (rowBytes / 1032 > compressed.size() + 16)
    throw IoError(file, "truncated PNG (" + std::to_string(compressed.size()) +
                            " bytes of image data cannot hold " + std::to_string(image.width) +
                            " x " + std::to_string(image.height) + " pixels)");
  std::vector<unsigned char> rows(rowBytes);
  uLongf size = static_cast<uLongf>(rows.size());
  const int status =
      uncompress(rows.data(), &size, reinterpret_cast<const Bytef*>(compressed.data()),
                 static_cast<uLong>(compressed.size()));
  if (status != Z_OK || size != rows.size())
    throw IoError(file, "corrupt or truncated PNG image data");
  unfilter(file, rows, image.height, stride, 2);
  image.values.resize(static_cast<std::size_t>(image.width) * image.height);
  for (int y = 0; y < image.height; ++y) {
    const unsigned char* row = rows.data() + static_cast<std::size_t>(y) * (stride + 1) + 1;
    for (int x = 0; x < image.width; ++x) {
      image.values[static_cast<std::size_t>(y) * image.width + x] =
          static_cast<std::uint16_t>((row[2 * x] << 8) | row[2 * x + 1]);
    }
  }
  return image;
}

std::vector<RgbdFrame> loadTumSequence(const fs::path& folder, double maxGap, double timeOffset) {
  const std::vector<StampedPose> poses = readTrajectory(folder / "groundtruth.txt");
  const fs::path list = folder / "depth.txt";
  const std::string bytes = io::detail::readFileBytes(list);
  LineReader lines(bytes);
  std::string_view line;
  std::vector<RgbdFrame> frames;
  while (lines.nextContent(line)) {
    const auto words = splitWords(line);
    double t = 0.0;
    if (words.size() != 2 || !parseDouble(words[0], t) || !std::isfinite(t))
      throw IoError(list, "line " + std::to_string(lines.lineNumber()) +
                              ": expected 'timestamp depth/NAME.png'");
    RgbdFrame frame;
    frame.depth = folder / std::string(words[1]);
    frame.timestamp = t;
    if (interpolate(poses, t + timeOffset, maxGap, frame.T_world_camera))
      frames.push_back(std::move(frame));
  }
  if (frames.empty()) throw IoError(list, "no depth frame lies within the ground-truth trajectory");
  return frames;
}

SimScene fuseRgbdSequence(const std::vector<RgbdFrame>& frames, const RgbdIntrinsics& k,
                          const RgbdFusionConfig& cfg, const ProgressFn& progress) {
  validate(k, cfg);
  const int perFragment = cfg.fusion.framesPerFragment;
  if (static_cast<int>(frames.size()) < perFragment) {
    throw InvalidInput("fuseRgbdSequence: " + std::to_string(frames.size()) +
                       " frames, fewer than one fragment's " + std::to_string(perFragment));
  }
  const int count = (static_cast<int>(frames.size()) - perFragment) / cfg.fragmentStride + 1;
  ProgressScope scope(progress);
  SimScene out;
  const bool crop = !cfg.fusion.fusionVolume.isEmpty();
  for (int f = 0; f < count; ++f) {
    if (!scope.report(0.9f * static_cast<float>(f) / static_cast<float>(count),
                      "fragment " + std::to_string(f + 1) + "/" + std::to_string(count))) {
      out.cancelled = true;
      return out;
    }
    SimFragment frag;
    frag.firstFrame = f * cfg.fragmentStride;
    frag.T_world_fragment = frames[static_cast<std::size_t>(frag.firstFrame)].T_world_camera;
    const Eigen::Isometry3d T_fragment_world = frag.T_world_fragment.inverse();
    CellAverager averager(cfg.fusion.fusionCell);
    std::optional<SparseTsdf> tsdf;
    if (cfg.tsdf) tsdf.emplace(cfg.tsdfVoxel, cfg.tsdfTruncation);
    for (int i = frag.firstFrame; i < frag.firstFrame + perFragment; ++i) {
      const RgbdFrame& frame = frames[static_cast<std::size_t>(i)];
      frag.T_world_camera.push_back(frame.T_world_camera);
      const DepthImage depth = readDepthPng(frame.depth);
      const Eigen::Isometry3f T =
          (T_fragment_world * frame.T_world_camera).cast<float>();  // camera -> fragment
      for (int v = 0; v < depth.height; v += cfg.pixelStride) {
        for (int u = 0; u < depth.width; u += cfg.pixelStride) {
          const std::uint16_t raw = depth.values[static_cast<std::size_t>(v) * depth.width + u];
          if (raw == 0) continue;  // no return
          const auto z = static_cast<float>(raw / k.depthScale);
          if (z < cfg.minDepth || z > cfg.maxDepth) continue;
          const Eigen::Vector3f camera(static_cast<float>((u - k.cx) / k.fx) * z,
                                       static_cast<float>((v - k.cy) / k.fy) * z, z);
          const Eigen::Vector3f point = T * camera;
          if (crop && !cfg.fusion.fusionVolume.contains(point)) continue;
          if (cfg.tsdf)
            tsdf->integrate(T.translation(), point);
          else
            averager.add(point, point);
        }
      }
    }
    frag.cloud.points = gridSubsample(tsdf ? tsdf->surface(cfg.tsdfMinWeight) : averager.averages(),
                                      cfg.fusion.voxelSize);
    out.fragments.push_back(std::move(frag));
  }
  if (!scope.report(0.92f, "pairs")) {
    out.cancelled = true;
    return out;
  }
  // Fragments that share frames share measurements: such a pair would be too easy.
  for (const SimPair& pair : findPairs(out.fragments, cfg.fusion)) {
    const int a = out.fragments[static_cast<std::size_t>(pair.source)].firstFrame;
    const int b = out.fragments[static_cast<std::size_t>(pair.target)].firstFrame;
    if (std::abs(a - b) >= perFragment) out.pairs.push_back(pair);
  }
  scope.report(1.0f, "pairs");
  return out;
}

PairRefinement refinePairsWithIcp(SimScene& scene, double maxRotationDeg, double maxTranslation) {
  IcpConfig config;
  config.maxCorrespondenceDistance = 0.05;
  const IcpEngine icp(config);
  std::vector<std::shared_ptr<const PointCloud>> clouds;
  for (const SimFragment& f : scene.fragments)
    clouds.push_back(std::make_shared<const PointCloud>(f.cloud));
  PairRefinement summary;
  std::vector<double> rotations;
  std::vector<double> translations;
  std::vector<SimPair> kept;
  for (SimPair pair : scene.pairs) {
    const RegistrationInput input(clouds[static_cast<std::size_t>(pair.source)],
                                  clouds[static_cast<std::size_t>(pair.target)],
                                  pair.T_target_source);
    const RegistrationResult result = icp.run(input);
    const Eigen::Isometry3d delta = result.T_target_source * pair.T_target_source.inverse();
    const double degrees = Eigen::AngleAxisd(delta.linear()).angle() * 180.0 / M_PI;
    const double metres =
        (result.T_target_source.translation() - pair.T_target_source.translation()).norm();
    if (!result.succeeded() || degrees > maxRotationDeg || metres > maxTranslation) {
      ++summary.dropped;
      continue;
    }
    pair.T_target_source = result.T_target_source;
    rotations.push_back(degrees);
    translations.push_back(metres);
    kept.push_back(pair);
  }
  const auto median = [](std::vector<double>& v) {
    if (v.empty()) return 0.0;
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  summary.kept = static_cast<int>(kept.size());
  summary.medianRotationDeg = median(rotations);
  summary.medianTranslation = median(translations);
  scene.pairs = std::move(kept);
  return summary;
}

}  // namespace pare::sim
