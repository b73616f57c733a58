#include "cli/messages.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <ext/stdio_sync_filebuf.h>

#include <cstdlib>
#include <cstring>
#include <iostream>
#include <memory>

namespace rvmedial::cli {

namespace {

std::FILE* ours = nullptr;
std::unique_ptr<__gnu_cxx::stdio_sync_filebuf<char>> buffer;
std::unique_ptr<std::ostream> stream;

}  // namespace

void claim_stderr() {
  if (ours) return;
  const char* keep = std::getenv("RVMEDIAL_LIBRARY_MESSAGES");
  if (keep && std::strcmp(keep, "1") == 0) return;
  const int fd = ::dup(STDERR_FILENO);
  if (fd < 0) return;  // no stderr to keep: messages go where fd 2 goes
  std::FILE* f = ::fdopen(fd, "w");
  const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
  if (!f || null < 0) {
    if (f) std::fclose(f);
    if (null >= 0) ::close(null);
    return;
  }
  std::setvbuf(f, nullptr, _IOLBF, 0);
  ::fcntl(fd, F_SETFD, FD_CLOEXEC);
  std::fflush(stderr);
  ::dup2(null, STDERR_FILENO);
  ::close(null);
  ours = f;
  buffer = std::make_unique<__gnu_cxx::stdio_sync_filebuf<char>>(ours);
  stream = std::make_unique<std::ostream>(buffer.get());
}

std::FILE* user_stderr() {
  return ours ? ours : stderr;
}

std::ostream& user_err() {
  return stream ? *stream : std::cerr;
}

}  // namespace rvmedial::cli
