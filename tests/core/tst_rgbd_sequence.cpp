// Real RGB-D sequences fused into fragments: the 16-bit depth PNG reader (every row filter, bad
// files), the TUM folder's pose interpolation, the fusion of a synthetic corner scene seen by a
// moving camera (points on the true surfaces, pair poses from the camera poses), and the ICP
// refinement of slightly wrong poses.

#include <pare/sim/rgbd_sequence.hpp>

#include <QTemporaryDir>
#include <QtTest/QtTest>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <random>
#include <zlib.h>

#include "io_error.hpp"

using namespace pare;
using namespace pare::sim;
namespace fs = std::filesystem;

namespace {

void appendBigEndian(std::string& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8)
    out.push_back(static_cast<char>((v >> shift) & 0xFF));
}

void appendChunk(std::string& png, const char* type, const std::string& data) {
  appendBigEndian(png, static_cast<std::uint32_t>(data.size()));
  const std::string body = std::string(type, 4) + data;
  png += body;
  appendBigEndian(png, static_cast<std::uint32_t>(
                           crc32(0, reinterpret_cast<const Bytef*>(body.data()), body.size())));
}

int paethPredictor(int a, int b, int c) {
  const int p = a + b - c;
  const int pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  if (pa <= pb && pa <= pc) return a;
  return pb <= pc ? b : c;
}

/// A PNG of @p image, row y filtered with type y % 5 (so every filter is read back).
std::string encodePng(const DepthImage& image, int bitDepth = 16) {
  const std::size_t stride = static_cast<std::size_t>(image.width) * (bitDepth / 8);
  std::string raw;
  std::vector<unsigned char> previous(stride, 0);
  for (int y = 0; y < image.height; ++y) {
    std::vector<unsigned char> row(stride);
    for (int x = 0; x < image.width; ++x) {
      const std::uint16_t v = image.values[static_cast<std::size_t>(y) * image.width + x];
      if (bitDepth == 16) {
        row[2 * x] = static_cast<unsigned char>(v >> 8);
        row[2 * x + 1] = static_cast<unsigned char>(v & 0xFF);
      } else {
        row[x] = static_cast<unsigned char>(v & 0xFF);
      }
    }
    const int type = y % 5;
    const int bpp = bitDepth / 8;
    raw.push_back(static_cast<char>(type));
    for (std::size_t i = 0; i < stride; ++i) {
      const int left = i >= static_cast<std::size_t>(bpp) ? row[i - bpp] : 0;
      const int up = previous[i];
      const int upLeft = i >= static_cast<std::size_t>(bpp) ? previous[i - bpp] : 0;
      const int predictor = type == 0   ? 0
                            : type == 1 ? left
                            : type == 2 ? up
                            : type == 3 ? (left + up) / 2
                                        : paethPredictor(left, up, upLeft);
      raw.push_back(static_cast<char>((row[i] - predictor) & 0xFF));
    }
    previous = row;
  }
  uLongf size = compressBound(static_cast<uLong>(raw.size()));
  std::string compressed(size, '\0');
  compress(reinterpret_cast<Bytef*>(compressed.data()), &size,
           reinterpret_cast<const Bytef*>(raw.data()), static_cast<uLong>(raw.size()));
  compressed.resize(size);
  std::string png("\x89PNG\r\n\x1a\n", 8);
  std::string header;
  appendBigEndian(header, static_cast<std::uint32_t>(image.width));
  appendBigEndian(header, static_cast<std::uint32_t>(image.height));
  header += std::string{static_cast<char>(bitDepth), 0, 0, 0, 0};
  appendChunk(png, "IHDR", header);
  // Two IDAT chunks: the reader must join them.
  appendChunk(png, "IDAT", compressed.substr(0, compressed.size() / 2));
  appendChunk(png, "IDAT", compressed.substr(compressed.size() / 2));
  appendChunk(png, "IEND", "");
  return png;
}

void writeFile(const fs::path& file, const std::string& bytes) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

/// A room corner seen from inside: the wall z = 3, the floor y = 1.2 (camera y points down),
/// the side wall x = 1.5 and a box (x in [-0.5, 0], y in [0.7, 1.2], z in [2, 2.5]).
double castCorner(const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double best = std::numeric_limits<double>::infinity();
  const auto plane = [&](int axis, double value) {
    if (std::abs(d[axis]) < 1e-9) return;
    const double t = (value - o[axis]) / d[axis];
    if (t > 1e-6) best = std::min(best, t);
  };
  plane(2, 3.0);
  plane(1, 1.2);
  plane(0, 1.5);
  const Eigen::Vector3d lo(-0.5, 0.7, 2.0), hi(0.0, 1.2, 2.5);
  double t0 = 0, t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-12) {
      if (o[a] < lo[a] || o[a] > hi[a]) t1 = -1;
      continue;
    }
    double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (t1 >= t0 && t0 > 1e-6) best = std::min(best, t0);
  return best;
}

