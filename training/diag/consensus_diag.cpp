// Diagnostic, not built by default (training/README.md, session 17): PARE-Net over K grid
// placements of each pair, and a consensus pick. Placement D adds one point D m below each cloud's
// minimum corner on every axis: the pyramid's grids start at that corner (spec §2.2), so every
// grid moves (the point itself is one isolated node far from the surfaces). The point matches of
// all K runs (loaded frames) are pooled; of the K final poses the one with the most pooled matches within R m wins. ROT_SEED=S turns
// each source by a uniform random rotation first (the ground truth follows).
// Build: ln -s ../../training/diag/consensus_diag.cpp tests/learned/tst_zdiag.cpp, re-run cmake,
// cmake --build build --target tst_zdiag (remove the link afterwards: ctest would run it).
// Run:   build/tests/tst_zdiag PAIRS MODEL R D1 D2 ...   e.g. R 0.2 and D 0 0.13 0.23 0.35.
#include <pare/eval/metrics.hpp>
#include <pare/io/cloud_io.hpp>
#include <pare/io/pairs_file.hpp>
#include <pare/learned/parenet.hpp>
#include <Eigen/Geometry>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <vector>
using namespace pare;
static std::shared_ptr<PointCloud> withCorner(const PointCloud& c, double d) {
  auto o = std::make_shared<PointCloud>();
  o->points = c.points;
  if (d > 0) {
    Eigen::Vector3f mn = c.points[0];
    for (auto& p : c.points) mn = mn.cwiseMin(p);
    o->points.push_back(mn - Eigen::Vector3f::Constant(static_cast<float>(d)));
  }
  return o;
}
static void errors(const Eigen::Isometry3d& T, const Eigen::Isometry3d& G, double& re, double& te) {
  re = eval::rotationErrorDeg(T.linear(), G.linear());
  te = eval::translationError(T.translation(), G.translation());
}
int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(stderr, "usage: %s PAIRS MODEL R D1 [D2...]\n", argv[0]);
    return 2;
  }
  const auto pairs = io::readPairsFile(argv[1]);
  auto model = loadParenetModel(argv[2]);
  const double R = std::atof(argv[3]);
  std::vector<double> ds;
  for (int i = 4; i < argc; ++i) ds.push_back(std::atof(argv[i]));
  ParenetEngine engine(model);
  int okFirst = 0, okCons = 0, okAny = 0, okVote = 0;
  for (const auto& p : pairs) {
    PointCloud src = io::readCloud(p.source);
    const PointCloud tgt = io::readCloud(p.target);
    Eigen::Isometry3d G = p.T_target_source;
    if (const char* rs = std::getenv("ROT_SEED")) {  // turn the source by a random rotation (uniform quaternion)
      static std::mt19937_64 rng(std::strtoull(rs, nullptr, 10));
      std::normal_distribution<double> n(0.0, 1.0);
      Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
      q.normalize();
      const Eigen::Matrix3f Rf = q.toRotationMatrix().cast<float>();
      for (auto& x : src.points) x = Rf * x;
      Eigen::Isometry3d Rt = Eigen::Isometry3d::Identity();
      Rt.linear() = q.toRotationMatrix();
      G = G * Rt.inverse();
    }
    std::vector<Eigen::Isometry3d> poses;
    std::vector<int> own;
    std::vector<PointMatch> pool;
    std::vector<int> okRun;
    for (double d : ds) {
      RegistrationInput in(withCorner(src, d), withCorner(tgt, d));
      const auto r = engine.run(in);
      poses.push_back(r.T_target_source);
      own.push_back(static_cast<int>(r.numInliers));
      pool.insert(pool.end(), r.pointMatches.begin(), r.pointMatches.end());
      // TR as pare eval counts it (the 3DMatch thresholds of eval::MetricsConfig).
      okRun.push_back(eval::evaluatePair(G, r.T_target_source, eval::MetricsConfig{}, nullptr, nullptr).transformOk);
    }
    int best = 0, bestCount = -1;
    std::vector<int> counts;
    for (std::size_t k = 0; k < poses.size(); ++k) {
      const Eigen::Isometry3f T = poses[k].cast<float>();
      int c = 0;
      for (const auto& m : pool) c += (T * m.source - m.target).norm() < R;
      counts.push_back(c);
      if (c > bestCount) { bestCount = c; best = static_cast<int>(k); }
    }
    // vote: poses agreeing (RE < 5 deg, TE < 0.2 m) with the most other runs' poses
    int bestVote = 0, bestVotes = -1;
    for (std::size_t k = 0; k < poses.size(); ++k) {
      int v = 0;
      for (std::size_t j = 0; j < poses.size(); ++j) { double re, te; errors(poses[k], poses[j], re, te); v += re < 5 && te < 0.2; }
      if (v > bestVotes || (v == bestVotes && counts[k] > counts[bestVote])) { bestVotes = v; bestVote = static_cast<int>(k); }
    }
    int any = 0;
    for (int o : okRun) any += o;
    okFirst += okRun[0];
    okCons += okRun[static_cast<std::size_t>(best)];
    okVote += okRun[static_cast<std::size_t>(bestVote)];
    okAny += any > 0;
    std::printf("%s -> %s: runs ok %d/%zu, first %d, consensus pick %d (%s), vote pick %s; pooled counts:",
                p.source.filename().c_str(), p.target.filename().c_str(), any, ds.size(), okRun[0], best,
                okRun[static_cast<std::size_t>(best)] ? "ok" : "FAIL", okRun[static_cast<std::size_t>(bestVote)] ? "ok" : "FAIL");
    for (std::size_t k = 0; k < counts.size(); ++k) std::printf(" %d%s/%d", counts[k], okRun[k] ? "+" : "-", own[k]);
    std::printf("\n");
    std::fflush(stdout);
  }
  std::printf("TOTAL %zu pairs: first placement %d, consensus %d, vote %d, any placement %d\n", pairs.size(), okFirst, okCons, okVote, okAny);
}
