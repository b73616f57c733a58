// The example heart's report.html in headless Chromium: no script error, a 3D view that is
// not blank and changes with the phase, every plot with its traces and points; and the PNG
// figures of the requested size, not blank. The page's load time is printed (a benchmark
// figure, not asserted: scripts/bench-report.sh measures it).
#include <gtest/gtest.h>

#include "io/json_io.hpp"
#include "report/report.hpp"
#include "support/heart_runs.hpp"
#include "support/report_page.hpp"
#include "support/temp_dir.hpp"

namespace rvmedial {
namespace {

namespace fs = std::filesystem;

TEST(HeartReport, OpensInChromiumWithEveryPlot) {
  const fs::path out = testing::heart_run("labels_0p39x0p39x5mm");
  const fs::path html = out / "report.html";
  ASSERT_TRUE(fs::exists(html));
  const double mb = static_cast<double>(fs::file_size(html)) / 1e6;
  EXPECT_LT(mb, 30.0);  // 25 phases
  const testing::TempDir tmp;
  const nlohmann::json t = testing::page_selftest(html, tmp / "profile");
  ASSERT_TRUE(t.is_object());
  std::printf("report.html: %.1f MB, ready %.0f ms after navigation (script from %.0f ms)\n", mb,
              t.value("ready_ms", -1.0), t.value("script_ms", -1.0));
  EXPECT_EQ(t["errors"], nlohmann::json::array());
  EXPECT_EQ(t["phases_shown"], 25);
  EXPECT_GT(t["variance_first"].get<double>(), 100.0);       // not a blank canvas
  EXPECT_GT(t["changed_fraction"].get<double>(), 0.01);      // the last phase looks different
  EXPECT_GT(t["recoloured_fraction"].get<double>(), 0.005);  // medial axis coloured by radius
  const nlohmann::json summary = io::read_json(out / "summary.json");
  const nlohmann::json tracking = io::read_json(out / "tracking.json");
  const nlohmann::json& plots = t["plots"];
  EXPECT_EQ(plots["plot-volume"]["points"], nlohmann::json({25, 2}));  // the curve, ED and ES
  std::vector<int> region_points, lifetime_points;
  for (const auto& p : tracking["pieces"]) {
    if (!p["region"].empty()) region_points.push_back(static_cast<int>(p["region"].size()));
    lifetime_points.push_back(static_cast<int>(p["phases"].size()));
  }
  EXPECT_EQ(plots["plot-regions"]["points"], nlohmann::json(region_points));
  if (!tracking["events"].empty()) lifetime_points.push_back(-1);  // the events' trace
  ASSERT_EQ(plots["plot-lifetimes"]["traces"].get<std::size_t>(), lifetime_points.size());
  for (std::size_t k = 0; k < lifetime_points.size(); ++k)
    if (lifetime_points[k] >= 0)
      EXPECT_EQ(plots["plot-lifetimes"]["points"][k], lifetime_points[k]);
  EXPECT_EQ(plots["plot-counts"]["points"], nlohmann::json(std::vector<int>(6, 25)));
}

TEST(HeartReport, FiguresOfTheRequestedSize) {
  const fs::path out = testing::heart_run("labels_0p39x0p39x5mm");
  const testing::TempDir tmp;
  FigureParams p;
  p.width = 480;
  p.height = 360;
  p.dpi = 192;  // twice the pixels
  const std::vector<fs::path> files = write_figures(out, tmp / "figures", p);
  ASSERT_EQ(files.size(), 5u);  // ED and ES from the front and the side, the volume curve
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.string());
    const testing::PngStats s = testing::png_stats(f);
    EXPECT_EQ(s.width, 960);
    EXPECT_EQ(s.height, 720);
    EXPECT_GT(s.variance, 50.0);  // not blank
  }
}

}  // namespace
}  // namespace rvmedial
