// JSON output helpers (nlohmann-json), written atomically.
#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/mesh_measures.hpp"

namespace rvmedial::io {

// Pretty-printed JSON to `path` through a temporary file.
void write_json(const nlohmann::json& j, const std::filesystem::path& path);

// Parses a JSON file; InputError naming the file when it is missing or not JSON.
nlohmann::json read_json(const std::filesystem::path& path);

nlohmann::json to_json(const Eigen::Vector3d& v);
nlohmann::json to_json(const Vec3& v);

}  // namespace rvmedial::io
