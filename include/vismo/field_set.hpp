// The fields of one block: several quantities on the same grid, which scene
// elements pick by name.
#pragma once

#include <string>
#include <vector>

#include "vismo/error.hpp"
#include "vismo/field.hpp"

namespace vismo {

/// Every field of one block, all with the same dims, origin and spacing.
/// A scene element names its field (FieldView::name()); an empty name means
/// the first field of the set.
using FieldSet = std::vector<AnyField>;

/// The field of `set` called `name` (empty: the first one). Throws
/// InvalidArgument naming `key` (the scene element asking) and the field.
inline const AnyField& select_field(const FieldSet& set, const std::string& name, const std::string& key) {
  if (set.empty()) throw InvalidArgument(key + ": the block holds no fields");
  if (name.empty()) return set.front();
  for (const AnyField& f : set)
    if (field_name(f) == name) return f;
  std::string known;
  for (const AnyField& f : set) known += (known.empty() ? "'" : ", '") + field_name(f) + "'";
  throw InvalidArgument(key + ".field: no field '" + name + "' in the block (it holds " + known + ")");
}

/// select_field() of every block, in block order.
inline std::vector<AnyField> select_fields(const std::vector<FieldSet>& blocks, const std::string& name,
                                           const std::string& key) {
  std::vector<AnyField> out;
  out.reserve(blocks.size());
  for (const FieldSet& set : blocks) out.push_back(select_field(set, name, key));
  return out;
}

/// Each field as a block of its own set: the single-field form of the calls.
inline std::vector<FieldSet> one_field_per_block(const std::vector<AnyField>& blocks) {
  std::vector<FieldSet> out;
  out.reserve(blocks.size());
  for (const AnyField& f : blocks) out.push_back(FieldSet{f});
  return out;
}

}  // namespace vismo
