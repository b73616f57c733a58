// rvmedial cohort COHORT -o OUT: runs workflow/Snakefile with Snakemake (which schedules the
// subjects locally or on a cluster, and resumes); and the workflow's own steps, each a thin
// front end over src/cohort: cohort-list (the subjects), cohort-subject (one subject's run and
// status) and cohort-gather (the cohort's tables and page).
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>

#include "cli/common.hpp"
#include "cli/messages.hpp"
#include "cohort/cohort.hpp"
#include "core/error.hpp"
#include "core/find_executable.hpp"
#include "io/json_io.hpp"
#include "pipeline/options.hpp"

namespace rvmedial::cli {

namespace fs = std::filesystem;

namespace {

constexpr const char* kSteps = "Workflow steps (run by workflow/Snakefile)";

// This executable, for the workflow's jobs to call.
std::string self_path() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("rvmedial") : self.string();
}

// The workflow: --snakefile, else $RVMEDIAL_WORKFLOW, else workflow/Snakefile of the source
// tree this executable was built in (build/rvmedial -> ../workflow), else of the source folder
// CMake configured.
fs::path find_snakefile(const std::string& given) {
  if (!given.empty()) return given;
  if (const char* env = std::getenv("RVMEDIAL_WORKFLOW")) return env;
  const fs::path beside =
      fs::path(self_path()).parent_path().parent_path() / "workflow" / "Snakefile";
  if (fs::exists(beside)) return beside;
  const fs::path source = fs::path(RVMEDIAL_SOURCE_DIR) / "workflow" / "Snakefile";
  if (fs::exists(source)) return source;
  throw InputError("workflow/Snakefile not found (beside " + beside.string() + " or " +
                   source.string() + "): pass --snakefile PATH or set RVMEDIAL_WORKFLOW");
}

cohort::Subject find_subject(const std::vector<cohort::Subject>& subjects,
                             const std::string& cohort, const std::string& name) {
  for (const cohort::Subject& s : subjects)
    if (s.name == name) return s;
  throw InputError(cohort + ": lists no subject \"" + name + "\"");
}

struct CohortOptions {
  std::string cohort, outdir, profile, snakefile, run_args;
  int cores = 0, subject_threads = 2;
  bool dry_run = false, retry_failed = false;
  std::vector<std::string> snakemake_args;
};

// Runs Snakemake in place of this process (its output and exit code are the command's).
void run_workflow(const CohortOptions& o) {
  const std::vector<cohort::Subject> subjects = cohort::read_cohort(o.cohort);  // fail early
  // Every job would fail on a bad run option: refuse it here, with CLI11's message.
  if (!o.run_args.empty()) {
    CLI::App probe("rvmedial cohort-subject");
    pipeline::RunRequest request;
    pipeline::add_run_options(probe, request);
    try {
      probe.parse(o.run_args, false);
    } catch (const CLI::ParseError& e) {
      throw ParameterError("--run-args \"" + o.run_args + "\": " + e.what());
    }
  }
  const std::string snakemake = find_executable({"snakemake"});
  if (snakemake.empty())
    throw OutputError(
        "cohorts run with Snakemake, which is not on PATH: install it (Debian: apt-get install "
        "snakemake) or run the workflow yourself: snakemake -s workflow/Snakefile --cores N "
        "--config cohort=" +
        o.cohort + " out=" + o.outdir);
  const fs::path out = fs::absolute(o.outdir);
  // A failed subject's job is complete to Snakemake (its status.json says why); --forcerun
  // of those files runs exactly them again. (Removing a status.json would not: Snakemake does
  // not remake a missing file whose consumers are up to date.)
  std::vector<std::string> retry;
  if (o.retry_failed)
    for (const cohort::Subject& s : subjects) {
      const fs::path status = cohort::subject_dir(out, s.name) / "status.json";
      if (fs::exists(status) && !io::read_json(status).value("ok", false)) {
        std::fprintf(user_stderr(), "rvmedial: subject %s failed before: run again\n",
                     s.name.c_str());
        retry.push_back(status.string());
      }
    }
  std::vector<std::string> argv = {snakemake, "-s", find_snakefile(o.snakefile).string()};
  if (o.profile.empty() || o.cores > 0)
    argv.insert(argv.end(), {"--cores", o.cores > 0 ? std::to_string(o.cores) : "all"});
  if (!o.profile.empty())
    argv.insert(argv.end(), {"--profile",
                             fs::exists(o.profile) ? fs::absolute(o.profile).string() : o.profile});
  // Snakemake's own records (.snakemake/: what is done, what was cut short) go with the
  // outputs, not into whatever folder the command was started from.
  argv.insert(argv.end(), {"--directory", out.string()});
  argv.insert(argv.end(),
              {"--rerun-incomplete", "--config", "cohort=" + fs::absolute(o.cohort).string(),
               "out=" + out.string(), "rvmedial=" + self_path(),
               "threads=" + std::to_string(o.subject_threads)});
  if (!o.run_args.empty()) argv.push_back("run_args=" + o.run_args);
  if (o.dry_run) argv.push_back("--dry-run");
  argv.insert(argv.end(), o.snakemake_args.begin(), o.snakemake_args.end());
  if (!retry.empty()) {  // last: --forcerun takes every argument after it
    argv.push_back("--forcerun");
    argv.insert(argv.end(), retry.begin(), retry.end());
  }
  std::vector<char*> args;
  for (std::string& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  std::fflush(nullptr);
  // Snakemake's messages are the command's: give it the terminal's stderr back (claim_stderr
  // pointed fd 2 at /dev/null for the libraries).
  ::dup2(::fileno(user_stderr()), 2);
  ::execv(snakemake.c_str(), args.data());
  throw OutputError(snakemake + ": cannot be started (" + std::strerror(errno) + ")");
}

}  // namespace

void register_cohort(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "cohort",
      "Run a cohort (one `rvmedial run` per subject, then cohort.csv, "
      "cohort_regions.csv and cohort.html) with Snakemake, locally or on a cluster");
  auto o = std::make_shared<CohortOptions>();
  cmd->add_option("COHORT", o->cohort,
                  "A folder with one sub-folder per subject, or a CSV file with the header "
                  "subject,group,path (optional: landmarks, frame_time_ms)")
      ->required();
  cmd->add_option("-o,--output", o->outdir, "Output folder")->required();
  cmd->add_option("--cores", o->cores,
                  "Cores for Snakemake (0: all; with --profile: the profile's)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--subject-threads", o->subject_threads, "Threads of each subject's run")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option(
      "--run-args", o->run_args,
      "Options for every subject's run, as one string (e.g. \"--partition per-phase\")");
  cmd->add_option("--profile", o->profile,
                  "A Snakemake profile folder (e.g. workflow/profiles/slurm for SLURM)");
  cmd->add_flag("-n,--dry-run", o->dry_run, "Print the jobs Snakemake would run; run nothing");
  cmd->add_flag("--retry-failed", o->retry_failed,
                "Run the subjects that failed before again (Snakemake reruns changed inputs "
                "by itself)");
  cmd->add_option("--snakefile", o->snakefile, "The workflow (default: workflow/Snakefile)");
  cmd->add_option("--snakemake", o->snakemake_args, "An argument passed on to Snakemake")
      ->allow_extra_args(false);
  cmd->callback([o] { run_workflow(*o); });

