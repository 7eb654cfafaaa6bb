#pragma once
// The random numbers of a campaign, defined here bit for bit (splitmix64,
// not a standard library's distributions, whose output differs between
// implementations), so that a trial draws the same world on any machine.
// Each trial has its own seed, from the campaign's seed and its index, and
// each parameter its own stream within the trial, from the trial's seed and
// the parameter's name: a trial re-runs alone, and drawing one more
// parameter leaves every other draw as it was.

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace firetrack::campaign {

// The seed of trial `index` (from 0) of the campaign seeded `campaign_seed`;
// below 2^63, as a scenario's seed must be.
std::uint64_t trial_seed(std::uint64_t campaign_seed, std::size_t index);

// A stream of uniform numbers in [0, 1).
class UnitRandom {
 public:
  explicit UnitRandom(std::uint64_t seed) : state_(seed) {}
  // The stream of the parameter `name` within a trial.
  UnitRandom(std::uint64_t trial_seed, std::string_view name);

  std::uint64_t next_bits();
  double next();  // 53 random bits, in [0, 1)

 private:
  std::uint64_t state_;
};

}  // namespace firetrack::campaign
