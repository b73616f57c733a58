#include "io/json_io.hpp"

#include <fstream>

#include "core/error.hpp"
#include "io/atomic_file.hpp"

namespace rvmedial::io {

void write_json(const nlohmann::json& j, const std::filesystem::path& path) {
  write_text_atomically(path, j.dump(2) + '\n');
}

nlohmann::json to_json(const Eigen::Vector3d& v) {
  return nlohmann::json::array({v[0], v[1], v[2]});
}
nlohmann::json to_json(const Vec3& v) {
  return nlohmann::json::array({v[0], v[1], v[2]});
}

nlohmann::json read_json(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot open the file (does it exist?)");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path.string() + ": not valid JSON (" + e.what() + ")");
  }
}

}  // namespace rvmedial::io
