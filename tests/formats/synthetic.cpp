#include "synthetic.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "granfd/formats/unwrap.hpp"

namespace granfd::test {

std::filesystem::path temp_path(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  auto dir = std::filesystem::temp_directory_path() / "granfd-tests";
  std::filesystem::create_directories(dir);
  // A stale file from an earlier run of the suite is removed: outputs are never overwritten
  // silently, so every test starts from a clean slate.
  // Parameterised tests are named "Suite/Test/param": no folders in the file name.
  std::string stem = std::string(info ? info->test_suite_name() : "x") + "." + (info ? info->name() : "y") + ".";
  for (char& c : stem)
    if (c == '/') c = '_';
  auto path = dir / (stem + name);
  std::error_code ec;
  std::filesystem::remove_all(path, ec);
  return path;
}

double Synthetic::velocity(std::size_t i, int a) const {
  return a == 0 ? 0.1 * static_cast<double>(i) + 0.3 : -0.05 * static_cast<double>(i);
}

double Synthetic::unwrapped(std::size_t t, std::size_t i, int a) const {
  const double start = 1.0 + 1.3 * static_cast<double>(i) + 0.7 * a;
  return start + velocity(i, a) * dt * static_cast<double>(t) * 10.0;
}

H5mdWriterConfig Synthetic::config() const {
  H5mdWriterConfig c;
  c.n_particles = n_particles;
  c.dimension = dimension;
  c.box_edges.assign(static_cast<std::size_t>(dimension), box);
  c.species_names = {"A", "B"};
  for (std::size_t i = 0; i < n_particles; ++i) {
    c.species.push_back(i % 3 == 0 ? 1 : 0);
    c.mass.push_back(i % 3 == 0 ? 3.0 : 1.0);
  }
  c.scene_text = "# synthetic\n";
  c.seed = 42;
  c.method = "synthetic";
  return c;
}

void Synthetic::write(const std::filesystem::path& path, std::size_t block_frames) const {
  auto c = config();
  c.block_frames = block_frames;
  H5mdWriter writer(path, c);
  const std::size_t stride = n_particles * static_cast<std::size_t>(dimension);
  std::vector<double> x(stride), v(stride);
  std::vector<std::int32_t> n(stride);
  for (std::size_t t = 0; t < n_frames; ++t) {
    for (std::size_t i = 0; i < n_particles; ++i)
      for (int a = 0; a < dimension; ++a) {
        const std::size_t k = i * static_cast<std::size_t>(dimension) + static_cast<std::size_t>(a);
        const double u = unwrapped(t, i, a);
        const Folded folded = fold_into_box(u, box);
        n[k] = folded.image;
        x[k] = folded.x;
        v[k] = velocity(i, a);
      }
    writer.append_frame(static_cast<std::int64_t>(10 * t), dt * static_cast<double>(t), x, n, v);
  }
  writer.close();
}

}  // namespace granfd::test
