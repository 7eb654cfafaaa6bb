#include "firetrack/config/toml_reader.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace firetrack::config {

struct TomlDocument::State {
  std::string source_name;
  toml::table root;
  bool parsed = false;
  std::vector<ConfigIssue> issues;
};

struct TableReader::Impl {
  Impl(const toml::table* table, std::string path, TomlDocument::State* document)
      : table(table), path(std::move(path)), document(document) {}

  const toml::node* take(std::string_view key);
  std::string key_path(std::string_view key) const;
  int line() const;
  int line_of(std::string_view key) const;
  void report_at(int line, std::string_view key, std::string message);
  void report(std::string_view key, std::string message);
  TableReader child(const toml::table* table, std::string path) const {
    return TableReader(std::make_unique<Impl>(table, std::move(path), document));
  }

  const toml::table* table;
  std::string path;
  TomlDocument::State* document;
  std::set<std::string, std::less<>> read_keys;
};

namespace {

std::string_view type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
    case toml::node_type::time:
    case toml::node_type::date_time:
      return "a date or time";
    case toml::node_type::none:
      break;
  }
  return "nothing";
}

std::string format_number(double value) { return NumberRange::format(value); }

int line_of_node(const toml::node& node) { return static_cast<int>(node.source().begin.line); }

}  // namespace

TomlDocument::TomlDocument(std::unique_ptr<State> state) : state_(std::move(state)) {}
TomlDocument::TomlDocument(TomlDocument&&) noexcept = default;
TomlDocument& TomlDocument::operator=(TomlDocument&&) noexcept = default;
TomlDocument::~TomlDocument() = default;

TomlDocument TomlDocument::parse(std::string_view text, std::string source_name) {
  auto state = std::make_unique<State>();
  state->source_name = std::move(source_name);
  try {
    state->root = toml::parse(text, state->source_name);
    state->parsed = true;
  } catch (const toml::parse_error& error) {
    state->issues.push_back({state->source_name, static_cast<int>(error.source().begin.line), "",
                             "syntax error: " + std::string(error.description())});
  }
  return TomlDocument(std::move(state));
}

TomlDocument TomlDocument::load(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::ostringstream contents;
  if (file) contents << file.rdbuf();
  if (!file || std::filesystem::is_directory(path)) {
    auto state = std::make_unique<State>();
    state->source_name = path.string();
    const std::string reason = std::filesystem::exists(path) ? "cannot be read" : "does not exist";
    state->issues.push_back({state->source_name, 0, "", "the file " + reason});
    return TomlDocument(std::move(state));
  }
  return parse(contents.str(), path.string());
}

TableReader TomlDocument::root() {
  return TableReader(std::make_unique<TableReader::Impl>(&state_->root, "", state_.get()));
}
bool TomlDocument::parsed() const { return state_->parsed; }
const std::vector<ConfigIssue>& TomlDocument::issues() const { return state_->issues; }

void TomlDocument::throw_if_issues() const {
  if (!state_->issues.empty()) throw ConfigError(state_->issues);
}

TableReader::TableReader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
TableReader::TableReader(TableReader&&) noexcept = default;
TableReader& TableReader::operator=(TableReader&&) noexcept = default;
TableReader::~TableReader() = default;

std::string TableReader::Impl::key_path(std::string_view key) const {
  if (path.empty()) return std::string(key);
  if (key.empty()) return path;
  return path + "." + std::string(key);
}

int TableReader::Impl::line() const {
  const int table_line = line_of_node(*table);
  return table_line > 0 ? table_line : 1;
}

int TableReader::Impl::line_of(std::string_view key) const {
  // A dotted key is a key of a table below this one; where any part of it
  // is missing, the nearest table that exists gives the line.
  const toml::table* within = table;
  int nearest_line = line();
  while (true) {
    const std::size_t dot = key.find('.');
    const toml::node* node = within->get(key.substr(0, dot));
    if (node == nullptr) return nearest_line;
    if (line_of_node(*node) > 0) nearest_line = line_of_node(*node);
    if (dot == std::string_view::npos || !node->is_table()) return nearest_line;
    within = node->as_table();
    key.remove_prefix(dot + 1);
  }
}

