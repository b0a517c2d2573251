// Reads the files apps/fortran_demo writes at its dump step (the layout is
// described in apps/fortran_demo/field_dump.f90): one rank's block of every
// field, with the placement the demo registered it with.
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace vismo_test {

struct DumpedField {
  std::string name;
  std::vector<double> values;  ///< the whole array, ghosts included, x fastest
};

struct DumpedBlock {
  std::int64_t step = 0;
  double time = 0;
  std::array<std::int32_t, 3> global_dims{}, global_offset{}, owned{}, ghost_low{}, ghost_high{}, periodic{};
  std::array<double, 3> origin{}, spacing{};
  std::vector<DumpedField> fields;

  std::array<std::int64_t, 3> allocated() const {
    return {std::int64_t{owned[0]} + ghost_low[0] + ghost_high[0], std::int64_t{owned[1]} + ghost_low[1] + ghost_high[1],
            std::int64_t{owned[2]} + ghost_low[2] + ghost_high[2]};
  }
  const DumpedField& field(const std::string& name) const {
    for (const DumpedField& f : fields)
      if (f.name == name) return f;
    throw std::runtime_error("no field '" + name + "' in the dump");
  }
};

namespace detail {

template <class T>
void read_raw(std::ifstream& in, T* values, std::size_t count, const std::string& path) {
  if (!in.read(reinterpret_cast<char*>(values), static_cast<std::streamsize>(count * sizeof(T))))
    throw std::runtime_error(path + ": truncated");
}

template <class T, std::size_t N>
void read_raw(std::ifstream& in, std::array<T, N>& values, const std::string& path) {
  read_raw(in, values.data(), N, path);
}

inline std::string trimmed(const char* chars, std::size_t length) {
  std::string s(chars, length);
  s.erase(s.find_last_not_of(' ') + 1);
  return s;
}

}  // namespace detail

/// Throws std::runtime_error naming `path` for a file that is not such a dump.
inline DumpedBlock read_dumped_block(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot be opened");
  char magic[8];
  std::int32_t version = 0;
  detail::read_raw(in, magic, 8, path);
  detail::read_raw(in, &version, 1, path);
  if (std::memcmp(magic, "VISMODMP", 8) != 0 || version != 1)
    throw std::runtime_error(path + ": not a version 1 fortran_demo field dump");
  DumpedBlock b;
  detail::read_raw(in, &b.step, 1, path);
  detail::read_raw(in, &b.time, 1, path);
  for (auto* v : {&b.global_dims, &b.global_offset, &b.owned, &b.ghost_low, &b.ghost_high, &b.periodic})
    detail::read_raw(in, *v, path);
  detail::read_raw(in, b.origin, path);
  detail::read_raw(in, b.spacing, path);
  std::int32_t count = 0;
  detail::read_raw(in, &count, 1, path);
  const auto alloc = b.allocated();
  for (std::int32_t f = 0; f < count; ++f) {
    char name[16];
    detail::read_raw(in, name, 16, path);
    DumpedField field{detail::trimmed(name, 16), std::vector<double>(static_cast<std::size_t>(alloc[0] * alloc[1] * alloc[2]))};
    detail::read_raw(in, field.values.data(), field.values.size(), path);
    b.fields.push_back(std::move(field));
  }
  if (in.peek() != std::char_traits<char>::eof()) throw std::runtime_error(path + ": has bytes after its fields");
  return b;
}

}  // namespace vismo_test
