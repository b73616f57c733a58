// Inputs: natural order, folders and glob patterns.
#include <gtest/gtest.h>

#include <fstream>

#include "core/error.hpp"
#include "io/inputs.hpp"
#include "support/temp_dir.hpp"

namespace rvmedial {
namespace {

TEST(Inputs, NaturalOrder) {
  EXPECT_TRUE(io::natural_less("phase_2.nii", "phase_10.nii"));
  EXPECT_FALSE(io::natural_less("phase_10.nii", "phase_2.nii"));
  EXPECT_TRUE(io::natural_less("phase_002", "phase_010"));
  EXPECT_TRUE(io::natural_less("a", "b"));
  EXPECT_TRUE(io::natural_less("p1", "p1a"));
  EXPECT_FALSE(io::natural_less("x", "x"));
}

TEST(Inputs, FolderAndGlobInNaturalOrder) {
  testing::TempDir dir;
  for (const char* name :
       {"phase_10.nii.gz", "phase_2.nii.gz", "phase_1.nii.gz", "notes.txt", ".hidden.nii"})
    std::ofstream(dir / name) << "x";
  const auto files = io::expand_inputs({dir.path().string()});
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(files[0].filename(), "phase_1.nii.gz");
  EXPECT_EQ(files[1].filename(), "phase_2.nii.gz");
  EXPECT_EQ(files[2].filename(), "phase_10.nii.gz");
  const auto globbed = io::expand_inputs({(dir.path() / "phase_*.nii.gz").string()});
  ASSERT_EQ(globbed.size(), 3u);
  EXPECT_EQ(globbed[2].filename(), "phase_10.nii.gz");
  // Explicit files keep the order given.
  const auto explicit_order =
      io::expand_inputs({(dir / "phase_10.nii.gz").string(), (dir / "phase_1.nii.gz").string()});
  EXPECT_EQ(explicit_order[0].filename(), "phase_10.nii.gz");
}

TEST(Inputs, NothingFoundIsAnError) {
  testing::TempDir dir;
  EXPECT_THROW(io::expand_inputs({(dir / "missing.nii").string()}), InputError);
  EXPECT_THROW(io::expand_inputs({(dir / "*.nii").string()}), InputError);
  EXPECT_THROW(io::expand_inputs({dir.path().string()}), InputError);  // empty folder
}

}  // namespace
}  // namespace rvmedial
