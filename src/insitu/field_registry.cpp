// Registration of the simulation's fields.
#include "field_registry.hpp"

#include "vismo/detail/common_grid.hpp"

namespace vismo::detail {
namespace {

// `field` under the name the configuration uses: the same array, layout and
// placement, so still a view of the simulation's data.
AnyField renamed(const AnyField& field, const std::string& name) {
  return std::visit([&](const auto& view) { return AnyField{view.renamed(name)}; }, field);
}

}  // namespace

void FieldRegistry::add(const std::string& name, const std::vector<AnyField>& blocks) {
  if (name.empty()) throw InvalidArgument("Renderer::add_field: the field needs a name");
  std::vector<AnyField> named;
  named.reserve(blocks.size());
  for (const AnyField& b : blocks) named.push_back(renamed(b, name));
  for (auto& [existing, existing_blocks] : fields_) {
    if (existing == name) {
      existing_blocks = std::move(named);
      return;
    }
  }
  if (!fields_.empty() && fields_.front().second.size() != named.size())
    throw InvalidArgument("Renderer::add_field: field '" + name + "' has " + std::to_string(named.size()) +
                          " blocks on this rank, field '" + fields_.front().first + "' has " +
                          std::to_string(fields_.front().second.size()));
  fields_.emplace_back(name, std::move(named));
  for (const FieldSet& set : field_sets()) require_common_grid(set);
}

bool FieldRegistry::has(const std::string& name) const {
  for (const auto& [existing, blocks] : fields_)
    if (existing == name) return true;
  return false;
}

std::string FieldRegistry::names() const {
  std::string out;
  for (const auto& [name, blocks] : fields_) out += (out.empty() ? "'" : ", '") + name + "'";
  return out.empty() ? "none" : out;
}

const std::vector<AnyField>& FieldRegistry::blocks(const std::string& name) const {
  for (const auto& [existing, blocks] : fields_)
    if (existing == name) return blocks;
  throw InvalidArgument("no field '" + name + "' is registered (registered: " + names() + ")");
}

std::vector<FieldSet> FieldRegistry::field_sets() const {
  if (fields_.empty()) return {};
  std::vector<FieldSet> sets(fields_.front().second.size());
  for (const auto& [name, blocks] : fields_)
    for (std::size_t b = 0; b < blocks.size() && b < sets.size(); ++b) sets[b].push_back(blocks[b]);
  return sets;
}

std::uint64_t FieldRegistry::field_bytes() const {
  std::uint64_t bytes = 0;
  for (const auto& [name, blocks] : fields_)
    for (const AnyField& f : blocks)
      bytes += std::visit(
          [](const auto& v) {
            // The nodes the renderer may read: rendered nodes and every ghost layer.
            std::uint64_t nodes = 1;
            for (int axis = 0; axis < 3; ++axis)
              nodes *= static_cast<std::uint64_t>(v.dims()[axis] + v.ghost_below(axis) + v.ghost_above(axis));
            return nodes * sizeof(typename std::decay_t<decltype(v)>::value_type);
          },
          f);
  return bytes;
}

}  // namespace vismo::detail