  auto* list = app.add_subcommand("cohort-list", "Print a cohort's subjects as CSV")->group(kSteps);
  auto cohort_file = std::make_shared<std::string>();
  list->add_option("COHORT", *cohort_file, "Cohort folder or CSV file")->required();
  list->callback([cohort_file, &exit_code] {
    std::fputs(cohort::cohort_csv(cohort::read_cohort(*cohort_file)).c_str(), stdout);
    exit_code = kOk;
  });

  auto* subject =
      app.add_subcommand(
             "cohort-subject",
             "Run one subject of a cohort into OUT/subjects/NAME and write its status.json (exit 0 "
             "when the subject failed: its reason is in status.json)")
          ->group(kSteps);
  struct SubjectOptions {
    std::string cohort, name, outdir;
    pipeline::RunRequest request;
  };
  auto s = std::make_shared<SubjectOptions>();
  subject->add_option("COHORT", s->cohort, "Cohort folder or CSV file")->required();
  subject->add_option("SUBJECT", s->name, "The subject's name")->required();
  subject->add_option("-o,--output", s->outdir, "The cohort's output folder")->required();
  pipeline::add_run_options(*subject, s->request);
  subject->callback([s, &exit_code] {
    const cohort::Subject one = find_subject(cohort::read_cohort(s->cohort), s->cohort, s->name);
    const cohort::SubjectStatus st = cohort::run_subject(one, s->outdir, s->request);
    std::fprintf(user_stderr(), "rvmedial: subject %s: %s (%d phases, %.1f s)\n", one.name.c_str(),
                 st.ok ? "ok" : ("failed: " + st.error).c_str(), st.phases, st.seconds);
    exit_code = kOk;
  });

  auto* gather =
      app.add_subcommand(
             "cohort-gather",
             "Write OUT/cohort.csv, cohort_regions.csv and cohort.html from the subjects' outputs")
          ->group(kSteps);
  struct GatherOptions {
    std::string cohort, outdir;
  };
  auto g = std::make_shared<GatherOptions>();
  gather->add_option("COHORT", g->cohort, "Cohort folder or CSV file")->required();
  gather->add_option("-o,--output", g->outdir, "The cohort's output folder")->required();
  gather->callback([g, &exit_code] {
    const cohort::CohortFigures f = cohort::write_cohort(cohort::read_cohort(g->cohort), g->outdir);
    std::fprintf(user_stderr(),
                 "rvmedial: %s: %d subjects, %d ok, %d failed (cohort.csv, cohort_regions.csv, "
                 "cohort.html)\n",
                 g->outdir.c_str(), f.subjects, f.ok, f.failed);
    exit_code = kOk;
  });
}

}  // namespace rvmedial::cli
