// When a scene is drawn: every N steps, every dt of simulation time, at
// listed steps, and optionally only while a field statistic meets a bound.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace vismo::detail {

/// A bound on a statistic of a field over every rank's blocks.
struct FieldCondition {
  enum class Statistic { min, max, mean };
  std::string field;
  Statistic statistic = Statistic::max;
  std::optional<double> above;  ///< holds when the statistic > above
  std::optional<double> below;  ///< ... and < below
  bool holds(double value) const {
    return (!above || value > *above) && (!below || value < *below);
  }
};

/// A scene fires at a step when any of its cadences allows it (none given:
/// every step) and its condition, if any, holds.
struct Trigger {
  std::int64_t every_steps = 0;       ///< 0: not by step count
  double every_time = 0;              ///< 0: not by simulation time
  std::vector<std::int64_t> at_steps;
  std::optional<FieldCondition> condition;
};

/// What a trigger remembers between publishes (identical on every rank,
/// since every rank publishes the same steps and times).
struct TriggerState {
  /// floor(time / every_time) when it last fired; none before the first.
  std::optional<std::int64_t> last_time_slot;
};

/// Whether the cadence of `trigger` allows (step, time); no communication.
bool cadence_allows(const Trigger& trigger, const TriggerState& state, std::int64_t step, double time);

/// Records that the scene fired at `time`.
void record_firing(const Trigger& trigger, TriggerState& state, double time);

}  // namespace vismo::detail
