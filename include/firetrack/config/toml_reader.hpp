#pragma once
// Reads a TOML document against the schema its caller spells out key by
// key: every value is checked for type, range and finiteness as it is read,
// every key left unread is reported as unknown, and every problem is kept
// (not just the first) so that one run lists all of them.

#include <toml++/toml.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "firetrack/config/config_error.hpp"

namespace firetrack::config {

// Allowed values for a number; bounds inclusive unless said otherwise.
struct NumberRange {
  double min;
  double max;
  bool min_exclusive = false;
  bool max_exclusive = false;

  static NumberRange positive(double max) { return {0.0, max, true, false}; }
  static NumberRange between(double min, double max) { return {min, max}; }
  bool contains(double value) const;
  std::string describe() const;
};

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
  // empty): for rules that span several keys.
  void report(std::string_view key, std::string message);

  // A key that used to mean something: where the file still has it, it is
  // reported with `why` (what replaced it), and not again as unknown.
  void reject_retired_key(std::string_view key, std::string why);

  // Reports every key of this table that nobody read. Call once, last.
  void reject_unknown_keys();

  const std::string& path() const { return path_; }
  int line() const;

 private:
  friend class TomlDocument;
  TableReader(const toml::table* table, std::string path, TomlDocument::State* document);

  const toml::node* take(std::string_view key);
  std::string key_path(std::string_view key) const;
  int line_of(std::string_view key) const;
  void report_at(int line, std::string_view key, std::string message);
  std::optional<double> read_number(std::string_view key, const NumberRange& range);
  std::optional<std::vector<double>> read_numbers(std::string_view key, std::size_t exact_size,
                                                  const NumberRange& range);

  const toml::table* table_;
  std::string path_;
  TomlDocument::State* document_;
  std::set<std::string, std::less<>> read_keys_;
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
