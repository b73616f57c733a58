// Turning command-line inputs (files, folders, glob patterns) into an ordered file list.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace rvmedial::io {

// "Natural" order: runs of digits compare as numbers, so phase_2 sorts before phase_10.
bool natural_less(const std::string& a, const std::string& b);

// Expands each argument: a file stays itself; a folder gives its image and mesh files
// (not recursive); a pattern with * ? or [ that names no existing file is globbed. Each
// argument's files are sorted naturally; arguments keep their order. Throws InputError for
// an argument that names nothing, or a folder with no readable files.
std::vector<std::filesystem::path> expand_inputs(const std::vector<std::string>& args);

}  // namespace rvmedial::io
