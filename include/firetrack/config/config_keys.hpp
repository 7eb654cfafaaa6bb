#pragma once
// One descriptor per configuration key: its TOML name, the struct member it
// fills, its unit, range and one-line doc, and whether it is required. The
// default is never written here: it is the member's initialiser, read from
// a default-constructed struct. One generic reader (read_keys.hpp) reads a
// table by its descriptors, check_keys() checks a struct built in code
// against the same ranges, and describe_keys() lists them for the docs.
// Standard library only, so that any layer can describe its own struct.

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "firetrack/config/number_range.hpp"

namespace firetrack::config {

enum class KeyKind {
  number,   // a real number (integers accepted)
  integer,  // a whole number
  boolean,
  text,     // a string
  path,     // a string naming a file or folder; relative from the configuration's folder
  choice,   // one of a list of strings (an enum in the struct)
  numbers,  // an array of numbers, of a fixed size or any non-empty one
  texts,    // an array of strings
  retired,  // no longer read: named with what replaced it where a file still has it
};

// A key's value as the reader and the checks see it.
using KeyValue = std::variant<double, long long, bool, std::string, std::vector<double>,
                              std::vector<std::string>>;

// A problem with a value, at a key dotted from the section's table
// ("scan.azimuth_max_deg"), so that the reader can point at its line.
struct KeyProblem {
  std::string key;
  std::string message;
  // "key: message"
  std::string to_string() const { return key.empty() ? message : key + ": " + message; }
};

std::vector<std::string> as_lines(const std::vector<KeyProblem>& problems);
// Each problem's key with `prefix` and a dot before it.
std::vector<KeyProblem> prefixed(std::string_view prefix, std::vector<KeyProblem> problems);

// What a key is, whatever struct it fills: for documentation and tests.
struct KeyInfo {
  std::string key;
  KeyKind kind = KeyKind::number;
  std::string unit;
  std::string doc;  // one line; for a retired key, what replaced it
  bool required = false;
  std::optional<NumberRange> range;  // number, integer, numbers (each element)
  std::size_t size = 0;              // numbers: exactly this many; 0: any non-empty length
  bool whole_numbers = false;        // numbers: each a whole number
  std::vector<std::string> choices;  // choice
  // The default as TOML writes it, from a default-constructed struct;
  // empty where there is none (required, or absent means unset).
  std::string default_text;

  // "number", "integer", "true or false", "string", "path",
  // "\"stop\" or \"finish\"", "3 numbers", "numbers", "strings".
  std::string type_text() const;
  // "(0, 600]", "1 to 99", "" where the type says it all.
  std::string range_text() const;
};

template <typename Struct>
struct Key {
  KeyInfo info;
  // nullopt: the key has no value in this struct (an optional member unset).
  std::function<std::optional<KeyValue>(const Struct&)> get;
  std::function<void(Struct&, const KeyValue&)> set;