void TableReader::Impl::report_at(int line, std::string_view key, std::string message) {
  document->issues.push_back({document->source_name, line, key_path(key), std::move(message)});
}

void TableReader::Impl::report(std::string_view key, std::string message) {
  report_at(key.empty() ? line() : line_of(key), key, std::move(message));
}

const toml::node* TableReader::Impl::take(std::string_view key) {
  read_keys.emplace(key);
  return table->get(key);
}

const std::string& TableReader::path() const { return impl_->path; }
int TableReader::line() const { return impl_->line(); }

void TableReader::report(std::string_view key, std::string message) {
  impl_->report(key, std::move(message));
}

bool TableReader::has(std::string_view key) const { return impl_->table->get(key) != nullptr; }

bool TableReader::has_issue(std::string_view key) const {
  const std::string path = impl_->key_path(key);
  for (const ConfigIssue& issue : impl_->document->issues) {
    if (issue.key.empty()) continue;
    if (issue.key == path) return true;
    // A table that was itself wrong or missing covers every key in it.
    if (path.size() > issue.key.size() && path.compare(0, issue.key.size(), issue.key) == 0 &&
        path[issue.key.size()] == '.') {
      return true;
    }
  }
  return false;
}

void TableReader::reject_retired_key(std::string_view key, std::string why) {
  if (impl_->take(key) != nullptr) impl_->report(key, std::move(why));
}

namespace {

std::optional<double> read_number(TableReader::Impl& impl, std::string_view key,
                                  const NumberRange& range) {
  const toml::node* node = impl.take(key);
  if (node == nullptr) return std::nullopt;
  if (!node->is_number()) {
    impl.report(key, "must be a number, not " + std::string(type_name(*node)));
    return std::nullopt;
  }
  const double value = node->value<double>().value_or(std::nan(""));
  if (!std::isfinite(value)) {
    impl.report(key, "must be a finite number");
    return std::nullopt;
  }
  if (!range.contains(value)) {
    impl.report(key, "must be " + range.describe() + " (got " + format_number(value) + ")");
    return std::nullopt;
  }
  return value;
}

}  // namespace

namespace {

std::optional<std::vector<double>> read_numbers(TableReader::Impl& impl, std::string_view key,
                                                std::size_t exact_size, const NumberRange& range) {
  const toml::node* node = impl.take(key);
  if (node == nullptr) return std::nullopt;
  if (!node->is_array()) {
    impl.report(key, "must be an array of numbers, not " + std::string(type_name(*node)));
    return std::nullopt;
  }
  const toml::array& array = *node->as_array();
  if (exact_size != 0 && array.size() != exact_size) {
    impl.report(key, "must have exactly " + std::to_string(exact_size) + " numbers (got " +
                         std::to_string(array.size()) + ")");
    return std::nullopt;
  }
  if (array.empty()) {
    impl.report(key, "must not be empty");
    return std::nullopt;
  }
  std::vector<double> values;
  values.reserve(array.size());
  bool all_valid = true;
  for (std::size_t index = 0; index < array.size(); ++index) {
    const toml::node& element = *array.get(index);
    const std::string element_name = "element " + std::to_string(index + 1);
    const int element_line = line_of_node(element) > 0 ? line_of_node(element) : impl.line_of(key);
    if (!element.is_number()) {
      impl.report_at(element_line, key,
                     element_name + " must be a number, not " + std::string(type_name(element)));
      all_valid = false;
      continue;
    }
    const double value = element.value<double>().value_or(std::nan(""));
    if (!std::isfinite(value)) {
      impl.report_at(element_line, key, element_name + " must be a finite number");
      all_valid = false;
    } else if (!range.contains(value)) {
      impl.report_at(
          element_line, key,
          element_name + " must be " + range.describe() + " (got " + format_number(value) + ")");
      all_valid = false;
    }
    values.push_back(value);
  }
  if (!all_valid) return std::nullopt;
  return values;
}

}  // namespace

