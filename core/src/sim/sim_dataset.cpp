// Writing ScanSim scenes as fragment PLYs plus a pairs file.
#include <pare/error.hpp>
#include <pare/io/cloud_io.hpp>
#include <pare/io/pairs_file.hpp>
#include <pare/sim/scan_sim.hpp>

#include <cstdio>
#include <system_error>

namespace pare::sim {

std::string sceneName(int index) {
  char name[32];
  std::snprintf(name, sizeof(name), "scene_%04d", index);
  return name;
}

std::vector<io::PairEntry> writeSimSceneFiles(const std::filesystem::path& dir, int index,
                                              const SimScene& scene) {
  const std::filesystem::path folder = dir / sceneName(index);
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) throw IoError(folder, "cannot create folder: " + ec.message());
  std::vector<std::filesystem::path> files;
  for (std::size_t f = 0; f < scene.fragments.size(); ++f) {
    char name[48];
    std::snprintf(name, sizeof(name), "fragment_%03zu.ply", f);
    files.push_back(std::filesystem::absolute(folder / name));
    io::writePly(files.back(), scene.fragments[f].cloud);
  }
  std::vector<io::PairEntry> entries;
  for (const SimPair& p : scene.pairs) {
    io::PairEntry e;
    e.source = files.at(static_cast<std::size_t>(p.source));
    e.target = files.at(static_cast<std::size_t>(p.target));
    e.labels = {"sim"};
    e.overlap = p.overlap;
    e.T_target_source = p.T_target_source;
    entries.push_back(e);
  }
  return entries;
}

void writeSimDataset(const std::filesystem::path& dir, const std::vector<SimScene>& scenes,
                     int firstIndex) {
  std::vector<io::PairEntry> all;
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    const auto entries = writeSimSceneFiles(dir, firstIndex + static_cast<int>(i), scenes[i]);
    all.insert(all.end(), entries.begin(), entries.end());
  }
  io::writePairsFile(dir / "pairs.txt", all);
}

}  // namespace pare::sim
