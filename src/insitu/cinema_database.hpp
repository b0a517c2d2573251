// A Cinema database (specification D) of one scene: a folder NAME.cdb with
// the images and a data.csv with one row per image, so that Cinema viewers
// can browse the run by time and viewpoint.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace vismo::detail {

class CinemaDatabase {
 public:
  /// `folder` is the NAME.cdb folder; nothing is written until write().
  explicit CinemaDatabase(std::string folder) : folder_(std::move(folder)) {}
  const std::string& folder() const { return folder_; }
  /// One image: `file` relative to the folder; phi and theta in degrees.
  void add(double time, double phi, double theta, std::int64_t step, const std::string& view,
           const std::string& file);
  /// Replaces data.csv (a temporary file in the folder, then a rename, so a
  /// viewer never reads half a table). Throws IoError naming the path.
  void write() const;

 private:
  struct Row {
    double time, phi, theta;
    std::int64_t step;
    std::string view, file;
  };
  std::string folder_;
  std::vector<Row> rows_;
};

}  // namespace vismo::detail