std::optional<TableReader> TableReader::optional_table(std::string_view key) {
  const toml::node* node = impl_->take(key);
  if (node == nullptr) return std::nullopt;
  if (!node->is_table()) {
    impl_->report(key, "must be a table, not " + std::string(type_name(*node)));
    return std::nullopt;
  }
  return impl_->child(node->as_table(), impl_->key_path(key));
}

std::optional<TableReader> TableReader::required_table(std::string_view key) {
  if (!has(key)) {
    impl_->report_at(impl_->line(), key, "required table is missing");
    impl_->read_keys.emplace(key);
    return std::nullopt;
  }
  return optional_table(key);
}

std::vector<TableReader> TableReader::table_array(std::string_view key) {
  std::vector<TableReader> tables;
  const toml::node* node = impl_->take(key);
  if (node == nullptr) return tables;
  if (!node->is_array_of_tables()) {
    impl_->report(key, "must be an array of tables ([[" + impl_->key_path(key) + "]])");
    return tables;
  }
  const toml::array& array = *node->as_array();
  for (std::size_t index = 0; index < array.size(); ++index) {
    tables.push_back(impl_->child(array.get(index)->as_table(),
                                  impl_->key_path(key) + "[" + std::to_string(index) + "]"));
  }
  return tables;
}

std::vector<TableReader> TableReader::table_or_array(std::string_view key) {
  const toml::node* node = impl_->table->get(key);
  if (node != nullptr && node->is_table()) {
    std::vector<TableReader> one;
    if (std::optional<TableReader> table = optional_table(key)) one.push_back(std::move(*table));
    return one;
  }
  if (node == nullptr || node->is_array_of_tables()) return table_array(key);
  impl_->report(key, "must be a table ([" + impl_->key_path(key) + "]) or an array of tables ([[" +
                         impl_->key_path(key) + "]])");
  impl_->take(key);
  return {};
}

double TableReader::required_number(std::string_view key, const NumberRange& range) {
  if (!has(key)) {
    impl_->report_at(impl_->line(), key, "required key is missing");
    impl_->read_keys.emplace(key);
    return range.min;
  }
  return read_number(*impl_, key, range).value_or(range.min);
}

double TableReader::number_or(std::string_view key, double default_value,
                              const NumberRange& range) {
  return read_number(*impl_, key, range).value_or(default_value);
}

std::optional<double> TableReader::optional_number(std::string_view key, const NumberRange& range) {
  return read_number(*impl_, key, range);
}

std::optional<long long> TableReader::optional_integer(std::string_view key, long long min,
                                                       long long max) {
  const toml::node* node = impl_->take(key);
  if (node == nullptr) return std::nullopt;
  if (!node->is_integer()) {
    impl_->report(key, "must be a whole number, not " + std::string(type_name(*node)));
    return std::nullopt;
  }
  const long long value = node->value<long long>().value_or(min);
  if (value < min || value > max) {
    impl_->report(key, "must be at least " + std::to_string(min) + " and at most " +
                           std::to_string(max) + " (got " + std::to_string(value) + ")");
    return std::nullopt;
  }
  return value;
}

long long TableReader::integer_or(std::string_view key, long long default_value, long long min,
                                  long long max) {
  return optional_integer(key, min, max).value_or(default_value);
}

long long TableReader::required_integer(std::string_view key, long long min, long long max) {
  if (!has(key)) {
    impl_->report_at(impl_->line(), key, "required key is missing");
    impl_->read_keys.emplace(key);
    return min;
  }
  return integer_or(key, min, min, max);
}

std::optional<bool> TableReader::optional_boolean(std::string_view key) {
  const toml::node* node = impl_->take(key);
  if (node == nullptr) return std::nullopt;
  if (!node->is_boolean()) {
    impl_->report(key, "must be true or false, not " + std::string(type_name(*node)));
    return std::nullopt;
  }
  return node->value<bool>();
}