Eigen::Isometry3d cameraPose(double s) {  // s in [0, 1] along the path (and on beyond)
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(0.35 * s - 0.1, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(0.05 * s, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(-0.6 + 0.9 * s, 0.1 * s, 0.2 * s);
  return T;
}

/// A TUM folder: @p frames depth images of the corner (80 x 60, fx = fy = 60) along
/// cameraPose(), at 30 Hz from t = 100, and ground truth at 100 Hz from t = 99.9.
std::vector<Eigen::Isometry3d> writeTumFolder(const fs::path& dir, int frames, RgbdIntrinsics& k) {
  fs::create_directories(dir / "depth");
  k.fx = k.fy = 60.0;
  k.cx = 39.5;
  k.cy = 29.5;
  k.depthScale = 5000.0;
  const double duration = (frames - 1) / 30.0;
  std::ofstream gt(dir / "groundtruth.txt");
  gt << "# ground truth trajectory\n# timestamp tx ty tz qx qy qz qw\n" << std::setprecision(12);
  for (double t = 99.9; t <= 100.0 + duration + 0.1; t += 0.01) {
    const Eigen::Isometry3d T = cameraPose((t - 100.0) / duration);
    const Eigen::Quaterniond q(T.linear());
    gt << t << ' ' << T.translation().x() << ' ' << T.translation().y() << ' '
       << T.translation().z() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z() << ' ' << q.w()
       << '\n';
  }
  std::ofstream list(dir / "depth.txt");
  list << "# depth maps\n" << std::setprecision(12);
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i < frames; ++i) {
    const double t = 100.0 + i / 30.0;
    const Eigen::Isometry3d T = cameraPose((t - 100.0) / duration);
    poses.push_back(T);
    DepthImage image{80, 60, std::vector<std::uint16_t>(80 * 60, 0)};
    for (int v = 0; v < image.height; ++v) {
      for (int u = 0; u < image.width; ++u) {
        const Eigen::Vector3d ray((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
        const double t_hit = castCorner(T.translation(), T.linear() * ray.normalized());
        const double z = t_hit / ray.norm();  // depth along the optical axis
        if (std::isfinite(z) && z < 10.0)
          image.values[static_cast<std::size_t>(v) * image.width + u] =
              static_cast<std::uint16_t>(std::lround(z * k.depthScale));
      }
    }
    const std::string name = "depth/" + std::to_string(i) + ".png";
    writeFile(dir / name, encodePng(image));
    list << t << ' ' << name << '\n';
  }
  return poses;
}

double rotationDeg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * 180.0 / M_PI;
}

}  // namespace

class TestRgbdSequence : public QObject {
  Q_OBJECT
private Q_SLOTS:
  void depthPngReadsEveryRowFilter();
  void badDepthPngsNameTheFile();
  void tumPosesAreInterpolatedAtTheDepthTimes();
  void fusedFragmentsLieOnTheSurfacesWithTheirPoses_data();
  void fusedFragmentsLieOnTheSurfacesWithTheirPoses();
  void icpRefinementMendsSmallPoseErrorsAndDropsLargeOnes();
};

void TestRgbdSequence::depthPngReadsEveryRowFilter() {
  QTemporaryDir tmp;
  DepthImage image{13, 11, {}};
  std::mt19937 rng(7);
  for (int i = 0; i < image.width * image.height; ++i)
    image.values.push_back(static_cast<std::uint16_t>(rng() & 0xFFFF));
  const fs::path file = fs::path(tmp.path().toStdString()) / "d.png";
  writeFile(file, encodePng(image));
  const DepthImage read = readDepthPng(file);
  QCOMPARE(read.width, 13);
  QCOMPARE(read.height, 11);
  QVERIFY(read.values == image.values);
}

void TestRgbdSequence::badDepthPngsNameTheFile() {
  QTemporaryDir tmp;
  const fs::path dir = tmp.path().toStdString();
  const auto read = [](const fs::path& f) { (void)readDepthPng(f); };
  DepthImage image{8, 6, std::vector<std::uint16_t>(48, 1234)};
  const std::string good = encodePng(image);
  test::verifyFileError(dir / "missing.png", QByteArray(), "", read);
  test::verifyFileError(dir / "text.png", "not a png at all", "signature", read);
  test::verifyFileError(dir / "cut.png",
                        QByteArray::fromStdString(good.substr(0, good.size() - 30)), "truncated",
                        read);
  test::verifyFileError(dir / "eight.png", QByteArray::fromStdString(encodePng(image, 8)),
                        "16-bit greyscale", read);
  std::string corrupt = good;
  corrupt[corrupt.size() - 40] = static_cast<char>(corrupt[corrupt.size() - 40] ^ 0x5A);
  test::verifyFileError(dir / "corrupt.png", QByteArray::fromStdString(corrupt), "PNG", read);
  // A header claiming 16 000 x 16 000 pixels over the 8 x 6 image's few bytes: refused as
  // truncated before the half-gigabyte of rows is allocated.
  std::string huge = good;
  const std::string side{'\0', '\0', '\x3e', '\x80'};  // 16 000, big-endian
  huge.replace(16, 4, side);
  huge.replace(20, 4, side);
  test::verifyFileError(dir / "huge.png", QByteArray::fromStdString(huge),
                        "cannot hold 16000 x 16000", read);
}

void TestRgbdSequence::tumPosesAreInterpolatedAtTheDepthTimes() {
  QTemporaryDir tmp;
  const fs::path dir = tmp.path().toStdString();
  RgbdIntrinsics k;
  const auto truth = writeTumFolder(dir, 9, k);
  const auto frames = loadTumSequence(dir);
  QCOMPARE(frames.size(), std::size_t{9});
  for (std::size_t i = 0; i < frames.size(); ++i) {
    // Depth at 30 Hz between 100 Hz poses: linear and slerp interpolation of a smooth path.
    QVERIFY2((frames[i].T_world_camera.translation() - truth[i].translation()).norm() < 2e-4,
             std::to_string(i).c_str());
    QVERIFY(rotationDeg(frames[i].T_world_camera, truth[i]) < 0.02);
  }
  // A time offset moves the lookup: 1/30 s later is the next frame's pose.
  const auto shifted = loadTumSequence(dir, 0.05, 1.0 / 30.0);
  QVERIFY((shifted[0].T_world_camera.translation() - truth[1].translation()).norm() < 2e-4);
  // Malformed trajectory and an empty one name their file.
  std::ofstream(dir / "groundtruth.txt") << "100.0 1 2 3\n";
  test::verifyFileError(dir / "groundtruth.txt", QByteArray(), "timestamp tx ty tz",
                        [&](const fs::path&) { (void)loadTumSequence(dir); });
  std::ofstream(dir / "groundtruth.txt") << "# nothing\n";
  test::verifyFileError(dir / "groundtruth.txt", QByteArray(), "no poses",
                        [&](const fs::path&) { (void)loadTumSequence(dir); });
}

void TestRgbdSequence::fusedFragmentsLieOnTheSurfacesWithTheirPoses_data() {
  QTest::addColumn<bool>("tsdf");
  QTest::newRow("cell averages") << false;
  QTest::newRow("tsdf") << true;
}

void TestRgbdSequence::fusedFragmentsLieOnTheSurfacesWithTheirPoses() {
  QFETCH(bool, tsdf);
  QTemporaryDir tmp;
  const fs::path dir = tmp.path().toStdString();
  RgbdIntrinsics k;
  const auto truth = writeTumFolder(dir, 12, k);
  RgbdFusionConfig cfg;
  cfg.tsdf = tsdf;
  // The test's 80 x 60 images see 2-5 cm per pixel: voxels of that size keep the volume closed.
  cfg.tsdfVoxel = 0.02f;
  cfg.tsdfTruncation = 0.06f;
  cfg.fusion.framesPerFragment = 4;
  cfg.fragmentStride = 2;
  cfg.fusion.minFragmentPoints = 500;
  cfg.fusion.fusionVolume = Eigen::AlignedBox3f();  // keep everything
  const SimScene scene = fuseRgbdSequence(loadTumSequence(dir), k, cfg);
  QCOMPARE(scene.fragments.size(), std::size_t{5});  // windows at 0, 2, 4, 6, 8
  for (const SimFragment& f : scene.fragments) {
    QVERIFY(f.cloud.size() > 500);
    QVERIFY((f.T_world_fragment.translation() -
             truth[static_cast<std::size_t>(f.firstFrame)].translation())
                .norm() < 2e-4);
    // In the world the fused points lie on the corner's surfaces (depth quantised at 0.2 mm);
    // the 2.5 cm voxels' centroids round the edges, by less than a voxel.
    int onSurface = 0;
    int nearSurface = 0;
    for (const Eigen::Vector3f& p : f.cloud.points) {
      const Eigen::Vector3d w = f.T_world_fragment * p.cast<double>();
      const double d = std::min({std::abs(w.z() - 3.0), std::abs(w.y() - 1.2),
                                 std::abs(w.x() - 1.5), std::abs(w.z() - 2.0),
                                 std::abs(w.x() + 0.5), std::abs(w.x()), std::abs(w.y() - 0.7)});
      onSurface += d < 0.005 ? 1 : 0;
      nearSurface += d < 0.0125 ? 1 : 0;
    }
    const std::string counts = std::to_string(onSurface) + " and " + std::to_string(nearSurface) +
                               " of " + std::to_string(f.cloud.size());
    QVERIFY2(onSurface > 0.85 * static_cast<double>(f.cloud.size()), counts.c_str());
    QVERIFY2(nearSurface > 0.995 * static_cast<double>(f.cloud.size()), counts.c_str());
  }
  QVERIFY(!scene.pairs.empty());
  for (const SimPair& p : scene.pairs) {
    const SimFragment& s = scene.fragments[static_cast<std::size_t>(p.source)];
    const SimFragment& t = scene.fragments[static_cast<std::size_t>(p.target)];
    QVERIFY2(std::abs(s.firstFrame - t.firstFrame) >= 4, "a pair shares frames");
    const Eigen::Isometry3d expected = t.T_world_fragment.inverse() * s.T_world_fragment;
    QVERIFY(rotationDeg(p.T_target_source, expected) < 1e-6);
    QVERIFY((p.T_target_source.translation() - expected.translation()).norm() < 1e-6);
  }
  // Too few frames for one fragment, and bad settings.
  cfg.fusion.framesPerFragment = 50;
  QVERIFY_THROWS_EXCEPTION(InvalidInput, (void)fuseRgbdSequence(loadTumSequence(dir), k, cfg));
  cfg.fusion.framesPerFragment = 4;
  k.fx = 0;
  QVERIFY_THROWS_EXCEPTION(InvalidInput, (void)fuseRgbdSequence(loadTumSequence(dir), k, cfg));
}

void TestRgbdSequence::icpRefinementMendsSmallPoseErrorsAndDropsLargeOnes() {
  QTemporaryDir tmp;
  const fs::path dir = tmp.path().toStdString();
  RgbdIntrinsics k;
  (void)writeTumFolder(dir, 12, k);
  RgbdFusionConfig cfg;
  cfg.fusion.framesPerFragment = 4;
  cfg.fragmentStride = 4;
  cfg.fusion.minFragmentPoints = 500;
  cfg.fusion.fusionVolume = Eigen::AlignedBox3f();
  SimScene scene = fuseRgbdSequence(loadTumSequence(dir), k, cfg);
  QVERIFY(scene.pairs.size() >= 2);
  std::vector<Eigen::Isometry3d> exact;
  for (const SimPair& p : scene.pairs) exact.push_back(p.T_target_source);
  // Pair 0: 2 deg and 3 cm off, as a motion-capture clock error does; pair 1: 30 deg off.
  Eigen::Isometry3d small = Eigen::Isometry3d::Identity();
  small.linear() = Eigen::AngleAxisd(2.0 * M_PI / 180.0, Eigen::Vector3d(1, 2, 0).normalized())
                       .toRotationMatrix();
  small.translation() = Eigen::Vector3d(0.03, 0, 0);
  Eigen::Isometry3d large = Eigen::Isometry3d::Identity();
  large.linear() =
      Eigen::AngleAxisd(30.0 * M_PI / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  scene.pairs[0].T_target_source = small * exact[0];
  scene.pairs[1].T_target_source = large * exact[1];
  const std::size_t before = scene.pairs.size();
  const int source0 = scene.pairs[0].source;
  const int target0 = scene.pairs[0].target;
  const PairRefinement r = refinePairsWithIcp(scene);
  QCOMPARE(r.kept + r.dropped, static_cast<int>(before));
  QVERIFY(r.dropped >= 1);
  QCOMPARE(scene.pairs.size(), static_cast<std::size_t>(r.kept));
  // The mended pair is back within a fraction of the error it had; the 30 deg one is gone.
  QVERIFY(!scene.pairs.empty());
  QCOMPARE(scene.pairs[0].source, source0);  // kept pairs keep their order
  QCOMPARE(scene.pairs[0].target, target0);
  const SimPair& mended = scene.pairs[0];
  QVERIFY2(rotationDeg(mended.T_target_source, exact[0]) < 0.5,
           std::to_string(rotationDeg(mended.T_target_source, exact[0])).c_str());
  QVERIFY((mended.T_target_source.translation() - exact[0].translation()).norm() < 0.01);
  for (const SimPair& p : scene.pairs)
    QVERIFY(rotationDeg(p.T_target_source, large * exact[1]) > 10.0);
}

QTEST_GUILESS_MAIN(TestRgbdSequence)
#include "tst_rgbd_sequence.moc"
