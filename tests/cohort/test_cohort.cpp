// The cohort file's parser, one subject's run with its status, and the gathered tables.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "cohort/cohort.hpp"
#include "core/error.hpp"
#include "io/image_io.hpp"
#include "io/json_io.hpp"
#include "io/series.hpp"
#include "phantom/phantom.hpp"

namespace fs = std::filesystem;
using namespace rvmedial;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("rvmedial_cohort_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

std::string error_of(const fs::path& cohort) {
  try {
    cohort::read_cohort(cohort);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(CohortFile, CsvWithQuotesRelativePathsAndOptionalColumns) {
  const fs::path d = fresh_dir("csv");
  write(d / "c.csv",
        "\xEF\xBB\xBFSubject, group ,path,frame_time_ms,landmarks\r\n"
        "p01,patients,\"data/p 01,a\",32,lm/p01.mrk.json\r\n"
        "\r\n"
        "c01,controls,/abs/c01/*.nii.gz,,\r\n");
  const auto s = cohort::read_cohort(d / "c.csv");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].name, "p01");
  EXPECT_EQ(s[0].group, "patients");
  EXPECT_EQ(s[0].path, (d / "data" / "p 01,a").string());
  EXPECT_EQ(s[0].landmarks, (d / "lm" / "p01.mrk.json").string());
  EXPECT_DOUBLE_EQ(s[0].frame_time_ms, 32);
  EXPECT_EQ(s[1].path, "/abs/c01/*.nii.gz");
  EXPECT_EQ(s[1].frame_time_ms, 0);
  EXPECT_TRUE(s[1].landmarks.empty());
  // The listing the workflow reads back: the same fields, quoted where needed.
  const std::string listing = cohort::cohort_csv(s);
  EXPECT_NE(listing.find("\"" + (d / "data" / "p 01,a").string() + "\""), std::string::npos);
  write(d / "back.csv", listing);
  const auto again = cohort::read_cohort(d / "back.csv");
  ASSERT_EQ(again.size(), 2u);
  EXPECT_EQ(again[0].path, s[0].path);
  EXPECT_DOUBLE_EQ(again[0].frame_time_ms, 32);
}

TEST(CohortFile, FolderOfSubjectFoldersInNameOrder) {
  const fs::path d = fresh_dir("folder");
  for (const char* n : {"s2", "s10", ".hidden", "s1"}) fs::create_directories(d / n);
  write(d / "notes.txt", "not a subject");
  const auto s = cohort::read_cohort(d);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].name, "s1");
  EXPECT_EQ(s[1].name, "s10");
  EXPECT_EQ(s[2].name, "s2");
  EXPECT_TRUE(s[0].group.empty());
  EXPECT_EQ(s[2].path, (d / "s2").string());
}

TEST(CohortFile, BadCohortsNameTheFileAndTheProblem) {
  const fs::path d = fresh_dir("bad");
  const fs::path c = d / "c.csv";
  EXPECT_NE(error_of(d / "missing.csv").find("no such file or folder"), std::string::npos);
  fs::create_directories(d / "empty");
  EXPECT_NE(error_of(d / "empty").find("holds no sub-folders"), std::string::npos);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "is empty"},
      {"subject,path\na,x\n", "no column \"group\""},
      {"subject,group,path\n", "lists no subjects"},
      {"subject,group,path\na,g,x\na,g,y\n", "row 3: subject \"a\" is listed twice"},
      {"subject,group,path\n../up,g,x\n", "cannot name a folder"},
      {"subject,group,path\na,g\n", "row 2 has 2 fields, the header 3"},
      {"subject,group,path\na,g,\n", "has no path"},
      {"subject,group,path,frame_time_ms\na,g,x,-3\n", "not a positive number"},
      {"subject,group,path,frame_time_ms\na,g,x,12ms\n", "not a positive number"},
      {"subject,group,path\na,\"g,x\n", "line 2: a quoted field is not closed"},
      {"subject,subject,group,path\n", "names the column \"subject\" twice"},
  };
  for (const auto& [text, expected] : cases) {
    write(c, text);
    const std::string e = error_of(c);
    EXPECT_NE(e.find(c.string()), std::string::npos) << text;
    EXPECT_NE(e.find(expected), std::string::npos) << text << " -> " << e;
  }
}

TEST(CohortSubject, AFailedSubjectIsARowWithItsReasonAndTheOthersHaveFigures) {
  const fs::path d = fresh_dir("subjects");
  // Two phases of an ellipsoid whose axes shrink by 10 %: ED 0, ES 1, EF 1 - 0.9^3.
  for (int p = 0; p < 2; ++p) {
    const double s = p == 0 ? 1.0 : 0.9;
    PhantomParams params;
    params.semi_axes = Eigen::Vector3d(12, 9, 7) * s;
    fs::create_directories(d / "good");
    io::write_label_image(make_phantom(params),
                          d / "good" / ("phase_" + std::to_string(p) + ".nii.gz"));
  }
  write(d / "c.csv", "subject,group,path\nok1,A,good\nnone,B,nowhere/*.nii.gz\n");
  const auto subjects = cohort::read_cohort(d / "c.csv");
  const fs::path out = d / "out";
  pipeline::RunRequest request;
  request.report = false;
  const cohort::SubjectStatus good = cohort::run_subject(subjects[0], out, request);
  EXPECT_TRUE(good.ok) << good.error;
  EXPECT_EQ(good.phases, 2);
  const cohort::SubjectStatus bad = cohort::run_subject(subjects[1], out, request);
  EXPECT_FALSE(bad.ok);
  EXPECT_NE(bad.error.find("nowhere"), std::string::npos) << bad.error;
  const auto status = io::read_json(cohort::subject_dir(out, "none") / "status.json");
  EXPECT_FALSE(status["ok"].get<bool>());
  EXPECT_EQ(status["error"].get<std::string>(), bad.error);

  const cohort::CohortFigures f = cohort::write_cohort(subjects, out);
  EXPECT_EQ(f.subjects, 2);
  EXPECT_EQ(f.ok, 1);
  EXPECT_EQ(f.failed, 1);
  const auto rows = io::read_csv(out / "cohort.csv");
  ASSERT_EQ(rows.size(), 3u);
  const auto& h = rows[0];
  auto at = [&](int r, const std::string& col) {
    const auto it = std::find(h.begin(), h.end(), col);
    EXPECT_NE(it, h.end()) << col;
    return rows[static_cast<std::size_t>(r)][static_cast<std::size_t>(it - h.begin())];
  };
  EXPECT_EQ(at(1, "subject"), "ok1");
  EXPECT_EQ(at(1, "ok"), "1");
  EXPECT_EQ(at(1, "ed_phase"), "0");
  EXPECT_EQ(at(1, "es_phase"), "1");
  EXPECT_NEAR(std::stod(at(1, "ef")), 1 - 0.9 * 0.9 * 0.9, 0.01);
  EXPECT_GT(std::stod(at(1, "mean_radius_ed_mm")), std::stod(at(1, "mean_radius_es_mm")));
  EXPECT_EQ(at(2, "ok"), "0");
  EXPECT_EQ(at(2, "error"), bad.error);
  EXPECT_EQ(at(2, "edv_ml"), "");
  // The regions table: the good subject's regions.csv rows, behind subject and group.
  const auto regions = io::read_csv(out / "cohort_regions.csv");
  ASSERT_GE(regions.size(), 3u);
  EXPECT_EQ(regions[0][0], "subject");
  EXPECT_EQ(regions[1][0], "ok1");
  EXPECT_EQ(regions[1][1], "A");
  EXPECT_TRUE(fs::exists(out / "cohort.html"));
}
