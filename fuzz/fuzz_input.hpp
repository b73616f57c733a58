// What the fuzz drivers share: the fuzzer's input file, copied to a file of a chosen extension
// (its first byte picks it, so one corpus covers every format) in a folder of the process's
// own, since the readers go by the extension.
#pragma once
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace rvmedial::fuzz {

inline std::filesystem::path as_file(const std::string& bytes,
                                     const std::vector<const char*>& extensions) {
  const auto* data = reinterpret_cast<const std::uint8_t*>(bytes.data());
  const std::size_t size = bytes.size();
  static const std::filesystem::path dir = [] {
    const char* shm = "/dev/shm";
    std::filesystem::path d = std::filesystem::exists(shm) ? shm : "/tmp";
    d /= "rvmedial-fuzz-" + std::to_string(::getpid());
    std::filesystem::create_directories(d);
    return d;
  }();
  const std::size_t pick = size > 0 ? data[0] % extensions.size() : 0;
  const std::filesystem::path path = dir / (std::string("input") + extensions[pick]);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (size > 1) out.write(reinterpret_cast<const char*>(data + 1), static_cast<long>(size - 1));
  return path;
}

// The file named by argv[1], whole.
inline std::string read_input(int argc, char** argv) {
  if (argc < 2) return {};
  std::ifstream in(argv[1], std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace rvmedial::fuzz
