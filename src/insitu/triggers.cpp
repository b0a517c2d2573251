// Trigger cadences.
#include "triggers.hpp"

#include <algorithm>
#include <cmath>

namespace vismo::detail {
namespace {

std::int64_t time_slot(double every_time, double time) {
  // Clamped so that a huge time cannot overflow the conversion.
  const double slot = std::clamp(std::floor(time / every_time), -9e18, 9e18);
  return static_cast<std::int64_t>(slot);
}

}  // namespace

bool cadence_allows(const Trigger& trigger, const TriggerState& state, std::int64_t step, double time) {
  const bool has_cadence = trigger.every_steps > 0 || trigger.every_time > 0 || !trigger.at_steps.empty();
  if (!has_cadence) return true;
  if (trigger.every_steps > 0 && step % trigger.every_steps == 0) return true;
  if (trigger.every_time > 0 && std::isfinite(time) &&
      (!state.last_time_slot || time_slot(trigger.every_time, time) > *state.last_time_slot))
    return true;
  return std::find(trigger.at_steps.begin(), trigger.at_steps.end(), step) != trigger.at_steps.end();
}

void record_firing(const Trigger& trigger, TriggerState& state, double time) {
  if (trigger.every_time > 0 && std::isfinite(time)) state.last_time_slot = time_slot(trigger.every_time, time);
}

}  // namespace vismo::detail
