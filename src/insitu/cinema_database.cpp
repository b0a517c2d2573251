// Cinema database D tables.
#include "cinema_database.hpp"

#include <cinttypes>
#include <cstdio>
#include <filesystem>

#include "vismo/error.hpp"

namespace vismo::detail {

void CinemaDatabase::add(double time, double phi, double theta, std::int64_t step, const std::string& view,
                         const std::string& file) {
  rows_.push_back({time, phi, theta, step, view, file});
}

void CinemaDatabase::write() const {
  const std::filesystem::path table = std::filesystem::path(folder_) / "data.csv";
  const std::string temporary = table.string() + ".tmp";
  std::FILE* out = std::fopen(temporary.c_str(), "w");
  if (out == nullptr) throw IoError("cannot write the Cinema table " + temporary);
  // Spec D: parameter columns, then FILE, the image relative to the database.
  std::fprintf(out, "time,phi,theta,step,view,FILE\n");
  for (const Row& r : rows_)
    std::fprintf(out, "%.9g,%.9g,%.9g,%" PRId64 ",%s,%s\n", r.time, r.phi, r.theta, r.step, r.view.c_str(),
                 r.file.c_str());
  const bool written = std::fflush(out) == 0 && !std::ferror(out);
  if (std::fclose(out) != 0 || !written) throw IoError("cannot write the Cinema table " + temporary);
  std::error_code ec;
  std::filesystem::rename(temporary, table, ec);
  if (ec) throw IoError("cannot rename " + temporary + " to " + table.string() + ": " + ec.message());
}

}  // namespace vismo::detail