  Key required() const {
    Key copy = *this;
    copy.info.required = true;
    return copy;
  }
};

template <typename Struct>
using Keys = std::vector<Key<Struct>>;

namespace keys_detail {

inline KeyInfo info(std::string key, KeyKind kind, std::string unit, std::string doc) {
  KeyInfo made;
  made.key = std::move(key);
  made.kind = kind;
  made.unit = std::move(unit);
  made.doc = std::move(doc);
  return made;
}

template <typename Struct, typename T, typename Stored>
Key<Struct> member_key(KeyInfo info, Stored Struct::*member) {
  return {std::move(info),
          [member](const Struct& value) -> std::optional<KeyValue> {
            return KeyValue(static_cast<T>(value.*member));
          },
          [member](Struct& value, const KeyValue& read) {
            value.*member = static_cast<Stored>(std::get<T>(read));
          }};
}

}  // namespace keys_detail

// A real number in `range`, in a double member or through get and set.
template <typename Struct>
Key<Struct> number(std::string key, double Struct::*member, NumberRange range, std::string unit,
                   std::string doc) {
  KeyInfo info =
      keys_detail::info(std::move(key), KeyKind::number, std::move(unit), std::move(doc));
  info.range = range;
  return keys_detail::member_key<Struct, double>(std::move(info), member);
}

template <typename Struct, typename Get, typename Set>
Key<Struct> number(std::string key, Get get, Set set, NumberRange range, std::string unit,
                   std::string doc) {
  KeyInfo info =
      keys_detail::info(std::move(key), KeyKind::number, std::move(unit), std::move(doc));
  info.range = range;
  return {std::move(info),
          [get](const Struct& value) -> std::optional<KeyValue> {
            const std::optional<double> got = get(value);
            if (!got) return std::nullopt;
            return KeyValue(*got);
          },
          [set](Struct& value, const KeyValue& read) { set(value, std::get<double>(read)); }};
}

// A whole number from min to max, in an integer member or through get and set.
template <typename Struct, typename Int>
Key<Struct> integer(std::string key, Int Struct::*member, long long min, long long max,
                    std::string unit, std::string doc) {
  KeyInfo info =
      keys_detail::info(std::move(key), KeyKind::integer, std::move(unit), std::move(doc));
  info.range = NumberRange::between(static_cast<double>(min), static_cast<double>(max));
  return keys_detail::member_key<Struct, long long>(std::move(info), member);
}

template <typename Struct, typename Get, typename Set>
Key<Struct> integer(std::string key, Get get, Set set, long long min, long long max,
                    std::string unit, std::string doc) {
  KeyInfo info =
      keys_detail::info(std::move(key), KeyKind::integer, std::move(unit), std::move(doc));
  info.range = NumberRange::between(static_cast<double>(min), static_cast<double>(max));
  return {std::move(info),
          [get](const Struct& value) -> std::optional<KeyValue> {
            const std::optional<long long> got = get(value);
            if (!got) return std::nullopt;
            return KeyValue(*got);
          },
          [set](Struct& value, const KeyValue& read) { set(value, std::get<long long>(read)); }};
}

template <typename Struct>
Key<Struct> boolean(std::string key, bool Struct::*member, std::string doc) {
  return keys_detail::member_key<Struct, bool>(
      keys_detail::info(std::move(key), KeyKind::boolean, "", std::move(doc)), member);
}

template <typename Struct>
Key<Struct> text(std::string key, std::string Struct::*member, std::string doc) {
  return keys_detail::member_key<Struct, std::string>(
      keys_detail::info(std::move(key), KeyKind::text, "", std::move(doc)), member);
}

template <typename Struct, typename Get, typename Set>
Key<Struct> text(std::string key, Get get, Set set, std::string doc) {
  return {keys_detail::info(std::move(key), KeyKind::text, "", std::move(doc)),
          [get](const Struct& value) -> std::optional<KeyValue> {
            const std::optional<std::string> got = get(value);
            if (!got) return std::nullopt;
            return KeyValue(*got);
          },
          [set](Struct& value, const KeyValue& read) { set(value, std::get<std::string>(read)); }};
}

// A file or folder; the reader takes a relative one from the configuration
// file's folder, and refuses an empty one.
template <typename Struct>
Key<Struct> path(std::string key, std::filesystem::path Struct::*member, std::string doc) {
  return {keys_detail::info(std::move(key), KeyKind::path, "", std::move(doc)),
          [member](const Struct& value) -> std::optional<KeyValue> {
            return KeyValue((value.*member).string());
          },
          [member](Struct& value, const KeyValue& read) {
            value.*member = std::get<std::string>(read);
          }};
}

template <typename Struct>
Key<Struct> path(std::string key, std::optional<std::filesystem::path> Struct::*member,
                 std::string doc) {
  return {keys_detail::info(std::move(key), KeyKind::path, "", std::move(doc)),
          [member](const Struct& value) -> std::optional<KeyValue> {
            if (!(value.*member)) return std::nullopt;
            return KeyValue((value.*member)->string());
          },
          [member](Struct& value, const KeyValue& read) {
            value.*member = std::filesystem::path(std::get<std::string>(read));
          }};
}

// One of `names`, each standing for a value of the member (an enum).
template <typename Struct, typename Value>
Key<Struct> choice(std::string key, Value Struct::*member,
                   std::vector<std::pair<std::string, Value>> names, std::string doc) {
  KeyInfo info = keys_detail::info(std::move(key), KeyKind::choice, "", std::move(doc));
  for (const auto& named : names) info.choices.push_back(named.first);
  return {std::move(info),
          [member, names](const Struct& value) -> std::optional<KeyValue> {
            for (const auto& [name, named] : names) {
              if (named == value.*member) return KeyValue(name);
            }
            return std::nullopt;
          },
          [member, names](Struct& value, const KeyValue& read) {
            for (const auto& [name, named] : names) {
              if (name == std::get<std::string>(read)) value.*member = named;
            }
          }};
}

namespace keys_detail {
// A text key that the reader holds to one of `names`.
template <typename Struct>
Key<Struct> as_choice(Key<Struct> key, std::vector<std::string> names) {
  key.info.kind = KeyKind::choice;
  key.info.choices = std::move(names);
  return key;
}
}  // namespace keys_detail

// One of `names`, kept as the string itself.
template <typename Struct>
Key<Struct> choice(std::string key, std::string Struct::*member, std::vector<std::string> names,
                   std::string doc) {
  return keys_detail::as_choice(text(std::move(key), member, std::move(doc)), std::move(names));
}

// One of `names` through get (nullopt: unset) and set.
template <typename Struct, typename Get, typename Set>
Key<Struct> choice(std::string key, Get get, Set set, std::vector<std::string> names,
                   std::string doc) {
  return keys_detail::as_choice(
      text<Struct>(std::move(key), std::move(get), std::move(set), std::move(doc)),
      std::move(names));
}

// An array of numbers, each in `range`: exactly `size` of them, or any
// non-empty length where size is 0.
template <typename Struct>
Key<Struct> numbers(std::string key, std::vector<double> Struct::*member, std::size_t size,
                    NumberRange range, std::string unit, std::string doc) {
  KeyInfo info =
      keys_detail::info(std::move(key), KeyKind::numbers, std::move(unit), std::move(doc));
  info.range = range;
  info.size = size;
  return keys_detail::member_key<Struct, std::vector<double>>(std::move(info), member);
}

template <typename Struct, typename Get, typename Set>
Key<Struct> numbers(std::string key, Get get, Set set, std::size_t size, NumberRange range,
                    std::string unit, std::string doc) {
  KeyInfo info =
      keys_detail::info(std::move(key), KeyKind::numbers, std::move(unit), std::move(doc));
  info.range = range;
  info.size = size;
  return {std::move(info),
          [get](const Struct& value) -> std::optional<KeyValue> { return KeyValue(get(value)); },
          [set](Struct& value, const KeyValue& read) {
            set(value, std::get<std::vector<double>>(read));
          }};
}

// An array of whole numbers, each in min..max, any non-empty length.
template <typename Struct, typename Get, typename Set>
Key<Struct> whole_numbers(std::string key, Get get, Set set, long long min, long long max,
                          std::string doc) {
  Key<Struct> made = numbers<Struct>(
      std::move(key), get, set, 0,
      NumberRange::between(static_cast<double>(min), static_cast<double>(max)), "", std::move(doc));
  made.info.whole_numbers = true;
  return made;
}

template <typename Struct>
Key<Struct> texts(std::string key, std::vector<std::string> Struct::*member, std::string doc) {
  return keys_detail::member_key<Struct, std::vector<std::string>>(
      keys_detail::info(std::move(key), KeyKind::texts, "", std::move(doc)), member);
}

// A key that used to mean something; `why` says what replaced it.
template <typename Struct>
Key<Struct> retired(std::string key, std::string why) {
  return {keys_detail::info(std::move(key), KeyKind::retired, "", std::move(why)),
          [](const Struct&) -> std::optional<KeyValue> { return std::nullopt; },
          [](Struct&, const KeyValue&) {}};
}

// `keys` of a struct reached from Root through `view` (a pointer to a
// member, or a function of a const Root& returning a const Sub&): the same
// keys as keys of Root.
template <typename Root, typename Sub, typename View>
Keys<Root> lift(const Keys<Sub>& keys, View view) {
  Keys<Root> lifted;
  lifted.reserve(keys.size());
  for (const Key<Sub>& key : keys) {
    lifted.push_back(
        {key.info, [get = key.get, view](const Root& root) { return get(std::invoke(view, root)); },
         [set = key.set, view](Root& root, const KeyValue& value) {
           set(const_cast<Sub&>(std::invoke(view, std::as_const(root))), value);
         }});
  }
  return lifted;
}

// One table of a configuration file and its keys: `path` is dotted from
// the root the tables are read from ("scan", "faults.safe_state"); empty
// for the root's own keys. `doc_file` is the page whose table lists them.
template <typename Root>
struct Table {
  std::string path;
  std::string doc_file;
  Keys<Root> keys;
  bool required = false;  // the table itself must be there
};

template <typename Root>
using Tables = std::vector<Table<Root>>;

// A table of Sub, reached from Root through `view`.
template <typename Root, typename Sub, typename View>
Table<Root> table(std::string path, std::string doc_file, const Keys<Sub>& keys, View view) {
  return {std::move(path), std::move(doc_file), lift<Root, Sub>(keys, view)};
}

// A table of Sub kept in an optional member of Root (a table the file may
// leave out): unset, its keys show Sub's defaults; a key set through it
// sets the member first.
template <typename Root, typename Sub>
Table<Root> table(std::string path, std::string doc_file, const Keys<Sub>& keys,
                  std::optional<Sub> Root::*member) {
  Keys<Root> lifted;
  for (const Key<Sub>& key : keys) {
    lifted.push_back({key.info,
                      [get = key.get, member](const Root& root) {
                        static const Sub defaults{};
                        return get((root.*member) ? *(root.*member) : defaults);
                      },
                      [set = key.set, member](Root& root, const KeyValue& value) {
                        if (!(root.*member)) (root.*member).emplace();
                        set(*(root.*member), value);
                      }});
  }
  return {std::move(path), std::move(doc_file), std::move(lifted)};
}

// `tables` of Sub below the table `prefix` of Root.
template <typename Root, typename Sub, typename View>
Tables<Root> nested(const std::string& prefix, const Tables<Sub>& tables, View view) {
  Tables<Root> lifted;
  for (const Table<Sub>& sub : tables) {
    lifted.push_back({sub.path.empty() ? prefix : prefix + "." + sub.path, sub.doc_file,
                      lift<Root, Sub>(sub.keys, view), sub.required});
  }
  return lifted;
}

// The value as TOML writes it: 0.05, 25, true, "stop", [0, 0, 0].
std::string toml_text(const KeyValue& value);

// What a problem with one value says, for the reader and the checks alike:
// "must be at least 0 and at most 600 (got 700)"; empty where the value fits.
std::string value_problem(const KeyInfo& info, const KeyValue& value);

// Every key with its default from `defaults` (a default-constructed struct,
// or one whose defaults differ per table, like the three inputs' wiring).
template <typename Struct>
std::vector<KeyInfo> describe_keys(const Keys<Struct>& keys, const Struct& defaults) {
  std::vector<KeyInfo> described;
  described.reserve(keys.size());
  for (const Key<Struct>& key : keys) {
    KeyInfo info = key.info;
    if (!info.required && info.kind != KeyKind::retired) {
      if (const std::optional<KeyValue> value = key.get(defaults))
        info.default_text = toml_text(*value);
    }
    described.push_back(std::move(info));
  }
  return described;
}

// The values of a struct built in code against the keys' types and ranges,
// one problem per value outside them.
template <typename Struct>
std::vector<KeyProblem> check_keys(const Keys<Struct>& keys, const Struct& value) {
  std::vector<KeyProblem> problems;
  for (const Key<Struct>& key : keys) {
    if (key.info.kind == KeyKind::retired) continue;
    const std::optional<KeyValue> current = key.get(value);
    if (!current) continue;
    if (std::string problem = value_problem(key.info, *current); !problem.empty()) {
      problems.push_back({key.info.key, std::move(problem)});
    }
  }
  return problems;
}

// One table of a configuration file: its dotted path ("control.track"), the
// doc file whose table lists its keys, and the keys with their defaults.
struct SectionInfo {
  std::string path;
  std::string doc_file;  // relative to the source tree, e.g. "docs/daemon.md"
  std::vector<KeyInfo> keys;
};

template <typename Root>
std::vector<SectionInfo> describe_tables(const Tables<Root>& tables, const Root& defaults) {
  std::vector<SectionInfo> sections;
  for (const Table<Root>& table : tables) {
    sections.push_back({table.path, table.doc_file, describe_keys(table.keys, defaults)});
  }
  return sections;
}

// check_keys for every table, each problem's key dotted from the root.
template <typename Root>
std::vector<KeyProblem> check_tables(const Tables<Root>& tables, const Root& value) {
  std::vector<KeyProblem> problems;
  for (const Table<Root>& table : tables) {
    std::vector<KeyProblem> found = check_keys(table.keys, value);
    if (!table.path.empty()) found = prefixed(table.path, std::move(found));
    problems.insert(problems.end(), found.begin(), found.end());
  }
  return problems;
}

// The sections as a Markdown reference: per section a heading and a table
// of key, type, range, default, unit and doc.
std::string markdown_reference(const std::vector<SectionInfo>& sections);

}  // namespace firetrack::config
