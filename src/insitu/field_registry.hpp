// The fields a simulation registered with the renderer: each rank's blocks
// of each named field, as views.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "vismo/field.hpp"
#include "vismo/field_set.hpp"

namespace vismo::detail {

class FieldRegistry {
 public:
  /// Registers or replaces `name`. Throws InvalidArgument naming the field
  /// when its block count differs from the other fields' or block b does
  /// not share the grid of the other fields' block b.
  void add(const std::string& name, const std::vector<AnyField>& blocks);
  bool has(const std::string& name) const;
  /// Registered names in registration order, quoted and comma-separated.
  std::string names() const;
  bool empty() const { return fields_.empty(); }
  /// The first registered field's name (what an element without `field`
  /// means), also on a rank that holds no blocks of it. Empty when none.
  std::string first_name() const { return fields_.empty() ? std::string() : fields_.front().first; }
  /// This rank's blocks of `name` (which must be registered).
  const std::vector<AnyField>& blocks(const std::string& name) const;
  /// Block b of every field, as the sets the render calls take.
  std::vector<FieldSet> field_sets() const;
  /// Bytes of this rank's field values (interior and ghost nodes).
  std::uint64_t field_bytes() const;

 private:
  std::vector<std::pair<std::string, std::vector<AnyField>>> fields_;
};

}  // namespace vismo::detail
