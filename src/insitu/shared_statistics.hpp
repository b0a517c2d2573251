// Field statistics computed once per publish and shared by every scene and
// view that needs them: extrema (slice ranges, conditions) and moments
// (mean + k sigma levels, mean conditions).
#pragma once

#include <map>
#include <string>

#include "field_registry.hpp"
#include "vismo/communicator.hpp"
#include "vismo/scene.hpp"
#include "vismo/statistics.hpp"

namespace vismo::detail {

/// Collective: every rank must ask for the same statistics in the same
/// order (they do: every rank has the same configuration).
class SharedStatistics {
 public:
  SharedStatistics(Communicator& comm, const FieldRegistry& fields) : comm_(comm), fields_(fields) {}
  /// Minimum and maximum over every rank's interior nodes (NaN ignored).
  ValueRange extrema(const std::string& field);
  Moments moments(const std::string& field);
  /// `scene` with statistic levels resolved and slice ranges filled in, for
  /// every view of it alike. Throws InvalidArgument naming `scene_key`.
  Scene resolve(const Scene& scene, const std::string& scene_key);

 private:
  Communicator& comm_;
  const FieldRegistry& fields_;
  std::map<std::string, ValueRange> extrema_;
  std::map<std::string, Moments> moments_;
};

}  // namespace vismo::detail
