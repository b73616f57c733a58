// PNG figures from report.html, rendered by headless Chromium (the page's #figure and
// #volume modes show one view filling the window).
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>

#include "core/error.hpp"
#include "core/find_executable.hpp"
#include "io/json_io.hpp"
#include "report/report.hpp"

extern char** environ;

namespace rvmedial {

namespace fs = std::filesystem;

namespace {

std::string find_chromium(const std::string& given) {
  if (!given.empty()) return given;
  if (std::string found = find_executable({"chromium", "chromium-browser", "google-chrome"});
      !found.empty())
    return found;
  throw OutputError(
      "figures need Chromium, and none was found on PATH (chromium, chromium-browser or "
      "google-chrome): install it (Debian: apt-get install chromium) or pass --chromium PATH");
}

// Runs argv, waiting for it; its output goes to `log`. Returns the exit status.
int run(const std::vector<std::string>& argv, const fs::path& log) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return -1;
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// A PNG's width and height from its IHDR chunk; {0, 0} when the file is not a PNG.
std::pair<int, int> png_size(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  unsigned char h[24] = {};
  if (!in.read(reinterpret_cast<char*>(h), 24) || h[1] != 'P' || h[2] != 'N' || h[3] != 'G')
    return {0, 0};
  auto be = [&](int at) {
    return (h[at] << 24) | (h[at + 1] << 16) | (h[at + 2] << 8) | h[at + 3];
  };
  return {be(16), be(20)};
}

}  // namespace

std::vector<fs::path> write_figures(const fs::path& outdir, const fs::path& dir,
                                    const FigureParams& params) {
  if (params.width < 64 || params.height < 64 || params.width > 8192 || params.height > 8192)
    throw ParameterError("figure size must be 64 to 8192 pixels a side");
  if (params.dpi < 48 || params.dpi > 1200) throw ParameterError("figure dpi must be 48 to 1200");
  const std::string chromium = find_chromium(params.chromium);
  const fs::path page = outdir / "report.html";
  if (!fs::exists(page)) write_report(outdir, page);
  const nlohmann::json summary = io::read_json(outdir / "summary.json");
  const nlohmann::json cycle = summary.value("cycle", nlohmann::json());
  if (!cycle.is_object() || !cycle.contains("ed_phase"))
    throw InputError((outdir / "summary.json").string() +
                     ": the run has no cycle figures (ED and ES need at least one phase)");
  std::vector<std::pair<std::string, std::string>> shots;  // file name, address fragment
  for (const auto& [name, key] : {std::pair{"ed", "ed_phase"}, std::pair{"es", "es_phase"}})
    for (const char* view : {"front", "side"})
      shots.push_back({std::string("figure_") + name + "_" + view + ".png",
                       "figure=" + std::to_string(cycle[key].get<int>()) + "," + view});
  shots.push_back({"figure_volume.png", "volume"});

  fs::create_directories(dir);
  std::mt19937_64 rng(std::random_device{}());
  const fs::path work = dir / (".figures-" + std::to_string(rng()));
  fs::create_directories(work);
  const double scale = params.dpi / 96.0;
  const std::string url = "file://" + fs::absolute(page).lexically_normal().string() + "#";
  std::vector<fs::path> written;
  try {
    for (const auto& [name, fragment] : shots) {
      const fs::path tmp = work / name;
      std::vector<std::string> argv = {
          "timeout",
          std::to_string(static_cast<int>(std::ceil(params.timeout_s))),
          chromium,
          "--headless",
          "--disable-gpu",
          "--disable-quic",
          "--no-first-run",
          "--disable-background-networking",
          "--disable-component-update",
          "--disable-sync",
          "--hide-scrollbars",
          "--user-data-dir=" + (work / "profile").string(),
          "--window-size=" + std::to_string(params.width) + "," + std::to_string(params.height),
          "--force-device-scale-factor=" + std::to_string(scale),
          "--virtual-time-budget=20000",
          "--screenshot=" + tmp.string(),
          url + fragment};
      if (::geteuid() == 0) argv.insert(argv.begin() + 3, "--no-sandbox");  // root: no sandbox
      const int status = run(argv, work / "chromium.log");
      const auto [w, h] = png_size(tmp);
      const int want_w = static_cast<int>(std::lround(params.width * scale)),
                want_h = static_cast<int>(std::lround(params.height * scale));
      if (status != 0 || w != want_w || h != want_h)
        throw OutputError(chromium + " did not render " + name + " (exit status " +
                          std::to_string(status) + ", " + std::to_string(w) + " x " +
                          std::to_string(h) + " pixels for " + std::to_string(want_w) + " x " +
                          std::to_string(want_h) +
                          "); its messages: " + (work / "chromium.log").string());
    }
    for (const auto& [name, fragment] : shots) {
      fs::rename(work / name, dir / name);
      written.push_back(dir / name);
    }
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(work / "profile", ignored);
    throw;  // the log stays for the user, in the hidden folder named by the message
  }
  fs::remove_all(work);
  return written;
}

}  // namespace rvmedial
