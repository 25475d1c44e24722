// A run killed with SIGKILL mid-write leaves a file whose flushed frames all read back.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "granfd/formats/h5md_writer.hpp"
#include "granfd/formats/trajectory.hpp"
#include "synthetic.hpp"

namespace granfd {

namespace {

// The child writes frames forever; frame t holds x = t + 1e-3 i in every component, so any frame
// read back can be checked against its step.
[[noreturn]] void write_forever(const std::filesystem::path& path, int ready_fd) {
  H5mdWriterConfig c;
  c.n_particles = 500;
  c.dimension = 2;
  c.box_edges = {1e9, 1e9};
  c.species_names = {"A"};
  c.species.assign(c.n_particles, 0);
  c.mass.assign(c.n_particles, 1.0);
  c.block_frames = 8;
  c.fields = Field::position | Field::image | Field::velocity;
  H5mdWriter writer(path, c);
  std::vector<double> x(c.n_particles * 2);
  std::vector<std::int32_t> n(c.n_particles * 2, 0);
  bool told = false;
  for (std::int64_t t = 0;; ++t) {
    for (std::size_t k = 0; k < x.size(); ++k) x[k] = static_cast<double>(t) + 1e-3 * static_cast<double>(k / 2);
    writer.append_frame(t, 0.25 * static_cast<double>(t), x, n, x);
    if (!told && t == 40) {
      const char byte = 1;
      (void)!write(ready_fd, &byte, 1);
      told = true;
    }
  }
}

}  // namespace

TEST(H5mdWriter, KilledRunLeavesFlushedFramesReadable) {
  for (int trial = 0; trial < 4; ++trial) {
    const auto path = test::temp_path("killed" + std::to_string(trial) + ".h5");
    int fds[2];
    ASSERT_EQ(pipe(fds), 0);
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      close(fds[0]);
      write_forever(path, fds[1]);
    }
    close(fds[1]);
    char byte = 0;
    ASSERT_EQ(read(fds[0], &byte, 1), 1);
    close(fds[0]);
    // Kill at a different moment of the write cycle in each trial.
    std::this_thread::sleep_for(std::chrono::milliseconds(3 + 17 * trial));
    kill(child, SIGKILL);
    int status = 0;
    waitpid(child, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status));

    auto reader = open_trajectory(path);
    const auto& info = reader->info();
    ASSERT_GE(info.n_frames, 40U) << "trial " << trial;
    EXPECT_EQ(info.n_frames % 8, 0U) << "whole blocks only";
    const auto block = reader->read(0, info.n_frames, Field::position | Field::velocity);
    for (std::size_t t = 0; t < info.n_frames; ++t) {
      ASSERT_EQ(block.step[t], static_cast<std::int64_t>(t));
      ASSERT_DOUBLE_EQ(block.position[t * 1000 + 999], static_cast<double>(t) + 1e-3 * 499);
      ASSERT_DOUBLE_EQ(block.velocity[t * 1000], static_cast<double>(t));
    }
  }
}

}  // namespace granfd
