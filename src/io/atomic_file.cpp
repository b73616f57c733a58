#include "io/atomic_file.hpp"

#include <unistd.h>

#include <atomic>
#include <fstream>
#include <string>
#include <system_error>

#include "core/error.hpp"

namespace rvmedial::io {

namespace fs = std::filesystem;

void write_atomically(const fs::path& path, const std::function<void(const fs::path&)>& writer) {
  static std::atomic<unsigned> counter{0};
  std::error_code ec;
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  fs::create_directories(dir, ec);
  if (ec) throw OutputError(dir.string() + ": cannot create folder (" + ec.message() + ")");
  const fs::path tmp = dir / (".tmp-" + std::to_string(::getpid()) + "-" +
                              std::to_string(counter++) + "-" + path.filename().string());
  try {
    writer(tmp);
    if (!fs::exists(tmp)) throw OutputError(path.string() + ": the writer produced no file");
    fs::rename(tmp, path, ec);
    if (ec) throw OutputError(path.string() + ": cannot rename into place (" + ec.message() + ")");
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
}

void write_files_atomically(const fs::path& path,
                            const std::function<void(const fs::path&)>& writer) {
  static std::atomic<unsigned> counter{0};
  std::error_code ec;
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  fs::create_directories(dir, ec);
  if (ec) throw OutputError(dir.string() + ": cannot create folder (" + ec.message() + ")");
  const fs::path tmp_dir =
      dir / (".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + "-dir");
  fs::create_directories(tmp_dir, ec);
  if (ec) throw OutputError(tmp_dir.string() + ": cannot create folder (" + ec.message() + ")");
  try {
    writer(tmp_dir / path.filename());
    if (!fs::exists(tmp_dir / path.filename()))
      throw OutputError(path.string() + ": the writer produced no file");
    for (const auto& e : fs::directory_iterator(tmp_dir)) {
      if (e.path().filename() == path.filename()) continue;
      fs::rename(e.path(), dir / e.path().filename(), ec);
      if (ec)
        throw OutputError(path.string() + ": cannot rename into place (" + ec.message() + ")");
    }
    fs::rename(tmp_dir / path.filename(), path, ec);
    if (ec) throw OutputError(path.string() + ": cannot rename into place (" + ec.message() + ")");
    fs::remove_all(tmp_dir, ec);
  } catch (...) {
    fs::remove_all(tmp_dir, ec);
    throw;
  }
}

void write_text_atomically(const fs::path& path, const std::string& text) {
  write_atomically(path, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.close();
    if (!out) throw OutputError(path.string() + ": cannot write (disk full or no permission?)");
  });
}

}  // namespace rvmedial::io
