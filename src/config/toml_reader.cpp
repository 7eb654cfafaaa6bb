#include "firetrack/config/toml_reader.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace firetrack::config {

struct TomlDocument::State {
  std::string source_name;
  toml::table root;
  bool parsed = false;
  std::vector<ConfigIssue> issues;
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

std::string format_number(double value) {
  std::ostringstream text;
  text.precision(12);
  text << value;
  return text.str();
}

int line_of_node(const toml::node& node) { return static_cast<int>(node.source().begin.line); }

}  // namespace

bool NumberRange::contains(double value) const {
  const bool above_min = min_exclusive ? value > min : value >= min;
  const bool below_max = max_exclusive ? value < max : value <= max;
  return above_min && below_max;
}

std::string NumberRange::describe() const {
  return std::string(min_exclusive ? "greater than " : "at least ") + format_number(min) +
         (max_exclusive ? " and less than " : " and at most ") + format_number(max);
}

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

TableReader TomlDocument::root() { return TableReader(&state_->root, "", state_.get()); }
bool TomlDocument::parsed() const { return state_->parsed; }
const std::vector<ConfigIssue>& TomlDocument::issues() const { return state_->issues; }

void TomlDocument::throw_if_issues() const {
  if (!state_->issues.empty()) throw ConfigError(state_->issues);
}

TableReader::TableReader(const toml::table* table, std::string path, TomlDocument::State* document)
    : table_(table), path_(std::move(path)), document_(document) {}

std::string TableReader::key_path(std::string_view key) const {
  if (path_.empty()) return std::string(key);
  if (key.empty()) return path_;
  return path_ + "." + std::string(key);
}

int TableReader::line() const {
  const int table_line = line_of_node(*table_);
  return table_line > 0 ? table_line : 1;
}

int TableReader::line_of(std::string_view key) const {
  if (const toml::node* node = table_->get(key)) {
    const int node_line = line_of_node(*node);
    if (node_line > 0) return node_line;
  }
  return line();
}

void TableReader::report_at(int line, std::string_view key, std::string message) {
  document_->issues.push_back({document_->source_name, line, key_path(key), std::move(message)});
}

void TableReader::report(std::string_view key, std::string message) {
  report_at(key.empty() ? line() : line_of(key), key, std::move(message));
}

bool TableReader::has(std::string_view key) const { return table_->get(key) != nullptr; }

void TableReader::reject_retired_key(std::string_view key, std::string why) {
  if (take(key) != nullptr) report(key, std::move(why));
}

const toml::node* TableReader::take(std::string_view key) {
  read_keys_.emplace(key);
  return table_->get(key);
}

std::optional<TableReader> TableReader::optional_table(std::string_view key) {
  const toml::node* node = take(key);
  if (node == nullptr) return std::nullopt;
  if (!node->is_table()) {
    report(key, "must be a table, not " + std::string(type_name(*node)));
    return std::nullopt;
  }
  return TableReader(node->as_table(), key_path(key), document_);
}

std::optional<TableReader> TableReader::required_table(std::string_view key) {
  if (!has(key)) {
    report_at(line(), key, "required table is missing");
    read_keys_.emplace(key);
    return std::nullopt;
  }
  return optional_table(key);
}

std::vector<TableReader> TableReader::table_array(std::string_view key) {
  std::vector<TableReader> tables;
  const toml::node* node = take(key);
  if (node == nullptr) return tables;
  if (!node->is_array_of_tables()) {
    report(key, "must be an array of tables ([[" + key_path(key) + "]])");
    return tables;
  }
  const toml::array& array = *node->as_array();
  for (std::size_t index = 0; index < array.size(); ++index) {
    tables.push_back(TableReader(array.get(index)->as_table(),
                                 key_path(key) + "[" + std::to_string(index) + "]", document_));
  }
  return tables;
}

std::vector<TableReader> TableReader::table_or_array(std::string_view key) {
  const toml::node* node = table_->get(key);
  if (node != nullptr && node->is_table()) {
    std::vector<TableReader> one;
    if (std::optional<TableReader> table = optional_table(key)) one.push_back(std::move(*table));
    return one;
  }
  if (node == nullptr || node->is_array_of_tables()) return table_array(key);
  report(key, "must be a table ([" + key_path(key) + "]) or an array of tables ([[" +
                  key_path(key) + "]])");
  take(key);
  return {};
}

std::optional<double> TableReader::read_number(std::string_view key, const NumberRange& range) {
  const toml::node* node = take(key);
  if (node == nullptr) return std::nullopt;
  if (!node->is_number()) {
    report(key, "must be a number, not " + std::string(type_name(*node)));
    return std::nullopt;
  }
  const double value = node->value<double>().value_or(std::nan(""));
  if (!std::isfinite(value)) {
    report(key, "must be a finite number");
    return std::nullopt;
  }
  if (!range.contains(value)) {
    report(key, "must be " + range.describe() + " (got " + format_number(value) + ")");
    return std::nullopt;
  }
  return value;
}

double TableReader::required_number(std::string_view key, const NumberRange& range) {
  if (!has(key)) {
    report_at(line(), key, "required key is missing");
    read_keys_.emplace(key);
    return range.min;
  }
  return read_number(key, range).value_or(range.min);
}

double TableReader::number_or(std::string_view key, double default_value,
                              const NumberRange& range) {
  return read_number(key, range).value_or(default_value);
}

std::optional<double> TableReader::optional_number(std::string_view key, const NumberRange& range) {
  return read_number(key, range);
}

