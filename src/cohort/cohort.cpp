// Cohort files, one subject's run and its status (cohort.hpp). The tables and the page are in
// gather.cpp.
#include "cohort/cohort.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <new>
#include <set>

#include "core/error.hpp"
#include "core/stopwatch.hpp"
#include "io/json_io.hpp"
#include "io/series.hpp"

namespace rvmedial::cohort {

namespace fs = std::filesystem;

namespace {

std::string trimmed(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  std::size_t i = 0;
  while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
  return s.substr(i);
}

// A subject's name becomes a folder name (and a column of tables): letters, digits, '.', '-'
// and '_', not starting with a dot.
bool usable_name(const std::string& name) {
  if (name.empty() || name[0] == '.') return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_';
  });
}

std::vector<Subject> read_folder(const fs::path& folder) {
  std::vector<Subject> subjects;
  for (const auto& e : fs::directory_iterator(folder)) {
    const std::string name = e.path().filename().string();
    if (!e.is_directory() || name.empty() || name[0] == '.') continue;
    if (!usable_name(name))
      throw InputError(folder.string() + ": sub-folder \"" + name +
                       "\" cannot name a subject (use letters, digits, '.', '-' and '_'), or "
                       "list the subjects in a CSV file with the header subject,group,path");
    Subject s;
    s.name = name;
    s.path = fs::absolute(e.path()).lexically_normal().string();
    subjects.push_back(std::move(s));
  }
  std::sort(subjects.begin(), subjects.end(),
            [](const Subject& a, const Subject& b) { return a.name < b.name; });
  if (subjects.empty())
    throw InputError(folder.string() +
                     ": holds no sub-folders; a cohort folder has one sub-folder per subject "
                     "(its phase files or one 4D file), or give a CSV file with the header "
                     "subject,group,path");
  return subjects;
}

std::vector<Subject> read_table(const fs::path& file) {
  const auto rows = io::read_csv(file);
  const std::string expected =
      "the header must name the columns subject,group,path (and optionally landmarks, "
      "frame_time_ms)";
  if (rows.empty()) throw InputError(file.string() + ": is empty; " + expected);
  std::map<std::string, std::size_t> column;
  for (std::size_t i = 0; i < rows[0].size(); ++i) {
    std::string name = trimmed(rows[0][i]);
    std::transform(name.begin(), name.end(), name.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (!column.emplace(name, i).second)
      throw InputError(file.string() + ": the header names the column \"" + name + "\" twice");
  }
  for (const char* required : {"subject", "group", "path"})
    if (!column.count(required))
      throw InputError(file.string() + ": no column \"" + required + "\"; " + expected);
  const fs::path base = fs::absolute(file).parent_path();
  auto relative_to_csv = [&](const std::string& p) {
    const fs::path path(p);
    return (path.is_absolute() ? path : base / path).lexically_normal().string();
  };
  std::vector<Subject> subjects;
  std::set<std::string> names;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const std::string where = file.string() + ": row " + std::to_string(r + 1);
    if (rows[r].size() != rows[0].size())
      throw InputError(where + " has " + std::to_string(rows[r].size()) + " fields, the header " +
                       std::to_string(rows[0].size()));
    auto field = [&](const char* name) {
      const auto it = column.find(name);
      return it == column.end() ? std::string() : trimmed(rows[r][it->second]);
    };
    Subject s;
    s.name = field("subject");
    s.group = field("group");
    if (!usable_name(s.name))
      throw InputError(where + ": subject \"" + s.name +
                       "\" cannot name a folder (use letters, digits, '.', '-' and '_')");
    if (!names.insert(s.name).second)
      throw InputError(where + ": subject \"" + s.name + "\" is listed twice");
    const std::string path = field("path");
    if (path.empty()) throw InputError(where + ": subject \"" + s.name + "\" has no path");
    s.path = relative_to_csv(path);
    if (const std::string l = field("landmarks"); !l.empty()) s.landmarks = relative_to_csv(l);
    if (const std::string t = field("frame_time_ms"); !t.empty()) {
      std::size_t used = 0;
      try {
        s.frame_time_ms = std::stod(t, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != t.size() || !std::isfinite(s.frame_time_ms) || s.frame_time_ms <= 0)
        throw InputError(where + ": frame_time_ms \"" + t +
                         "\" is not a positive number of milliseconds (leave it empty if unknown)");
    }
    subjects.push_back(std::move(s));
  }
  if (subjects.empty()) throw InputError(file.string() + ": lists no subjects");
  return subjects;
}

}  // namespace

std::vector<Subject> read_cohort(const fs::path& cohort) {
  if (fs::is_directory(cohort)) return read_folder(cohort);
  if (!fs::exists(cohort))
    throw InputError(cohort.string() +
                     ": no such file or folder (give a cohort folder with one sub-folder per "
                     "subject, or a CSV file with the header subject,group,path)");
  return read_table(cohort);
}

std::string cohort_csv(const std::vector<Subject>& subjects) {
  std::vector<std::vector<std::string>> rows;
  for (const Subject& s : subjects) {
    char t[32] = "";
    if (s.frame_time_ms > 0) std::snprintf(t, sizeof t, "%.17g", s.frame_time_ms);
    rows.push_back({s.name, s.group, s.path, s.landmarks, t});
  }
  return io::csv_text({"subject", "group", "path", "landmarks", "frame_time_ms"}, rows);
}

fs::path subject_dir(const fs::path& out, const std::string& name) {
  return out / "subjects" / name;
}

SubjectStatus run_subject(const Subject& subject, const fs::path& out,
                          const pipeline::RunRequest& base) {
  pipeline::RunRequest request = base;
  request.inputs = {subject.path};
  request.outdir = subject_dir(out, subject.name);
  if (!subject.landmarks.empty()) request.regions.landmarks_file = subject.landmarks;
  if (subject.frame_time_ms > 0) request.regions.frame_time_ms = subject.frame_time_ms;
  SubjectStatus status;
  Stopwatch clock;
  // Whatever goes wrong is this subject's reason; only its status file must be written.
  try {
    const pipeline::RunOutcome o = pipeline::run(request);
    status.phases = static_cast<int>(o.phases.size());
    status.failed_phases = o.failed;
    for (const pipeline::PhaseResult& p : o.phases)
      if (!p.error.empty()) {
        status.error = p.error;
        break;
      }
    if (o.failed > 0 && o.failed < status.phases)
      status.error = std::to_string(o.failed) + " of " + std::to_string(status.phases) +
                     " phases failed; the first: " + status.error;
    status.ok = o.failed == 0 && status.phases > 0;
  } catch (const std::bad_alloc&) {
    status.error = "out of memory (give the job more memory, or fewer threads)";
  } catch (const std::exception& e) {
    status.error = e.what();
  }
  status.seconds = clock.seconds();
  nlohmann::json j = {{"subject", subject.name},   {"group", subject.group},
                      {"ok", status.ok},           {"error", status.error},
                      {"phases", status.phases},   {"failed_phases", status.failed_phases},
                      {"seconds", status.seconds}, {"version", RVMEDIAL_VERSION}};
  io::write_json(j, request.outdir / "status.json");
  return status;
}

}  // namespace rvmedial::cohort
