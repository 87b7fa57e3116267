// bench_body_file: cost of loading a scene whose bodies come from a CSV body file
// (`particles.file`, io/SceneConfig.cpp), a printed table, never a timed assertion. The bodies
// are disks r = 0.04 cm, rho_s = 1.1 on a square lattice of spacing 0.1 cm (the many-body scenes
// of issue 14), in a dry scene sized to hold them; the time is that of `dlmfd check` before it
// prints: the file read row by row as inline bodies are, then the scene rules (walls, overlaps).
//
// usage: bench_body_file [n_bodies...]   (default 1000 10000 100000; best of 3 loads each)
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "io/SceneConfig.hpp"

namespace {

namespace fs = std::filesystem;

/// Writes `n` lattice disks to dir/bodies.csv and a dry scene around them to dir/scene.json.
std::string write_scene(const fs::path& dir, int n) {
  const double spacing = 0.1;
  const int per_row = static_cast<int>(std::ceil(std::sqrt(n)));
  const double side = spacing * (per_row + 1);
  std::ofstream csv(dir / "bodies.csv");
  csv << "id,shape,x,y,theta,radius,density\n";
  char line[128];
  for (int k = 0; k < n; ++k) {
    std::snprintf(line, sizeof line, "%d,disk,%.6f,%.6f,0,0.04,1.1\n", k,
                  spacing * (1 + k % per_row), spacing * (1 + k / per_row));
    csv << line;
  }
  std::ofstream(dir / "scene.json")
      << "{\"name\": \"bench\", \"domain\": {\"lx\": " << side << ", \"ly\": " << side
      << "}, \"time\": {\"end\": 1, \"dt\": 1e-4}, \"particles\": {\"file\": \"bodies.csv\"}}\n";
  return (dir / "scene.json").string();
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes;
  for (int i = 1; i < argc; ++i) sizes.push_back(std::atoi(argv[i]));
  if (sizes.empty()) sizes = {1000, 10000, 100000};
  const fs::path dir =
      fs::temp_directory_path() / ("dlmfd_bench_body_file_" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::printf("%10s %12s %16s\n", "bodies", "seconds", "bodies/s");
  for (int n : sizes) {
    const std::string scene = write_scene(dir, n);
    double best = 1e300;
    for (int round = 0; round < 3; ++round) {
      const auto t0 = std::chrono::steady_clock::now();
      const auto c = dlm::io::load_scene(scene);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (c.scene.particles->bodies.size() != static_cast<std::size_t>(n)) return 1;
      best = std::min(best, s);
    }
    std::printf("%10d %12.4f %16.0f\n", n, best, n / best);
  }
  fs::remove_all(dir);
  return 0;
}
