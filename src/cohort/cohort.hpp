// Cohorts: the subjects of a study (a cohort file), one subject's run as a workflow job runs
// it, and the subjects' outputs gathered into the cohort's tables and page. The workflow
// itself (scheduling, resuming, clusters) is Snakemake's: workflow/Snakefile calls these
// through `rvmedial cohort-list`, `cohort-subject` and `cohort-gather`. See docs/cohort.md.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "pipeline/run.hpp"

namespace rvmedial::cohort {

struct Subject {
  std::string name;       // unique; its outputs go to OUT/subjects/NAME
  std::string group;      // empty when the cohort does not say
  std::string path;       // a folder, a file or a glob pattern (absolute), as `rvmedial run` takes
  std::string landmarks;  // a landmarks file (absolute), empty for none
  double frame_time_ms = 0;  // 0: not given
};

// A cohort: a folder with one sub-folder per subject (its name the subject's, no group), or a
// CSV file with the header `subject,group,path` and optional columns `landmarks` and
// `frame_time_ms`, paths relative to the CSV's folder. Subject names must be unique and
// usable as folder names. Throws InputError naming the file (and line) and what to do.
std::vector<Subject> read_cohort(const std::filesystem::path& cohort);

// The subjects as a CSV table (subject,group,path,landmarks,frame_time_ms) for the workflow.
std::string cohort_csv(const std::vector<Subject>& subjects);

// OUT/subjects/NAME: a subject's run outputs and its status.json.
std::filesystem::path subject_dir(const std::filesystem::path& out, const std::string& name);

struct SubjectStatus {
  bool ok = false;
  std::string error;  // why not ok: the run's error, or the first failed phase's
  int phases = 0, failed_phases = 0;
  double seconds = 0;
};

// Runs `subject` as `rvmedial run` would (options from `base`, with the subject's path,
// landmarks and frame time) into subject_dir(out, name), and writes its status.json whatever
// happens: a subject that fails is a row of the cohort table with its reason, not a failed
// job. Throws only when status.json itself cannot be written (OutputError).
SubjectStatus run_subject(const Subject& subject, const std::filesystem::path& out,
                          const pipeline::RunRequest& base);

struct CohortFigures {
  int subjects = 0, ok = 0, failed = 0;
};

// Reads each subject's status.json, summary.json, pieces.csv and regions.csv and writes
// OUT/cohort.csv (a row per subject), OUT/cohort_regions.csv (subject x region x phase) and
// OUT/cohort.html (the distributions per group, a point per subject linked to its
// report.html), each atomically. A subject without status.json is listed as not run.
CohortFigures write_cohort(const std::vector<Subject>& subjects, const std::filesystem::path& out);

// The cohort page's embedded script (web/src/cohort.js, bundled by esbuild).
std::string cohort_script();

}  // namespace rvmedial::cohort
