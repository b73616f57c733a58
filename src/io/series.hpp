// Outputs that span a whole cycle: a ParaView time series (.pvd) and CSV tables.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace rvmedial::io {

// One file of a time series: its time, its part (block) and name within that time step.
struct PvdEntry {
  double time = 0;
  int part = 0;      // ParaView shows each part as a block of the series
  std::string name;  // the block's name, e.g. "surface"
  std::string file;  // relative to the .pvd file's folder
};

// Writes a VTK collection file (.pvd) atomically. VTK 9.1 has neither a writer nor a reader
// for this ParaView format (ParaView's vtkPVDReader reads it), hence written here.
void write_pvd(const std::vector<PvdEntry>& entries, const std::filesystem::path& path);

// A .pvd file as VTK's own XML parser and PolyData reader see it: its time steps, and the
// number of points of each block of the first one (for checks).
struct PvdInfo {
  std::vector<double> times;
  std::vector<long long> first_step_block_points;
};
PvdInfo inspect_pvd(const std::filesystem::path& path);

// A CSV table's text (RFC 4180 quoting where needed).
std::string csv_text(const std::vector<std::string>& header,
                     const std::vector<std::vector<std::string>>& rows);

// A CSV table (RFC 4180 quoting where needed), written atomically.
void write_csv(const std::vector<std::string>& header,
               const std::vector<std::vector<std::string>>& rows,
               const std::filesystem::path& path);

// A CSV table as written by write_csv or a spreadsheet (RFC 4180: quoted fields may hold
// commas, quotes and line breaks; CRLF or LF; a UTF-8 byte-order mark is skipped): the rows,
// the header first, blank lines left out. InputError naming the file when it cannot be read
// or a quote is not closed (with its line).
std::vector<std::vector<std::string>> read_csv(const std::filesystem::path& path);

}  // namespace rvmedial::io
