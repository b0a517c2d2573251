// What every rank of a distributed frame must pass alike: the scene's and
// composite options' values, each with the key that names it in an error.
#pragma once

#include <string>
#include <vector>

#include "vismo/composite.hpp"
#include "vismo/scene.hpp"

namespace vismo::detail {

struct Fingerprint {
  std::vector<std::string> keys;
  std::vector<double> values;
  void add(std::string key, double value) {
    keys.push_back(std::move(key));
    values.push_back(value);
  }
};

/// The values of `scene` and `options` that every rank must pass alike.
Fingerprint fingerprint(const Scene& scene, const CompositeOptions& options);

/// Throws InvalidArgument, on every rank alike, naming the ranks whose
/// value of the first disagreeing key differs from the one most ranks have
/// (`all`: every rank's values, in rank order).
void require_same_scene(const Fingerprint& mine, const std::vector<std::vector<double>>& all);

}  // namespace vismo::detail
