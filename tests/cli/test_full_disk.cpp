// On a full disk every command exits 3 and leaves no file under a final name that is not
// complete: each file it left reads back whole, and no temporary file stays. A small tmpfs
// is mounted for it, so the test needs root; it is skipped, with a message, otherwise.
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <unistd.h>

#include <fstream>

#include "io/image_io.hpp"
#include "io/json_io.hpp"
#include "io/vtp_edit.hpp"
#include "support/hostile_files.hpp"
#include "support/run_cli.hpp"
#include "support/temp_dir.hpp"

namespace rvmedial {
namespace {

namespace fs = std::filesystem;
using testing::quote;
using testing::run_cli;

// A tmpfs of `kib` KiB at `dir`, unmounted when it goes.
class SmallDisk {
 public:
  SmallDisk(const fs::path& dir, int kib) : dir_(dir) {
    fs::create_directories(dir);
    const std::string opts = "size=" + std::to_string(kib) + "k";
    mounted_ = ::mount("tmpfs", dir.c_str(), "tmpfs", 0, opts.c_str()) == 0;
  }
  ~SmallDisk() {
    if (mounted_) ::umount(dir_.c_str());
  }
  bool mounted() const { return mounted_; }

 private:
  fs::path dir_;
  bool mounted_ = false;
};

// Every file under `dir` reads back whole; none is a leftover temporary.
void expect_only_complete_files(const fs::path& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name == "fill") continue;
    EXPECT_EQ(name.rfind(".tmp-", 0), std::string::npos) << "left behind: " << e.path();
    if (!e.is_regular_file()) continue;
    const std::string ext = e.path().extension().string();
    SCOPED_TRACE(e.path().string());
    if (ext == ".vtp")
      EXPECT_NO_THROW(io::read_vtp(e.path()));
    else if (ext == ".json")
      EXPECT_NO_THROW(io::read_json(e.path()));
    else if (ext == ".gz" || ext == ".nii" || ext == ".mha" || ext == ".mhd" || ext == ".nrrd")
      EXPECT_NO_THROW(io::read_label_phases(e.path()));
    else
      EXPECT_GT(fs::file_size(e.path()), 0u);
  }
}

TEST(FullDisk, EveryCommandExits3AndLeavesOnlyCompleteFiles) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to mount a small tmpfs";
  testing::TempDir dir;
  const fs::path input = dir / "in.nii";
  std::ofstream(input, std::ios::binary) << testing::nifti_ball(40, 1.0f);
  const fs::path disk = dir / "disk";
  SmallDisk small(disk, 256);
  if (!small.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (no privilege in a container?)";
  const std::vector<std::string> commands = {
      "surface " + quote(input.string()) + " -o " + quote((disk / "out/s.vtp").string()),
      "phantom --size 20,15,10 --spacing 0.5,0.5,0.5 -o " + quote((disk / "p.nii.gz").string()),
      "phantom --size 20,15,10 --spacing 0.5,0.5,0.5 -o " + quote((disk / "p.nii").string()),
      "phantom --size 20,15,10 --spacing 0.5,0.5,0.5 -o " + quote((disk / "p.mha").string()),
      "phantom --size 20,15,10 --spacing 0.5,0.5,0.5 -o " + quote((disk / "p.mhd").string()),
      "phantom --size 20,15,10 --spacing 0.5,0.5,0.5 -o " + quote((disk / "p.nrrd").string()),
      "run " + quote(input.string()) + " -o " + quote((disk / "run").string()) + " --quiet",
  };
  // The disk filled to several levels, so that each command runs out of space at different
  // points (its first file, or later ones).
  int failures = 0;
  for (int left_kib : {4, 12, 40, 100}) {
    for (const std::string& cmd : commands) {
      SCOPED_TRACE(cmd + " with " + std::to_string(left_kib) + " KiB free");
      for (const auto& e : fs::directory_iterator(disk)) fs::remove_all(e.path());
      {
        std::ofstream fill(disk / "fill", std::ios::binary);
        fill << std::string(static_cast<std::size_t>(256 - left_kib) * 1024, 'x');
      }
      const auto r = run_cli(cmd);
      EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 3) << r.output;
      if (r.exit_code == 3) {
        ++failures;
        EXPECT_NE(r.output.find("rvmedial: error: "), std::string::npos) << r.output;
      }
      expect_only_complete_files(disk);
    }
  }
  EXPECT_GT(failures, 10) << "the disk was not full enough to test anything";
}

}  // namespace
}  // namespace rvmedial
