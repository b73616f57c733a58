// Atomic writes: a failing writer leaves neither the target nor a temporary file.
#include <gtest/gtest.h>

#include <fstream>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/json_io.hpp"
#include "support/temp_dir.hpp"

namespace rvmedial {
namespace {

TEST(AtomicFile, FailureLeavesNothing) {
  testing::TempDir dir;
  const auto target = dir / "out.json";
  EXPECT_THROW(io::write_atomically(target,
                                    [](const std::filesystem::path& tmp) {
                                      std::ofstream(tmp) << "{ half";
                                      throw OutputError("simulated failure");
                                    }),
               OutputError);
  EXPECT_FALSE(std::filesystem::exists(target));
  EXPECT_EQ(testing::file_count(dir.path()), 0u);
}

TEST(AtomicFile, SuccessReplacesTheTarget) {
  testing::TempDir dir;
  const auto target = dir / "sub" / "out.json";
  io::write_json({{"a", 1}}, target);
  io::write_json({{"a", 2}}, target);
  std::ifstream in(target);
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["a"], 2);
  EXPECT_EQ(testing::file_count(dir.path()), 1u);
}

}  // namespace
}  // namespace rvmedial
