#include "firetrack/campaign/trial_random.hpp"

namespace firetrack::campaign {
namespace {

// splitmix64's output function (Steele, Lea and Flood 2014): a bijection
// that spreads neighbouring inputs over the whole range.
std::uint64_t mix(std::uint64_t value) {
  value = (value ^ (value >> 30)) * 0xbf58476d1ce4e5b9ULL;
  value = (value ^ (value >> 27)) * 0x94d049bb133111ebULL;
  return value ^ (value >> 31);
}

constexpr std::uint64_t kGoldenGamma = 0x9e3779b97f4a7c15ULL;

// FNV-1a: a parameter's name to 64 bits.
std::uint64_t name_hash(std::string_view name) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (const char c : name) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

}  // namespace

std::uint64_t trial_seed(std::uint64_t campaign_seed, std::size_t index) {
  const std::uint64_t seed =
      mix(mix(campaign_seed) + kGoldenGamma * (static_cast<std::uint64_t>(index) + 1));
  return seed >> 1;
}

UnitRandom::UnitRandom(std::uint64_t trial_seed, std::string_view name)
    : state_(mix(trial_seed ^ mix(name_hash(name)))) {}

std::uint64_t UnitRandom::next_bits() {
  state_ += kGoldenGamma;
  return mix(state_);
}

double UnitRandom::next() { return static_cast<double>(next_bits() >> 11) * 0x1.0p-53; }

}  // namespace firetrack::campaign