bool TableReader::boolean_or(std::string_view key, bool default_value) {
  return optional_boolean(key).value_or(default_value);
}

std::optional<std::string> TableReader::optional_string(std::string_view key) {
  const toml::node* node = impl_->take(key);
  if (node == nullptr) return std::nullopt;
  if (!node->is_string()) {
    impl_->report(key, "must be a string, not " + std::string(type_name(*node)));
    return std::nullopt;
  }
  return node->value<std::string>();
}

std::string TableReader::string_or(std::string_view key, std::string default_value) {
  return optional_string(key).value_or(std::move(default_value));
}

std::optional<std::vector<std::string>> TableReader::optional_strings(std::string_view key) {
  const toml::node* node = impl_->take(key);
  if (node == nullptr) return std::nullopt;
  if (!node->is_array()) {
    impl_->report(key, "must be an array of strings, not " + std::string(type_name(*node)));
    return std::nullopt;
  }
  std::vector<std::string> values;
  bool all_valid = true;
  const toml::array& array = *node->as_array();
  for (std::size_t index = 0; index < array.size(); ++index) {
    const toml::node& element = *array.get(index);
    if (!element.is_string()) {
      const int element_line =
          line_of_node(element) > 0 ? line_of_node(element) : impl_->line_of(key);
      impl_->report_at(element_line, key,
                       "element " + std::to_string(index + 1) + " must be a string, not " +
                           std::string(type_name(element)));
      all_valid = false;
      continue;
    }
    values.push_back(element.value<std::string>().value_or(std::string()));
  }
  if (!all_valid) return std::nullopt;
  return values;
}

std::vector<std::string> TableReader::strings_or(std::string_view key,
                                                 std::vector<std::string> default_value) {
  return optional_strings(key).value_or(std::move(default_value));
}

std::string TableReader::required_string(std::string_view key) {
  if (!has(key)) {
    impl_->report_at(impl_->line(), key, "required key is missing");
    impl_->read_keys.emplace(key);
    return {};
  }
  return string_or(key, {});
}

std::string TableReader::choice_or(std::string_view key, std::string default_value,
                                   const std::vector<std::string>& allowed) {
  const bool present = has(key);
  std::string value = string_or(key, default_value);
  if (!present) return value;
  for (const std::string& candidate : allowed) {
    if (candidate == value) return value;
  }
  std::string choices;
  for (const std::string& candidate : allowed) {
    choices += (choices.empty() ? "\"" : ", \"") + candidate + "\"";
  }
  impl_->report(key, "must be one of " + choices + " (got \"" + value + "\")");
  return default_value;
}

std::vector<double> TableReader::required_numbers(std::string_view key, std::size_t exact_size,
                                                  const NumberRange& range) {
  if (!has(key)) {
    impl_->report_at(impl_->line(), key, "required key is missing");
    impl_->read_keys.emplace(key);
    return {};
  }
  return read_numbers(*impl_, key, exact_size, range).value_or(std::vector<double>{});
}

std::optional<std::vector<double>> TableReader::optional_numbers(std::string_view key,
                                                                 std::size_t exact_size,
                                                                 const NumberRange& range) {
  return read_numbers(*impl_, key, exact_size, range);
}

std::vector<double> TableReader::numbers_or(std::string_view key, std::vector<double> default_value,
                                            std::size_t exact_size, const NumberRange& range) {
  return read_numbers(*impl_, key, exact_size, range).value_or(std::move(default_value));
}

void TableReader::reject_unknown_keys() {
  for (auto&& [key, node] : *impl_->table) {
    if (impl_->read_keys.contains(key.str())) continue;
    const int key_line = key.source().begin.line > 0 ? static_cast<int>(key.source().begin.line)
                                                     : line_of_node(node);
    impl_->report_at(key_line > 0 ? key_line : impl_->line(), key.str(),
                     node.is_table() ? "unknown table" : "unknown key");
  }
}

}  // namespace firetrack::config
