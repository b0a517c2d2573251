// A Cinema database (specification D) of one scene: a folder NAME.cdb with
// the images and a data.csv with one row per image, so that Cinema viewers
// can browse the run by time, viewpoint and the scene's parameters.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace vismo::detail {

class CinemaDatabase {
 public:
  /// `folder` is the NAME.cdb folder; nothing is written until write().
  explicit CinemaDatabase(std::string folder) : folder_(std::move(folder)) {}
  const std::string& folder() const { return folder_; }
  /// A named number of the scene (an isosurface's level) for the table.
  using Parameter = std::pair<std::string, double>;
  /// One image: `file` relative to the folder; phi and theta in degrees.
  void add(double time, double phi, double theta, std::int64_t step, const std::string& view,
           const std::string& file, std::vector<Parameter> parameters);
  /// Replaces data.csv (a temporary file in the folder, then a rename, so a
  /// viewer never reads half a table). Throws IoError naming the path.
  void write() const;

 private:
  struct Row {
    double time, phi, theta;
    std::int64_t step;
    std::string view, file;
    std::vector<Parameter> parameters;
  };
  std::vector<std::string> parameter_names() const;
  static double value_of(const Row& row, const std::string& name);

  std::string folder_;
  std::vector<Row> rows_;
};

}  // namespace vismo::detail
