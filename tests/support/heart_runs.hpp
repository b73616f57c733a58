// The example heart's whole cycle run once for all the e2e tests that read its outputs. CTest
// runs every test as its own process, so a fixture's SetUpTestSuite would run the cycle once
// per test (about a minute for labels and meshes): the outputs are kept under the build
// tree instead, keyed by the rvmedial executable's modification time (a rebuilt CLI starts
// afresh), and each process runs with --resume under a file lock (processes run in parallel),
// so that the first computes the phases and the others only rewrite the series files.
#pragma once
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "support/heart.hpp"
#include "support/run_cli.hpp"

namespace rvmedial::testing {

// The output folder of `rvmedial run` on examples/biv-me-patient1/<input> (every phase, with
// --frame-time 32), computed if needed. Fails the calling test if the run fails.
inline std::filesystem::path heart_run(const char* input) {
  namespace fs = std::filesystem;
  const auto stamp = fs::last_write_time(RVMEDIAL_CLI).time_since_epoch().count();
  const fs::path root = fs::path(RVMEDIAL_HEART_RUNS_DIR);
  const fs::path key = root / std::to_string(stamp);
  fs::create_directories(key);
  const int lock = ::open((root / "lock").c_str(), O_CREAT | O_RDWR, 0644);
  EXPECT_GE(lock, 0);
  ::flock(lock, LOCK_EX);
  for (const auto& e : fs::directory_iterator(root))  // runs of an earlier build
    if (e.is_directory() && e.path() != key) fs::remove_all(e.path());
  const fs::path out = key / input;
  const auto r = run_cli("run " + quote(heart_folder(input)) + " -o " + quote(out.string()) +
                         " --quiet --frame-time 32 --resume");
  ::flock(lock, LOCK_UN);
  ::close(lock);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return out;
}

}  // namespace rvmedial::testing
