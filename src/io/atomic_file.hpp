// Writing outputs so that a failure never leaves a half-written file behind.
#pragma once
#include <filesystem>
#include <functional>
#include <string>

namespace rvmedial::io {

// Calls `writer` with a temporary path in the same folder as `path` (same file name behind
// a hidden prefix, so extension-driven writers still pick the right format), then renames
// the temporary file to `path`. If `writer` throws, the temporary file is removed and the
// exception propagates; `path` is untouched. Creates missing parent folders.
void write_atomically(const std::filesystem::path& path,
                      const std::function<void(const std::filesystem::path& tmp)>& writer);

// The same for writers that make more than one file (MetaImage's .mhd and its data file,
// Analyze's .hdr and .img): `writer` gets `path`'s name inside a fresh hidden folder beside
// it; then every file it made there is renamed into place, `path` itself last, and the folder
// removed. On an exception nothing reaches `path`'s folder.
void write_files_atomically(const std::filesystem::path& path,
                            const std::function<void(const std::filesystem::path& tmp)>& writer);

// Writes `text` to `path` the same way.
void write_text_atomically(const std::filesystem::path& path, const std::string& text);

}  // namespace rvmedial::io
