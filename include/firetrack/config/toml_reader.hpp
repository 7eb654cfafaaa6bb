#pragma once
// Reads a TOML document against the schema its caller spells out key by
// key: every value is checked for type, range and finiteness as it is read,
// every key left unread is reported as unknown, and every problem is kept
// (not just the first) so that one run lists all of them. toml++ stays in
// the .cpp: a header that names a TableReader does not pull it in.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "firetrack/config/config_error.hpp"
#include "firetrack/config/number_range.hpp"

namespace firetrack::config {

class TableReader;

class TomlDocument {
 public:
  // A file that cannot be read or parsed yields a document whose issues say
  // why, and whose root table is empty.
  static TomlDocument load(const std::filesystem::path& path);
  static TomlDocument parse(std::string_view text, std::string source_name);

  // Defined in the .cpp; public so that TableReader can refer to it.
  struct State;

  TomlDocument(TomlDocument&&) noexcept;
  TomlDocument& operator=(TomlDocument&&) noexcept;
  ~TomlDocument();

  TableReader root();
  bool parsed() const;
  const std::vector<ConfigIssue>& issues() const;
  // Throws ConfigError with every issue recorded, if there are any.
  void throw_if_issues() const;

 private:
  explicit TomlDocument(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

class TableReader {
 public:
  TableReader(TableReader&&) noexcept;
  TableReader& operator=(TableReader&&) noexcept;
  ~TableReader();

  // The sub-table at key. A missing required table is an issue; a missing
  // optional one yields nullopt.
  std::optional<TableReader> required_table(std::string_view key);
  std::optional<TableReader> optional_table(std::string_view key);
  // Every table of an array of tables ([[key]]); none is fine.
  std::vector<TableReader> table_array(std::string_view key);
  // One table ([key]) or an array of them ([[key]]): where a file usually
  // needs one and sometimes several.
  std::vector<TableReader> table_or_array(std::string_view key);

  bool has(std::string_view key) const;

  // A key's value where it is present and right; nullopt where it is absent
  // (nothing recorded) or wrong (the problem recorded).
  std::optional<long long> optional_integer(std::string_view key, long long min, long long max);
  std::optional<bool> optional_boolean(std::string_view key);
  std::optional<std::string> optional_string(std::string_view key);
  std::optional<std::vector<double>> optional_numbers(std::string_view key, std::size_t exact_size,
                                                      const NumberRange& range);
  std::optional<std::vector<std::string>> optional_strings(std::string_view key);

  // Numbers: integers are accepted where a real number is asked for.
  // On any problem an issue is recorded and the fallback returned, so that
  // reading goes on and reports everything at once.
  double required_number(std::string_view key, const NumberRange& range);
  double number_or(std::string_view key, double default_value, const NumberRange& range);
  std::optional<double> optional_number(std::string_view key, const NumberRange& range);

  long long required_integer(std::string_view key, long long min, long long max);
  long long integer_or(std::string_view key, long long default_value, long long min, long long max);

  bool boolean_or(std::string_view key, bool default_value);

  std::string required_string(std::string_view key);
  std::string string_or(std::string_view key, std::string default_value);
  // An array of strings (it may be empty).
  std::vector<std::string> strings_or(std::string_view key, std::vector<std::string> default_value);
  // A string that must be one of `allowed`.
  std::string choice_or(std::string_view key, std::string default_value,
                        const std::vector<std::string>& allowed);

  // An array of numbers; exact_size 0 means any non-empty length.
  std::vector<double> required_numbers(std::string_view key, std::size_t exact_size,
                                       const NumberRange& range);
  std::vector<double> numbers_or(std::string_view key, std::vector<double> default_value,
                                 std::size_t exact_size, const NumberRange& range);

  // Records an issue at this table's key (or the table itself where key is
  // empty): for rules that span several keys. A dotted key ("scan.gain")
  // names a key of a table below this one, and its line.
  void report(std::string_view key, std::string message);

  // Whether a problem has been recorded at this table's key already, or at
  // a table that holds it.
  bool has_issue(std::string_view key) const;

  // A key that used to mean something: where the file still has it, it is
  // reported with `why` (what replaced it), and not again as unknown.
  void reject_retired_key(std::string_view key, std::string why);

  // Reports every key of this table that nobody read. Call once, last.
  void reject_unknown_keys();

  const std::string& path() const;
  int line() const;

  // Defined in the .cpp: the toml++ table, the keys read so far.
  struct Impl;

 private:
  friend class TomlDocument;
  explicit TableReader(std::unique_ptr<Impl> impl);

  std::unique_ptr<Impl> impl_;
};

// Reads a whole document: `read_root(TableReader&)` reads the root table's
// keys into a value; then every key left unread is reported, and
// ConfigError thrown listing every issue of the document, if any.
template <typename ReadRoot>
auto read_document(TomlDocument& document, ReadRoot read_root) {
  if (!document.parsed()) document.throw_if_issues();
  TableReader root = document.root();
  auto value = read_root(root);
  root.reject_unknown_keys();
  document.throw_if_issues();
  return value;
}

}  // namespace firetrack::config
