#include "observables.hpp"

#include <hdf5.h>

#include <optional>
#include <vector>

namespace granfd::test {

namespace {
// Per output interval: weight · (Σ of the chosen columns' increments) / Δt, and its blocking mean.
Estimate rate_of(const std::filesystem::path& file, std::optional<std::size_t> pair, double weight) {
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  hid_t ds = H5Dopen2(f, "/observables/collisions/value", H5P_DEFAULT);
  hid_t tds = H5Dopen2(f, "/observables/collisions/time", H5P_DEFAULT);
  hid_t space = H5Dget_space(ds);
  hsize_t dims[2] = {0, 1};
  H5Sget_simple_extent_dims(space, dims, nullptr);
  std::vector<double> counts(dims[0] * dims[1]), time(dims[0]);
  H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, counts.data());
  H5Dread(tds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, time.data());
  H5Sclose(space), H5Dclose(ds), H5Dclose(tds), H5Fclose(f);
  std::vector<double> rate;
  for (std::size_t k = 1; k < dims[0]; ++k) {
    double c = 0;
    for (std::size_t p = 0; p < dims[1]; ++p)
      if (!pair || *pair == p) c += counts[k * dims[1] + p] - counts[(k - 1) * dims[1] + p];
    rate.push_back(weight * c / (time[k] - time[k - 1]));
  }
  return time_average(rate).mean;
}
}  // namespace

Estimate collision_frequency(const std::filesystem::path& file, std::size_t n_particles) {
  return rate_of(file, std::nullopt, 2.0 / static_cast<double>(n_particles));
}

Estimate pair_collision_frequency(const std::filesystem::path& file, std::size_t pair, std::size_t n_particles) {
  return rate_of(file, pair, 1.0 / static_cast<double>(n_particles));
}

}  // namespace granfd::test
