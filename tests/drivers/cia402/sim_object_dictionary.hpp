#pragma once
// The object dictionary of the simulated drive: values as little-endian
// bytes, with their access and whether their length may change (strings).

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace firetrack::drivers::cia402_sim {

enum class Access { read_write, read_only };

struct ObjectEntry {
  std::vector<std::uint8_t> bytes;
  Access access = Access::read_write;
  bool variable_length = false;
};

class ObjectDictionary {
 public:
  template <typename Integer>
  void define(std::uint16_t index, std::uint8_t subindex, Integer value,
              Access access = Access::read_write) {
    entries_[{index, subindex}] = ObjectEntry{to_bytes(value), access, false};
  }
  void define_string(std::uint16_t index, std::uint8_t subindex, const std::string& text,
                     Access access) {
    entries_[{index, subindex}] =
        ObjectEntry{std::vector<std::uint8_t>(text.begin(), text.end()), access, true};
  }

  bool has_index(std::uint16_t index) const {
    auto at = entries_.lower_bound({index, 0});
    return at != entries_.end() && at->first.first == index;
  }
  ObjectEntry* find(std::uint16_t index, std::uint8_t subindex) {
    auto at = entries_.find({index, subindex});
    return at == entries_.end() ? nullptr : &at->second;
  }
  const ObjectEntry* find(std::uint16_t index, std::uint8_t subindex) const {
    auto at = entries_.find({index, subindex});
    return at == entries_.end() ? nullptr : &at->second;
  }

  template <typename Integer>
  Integer get(std::uint16_t index, std::uint8_t subindex) const {
    const ObjectEntry* entry = find(index, subindex);
    if (!entry) return 0;
    using Unsigned = std::make_unsigned_t<Integer>;
    Unsigned value = 0;
    for (std::size_t i = 0; i < sizeof(Integer) && i < entry->bytes.size(); ++i) {
      value = static_cast<Unsigned>(value | static_cast<Unsigned>(entry->bytes[i]) << (8 * i));
    }
    return static_cast<Integer>(value);
  }
  // Sets a value the drive itself produces (statusword, position), whatever its access.
  template <typename Integer>
  void set(std::uint16_t index, std::uint8_t subindex, Integer value) {
    if (ObjectEntry* entry = find(index, subindex)) entry->bytes = to_bytes(value);
  }

  template <typename Integer>
  static std::vector<std::uint8_t> to_bytes(Integer value) {
    using Unsigned = std::make_unsigned_t<Integer>;
    const auto bits = static_cast<Unsigned>(value);
    std::vector<std::uint8_t> bytes(sizeof(Integer));
    for (std::size_t i = 0; i < sizeof(Integer); ++i) {
      bytes[i] = static_cast<std::uint8_t>(bits >> (8 * i));
    }
    return bytes;
  }

 private:
  std::map<std::pair<std::uint16_t, std::uint8_t>, ObjectEntry> entries_;
};

}  // namespace firetrack::drivers::cia402_sim
