// Cinema database D tables.
#include "cinema_database.hpp"

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "vismo/error.hpp"

namespace vismo::detail {

void CinemaDatabase::add(double time, double phi, double theta, std::int64_t step, const std::string& view,
                         const std::string& file, std::vector<Parameter> parameters) {
  rows_.push_back({time, phi, theta, step, view, file, std::move(parameters)});
}

std::vector<std::string> CinemaDatabase::parameter_names() const {
  std::vector<std::string> names;
  for (const Row& r : rows_)
    for (const auto& [name, value] : r.parameters)
      if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  return names;
}

// A row's value of parameter `name`; NaN where a reload gave its scene
// other parameters (a column a row does not have).
double CinemaDatabase::value_of(const Row& row, const std::string& name) {
  for (const auto& [key, value] : row.parameters)
    if (key == name) return value;
  return std::numeric_limits<double>::quiet_NaN();
}

void CinemaDatabase::write() const {
  const std::filesystem::path table = std::filesystem::path(folder_) / "data.csv";
  const std::string temporary = table.string() + ".tmp";
  std::FILE* out = std::fopen(temporary.c_str(), "w");
  if (out == nullptr) throw IoError("cannot write the Cinema table " + temporary);
  // Spec D: parameter columns, then FILE, the image relative to the database.
  const std::vector<std::string> parameters = parameter_names();
  std::fprintf(out, "time,phi,theta,step,view");
  for (const std::string& name : parameters) std::fprintf(out, ",%s", name.c_str());
  std::fprintf(out, ",FILE\n");
  for (const Row& r : rows_) {
    std::fprintf(out, "%.9g,%.9g,%.9g,%" PRId64 ",%s", r.time, r.phi, r.theta, r.step, r.view.c_str());
    for (const std::string& name : parameters) std::fprintf(out, ",%.9g", value_of(r, name));
    std::fprintf(out, ",%s\n", r.file.c_str());
  }
  const bool written = std::fflush(out) == 0 && !std::ferror(out);
  if (std::fclose(out) != 0 || !written) throw IoError("cannot write the Cinema table " + temporary);
  std::error_code ec;
  std::filesystem::rename(temporary, table, ec);
  if (ec) throw IoError("cannot rename " + temporary + " to " + table.string() + ": " + ec.message());
}

}  // namespace vismo::detail