long long TableReader::integer_or(std::string_view key, long long default_value, long long min,
                                  long long max) {
  const toml::node* node = take(key);
  if (node == nullptr) return default_value;
  if (!node->is_integer()) {
    report(key, "must be a whole number, not " + std::string(type_name(*node)));
    return default_value;
  }
  const long long value = node->value<long long>().value_or(default_value);
  if (value < min || value > max) {
    report(key, "must be at least " + std::to_string(min) + " and at most " + std::to_string(max) +
                    " (got " + std::to_string(value) + ")");
    return default_value;
  }
  return value;
}

long long TableReader::required_integer(std::string_view key, long long min, long long max) {
  if (!has(key)) {
    report_at(line(), key, "required key is missing");
    read_keys_.emplace(key);
    return min;
  }
  return integer_or(key, min, min, max);
}

bool TableReader::boolean_or(std::string_view key, bool default_value) {
  const toml::node* node = take(key);
  if (node == nullptr) return default_value;
  if (!node->is_boolean()) {
    report(key, "must be true or false, not " + std::string(type_name(*node)));
    return default_value;
  }
  return node->value<bool>().value_or(default_value);
}

std::string TableReader::string_or(std::string_view key, std::string default_value) {
  const toml::node* node = take(key);
  if (node == nullptr) return default_value;
  if (!node->is_string()) {
    report(key, "must be a string, not " + std::string(type_name(*node)));
    return default_value;
  }
  return node->value<std::string>().value_or(default_value);
}

std::vector<std::string> TableReader::strings_or(std::string_view key,
                                                 std::vector<std::string> default_value) {
  const toml::node* node = take(key);
  if (node == nullptr) return default_value;
  if (!node->is_array()) {
    report(key, "must be an array of strings, not " + std::string(type_name(*node)));
    return default_value;
  }
  std::vector<std::string> values;
  bool all_valid = true;
  const toml::array& array = *node->as_array();
  for (std::size_t index = 0; index < array.size(); ++index) {
    const toml::node& element = *array.get(index);
    if (!element.is_string()) {
      const int element_line = line_of_node(element) > 0 ? line_of_node(element) : line_of(key);
      report_at(element_line, key,
                "element " + std::to_string(index + 1) + " must be a string, not " +
                    std::string(type_name(element)));
      all_valid = false;
      continue;
    }
    values.push_back(element.value<std::string>().value_or(std::string()));
  }
  return all_valid ? values : default_value;
}

std::string TableReader::required_string(std::string_view key) {
  if (!has(key)) {
    report_at(line(), key, "required key is missing");
    read_keys_.emplace(key);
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
  report(key, "must be one of " + choices + " (got \"" + value + "\")");
  return default_value;
}

std::optional<std::vector<double>> TableReader::read_numbers(std::string_view key,
                                                             std::size_t exact_size,
                                                             const NumberRange& range) {
  const toml::node* node = take(key);
  if (node == nullptr) return std::nullopt;
  if (!node->is_array()) {
    report(key, "must be an array of numbers, not " + std::string(type_name(*node)));
    return std::nullopt;
  }
  const toml::array& array = *node->as_array();
  if (exact_size != 0 && array.size() != exact_size) {
    report(key, "must have exactly " + std::to_string(exact_size) + " numbers (got " +
                    std::to_string(array.size()) + ")");
    return std::nullopt;
  }
  if (array.empty()) {
    report(key, "must not be empty");
    return std::nullopt;
  }
  std::vector<double> values;
  values.reserve(array.size());
  bool all_valid = true;
  for (std::size_t index = 0; index < array.size(); ++index) {
    const toml::node& element = *array.get(index);
    const std::string element_name = "element " + std::to_string(index + 1);
    const int element_line = line_of_node(element) > 0 ? line_of_node(element) : line_of(key);
    if (!element.is_number()) {
      report_at(element_line, key,
                element_name + " must be a number, not " + std::string(type_name(element)));
      all_valid = false;
      continue;
    }
    const double value = element.value<double>().value_or(std::nan(""));
    if (!std::isfinite(value)) {
      report_at(element_line, key, element_name + " must be a finite number");
      all_valid = false;
    } else if (!range.contains(value)) {
      report_at(
          element_line, key,
          element_name + " must be " + range.describe() + " (got " + format_number(value) + ")");
      all_valid = false;
    }
    values.push_back(value);
  }
  if (!all_valid) return std::nullopt;
  return values;
}

std::vector<double> TableReader::required_numbers(std::string_view key, std::size_t exact_size,
                                                  const NumberRange& range) {
  if (!has(key)) {
    report_at(line(), key, "required key is missing");
    read_keys_.emplace(key);
    return {};
  }
  return read_numbers(key, exact_size, range).value_or(std::vector<double>{});
}

std::vector<double> TableReader::numbers_or(std::string_view key, std::vector<double> default_value,
                                            std::size_t exact_size, const NumberRange& range) {
  return read_numbers(key, exact_size, range).value_or(std::move(default_value));
}

void TableReader::reject_unknown_keys() {
  for (auto&& [key, node] : *table_) {
    if (read_keys_.contains(key.str())) continue;
    const int key_line = key.source().begin.line > 0 ? static_cast<int>(key.source().begin.line)
                                                     : line_of_node(node);
    report_at(key_line > 0 ? key_line : line(), key.str(),
              node.is_table() ? "unknown table" : "unknown key");
  }
}

}  // namespace firetrack::config
