#include "firetrack/config/read_keys.hpp"

#include <cmath>

namespace firetrack::config {

namespace keys_detail {

std::optional<KeyValue> read_value(TableReader& table, const KeyInfo& info,
                                   const std::filesystem::path& folder) {
  if (info.kind == KeyKind::retired) {
    table.reject_retired_key(info.key, info.doc);
    return std::nullopt;
  }
  if (!table.has(info.key)) {
    if (info.required) table.report(info.key, "required key is missing");
    return std::nullopt;
  }
  const NumberRange any{-1e300, 1e300};
  const NumberRange& range = info.range ? *info.range : any;
  switch (info.kind) {
    case KeyKind::number:
      if (auto read = table.optional_number(info.key, range)) return KeyValue(*read);
      return std::nullopt;
    case KeyKind::integer:
      if (auto read = table.optional_integer(info.key, static_cast<long long>(range.min),
                                             static_cast<long long>(range.max))) {
        return KeyValue(*read);
      }
      return std::nullopt;
    case KeyKind::boolean:
      if (auto read = table.optional_boolean(info.key)) return KeyValue(*read);
      return std::nullopt;
    case KeyKind::text:
      if (auto read = table.optional_string(info.key)) return KeyValue(std::move(*read));
      return std::nullopt;
    case KeyKind::path: {
      std::optional<std::string> read = table.optional_string(info.key);
      if (!read) return std::nullopt;
      if (read->empty()) {
        table.report(info.key, "must not be empty");
        return std::nullopt;
      }
      const std::filesystem::path written(*read);
      if (written.is_relative() && !folder.empty()) return KeyValue((folder / written).string());
      return KeyValue(std::move(*read));
    }
    case KeyKind::choice: {
      std::optional<std::string> read = table.optional_string(info.key);
      if (!read) return std::nullopt;
      KeyValue value(std::move(*read));
      if (std::string problem = value_problem(info, value); !problem.empty()) {
        table.report(info.key, std::move(problem));
        return std::nullopt;
      }
      return value;
    }
    case KeyKind::numbers: {
      std::optional<std::vector<double>> read = table.optional_numbers(info.key, info.size, range);
      if (!read) return std::nullopt;
      bool whole = true;
      for (std::size_t index = 0; info.whole_numbers && index < read->size(); ++index) {
        const double value = (*read)[index];
        if (value == std::floor(value)) continue;
        table.report(info.key, "element " + std::to_string(index + 1) +
                                   " must be a whole number (got " + NumberRange::format(value) +
                                   ")");
        whole = false;
      }
      if (!whole) return std::nullopt;
      return KeyValue(std::move(*read));
    }
    case KeyKind::texts:
      if (auto read = table.optional_strings(info.key)) return KeyValue(std::move(*read));
      return std::nullopt;
    case KeyKind::retired:
      break;
  }
  return std::nullopt;
}

}  // namespace keys_detail

TableReader* OpenedTables::find(std::string_view path) {
  if (path.empty()) return &root_;
  for (auto& [opened_path, reader] : opened_) {
    if (opened_path == path) return &reader;
  }
  return nullptr;
}

TableReader* OpenedTables::open(const std::string& path, bool required) {
  if (TableReader* already = find(path)) return already;
  const std::size_t dot = path.rfind('.');
  const std::string parent_path = dot == std::string::npos ? "" : path.substr(0, dot);
  const std::string key = dot == std::string::npos ? path : path.substr(dot + 1);
  TableReader* parent = find(parent_path);
  if (parent == nullptr && !parent_path.empty()) parent = open(parent_path, false);
  if (parent == nullptr) return nullptr;
  std::optional<TableReader> table =
      required ? parent->required_table(key) : parent->optional_table(key);
  if (!table) return nullptr;
  opened_.emplace_back(path, std::move(*table));
  return &opened_.back().second;
}

void OpenedTables::reject_unknown_keys() {
  for (auto& [path, reader] : opened_) reader.reject_unknown_keys();
}

void report_problems(TableReader& table, const std::vector<KeyProblem>& problems) {
  // Decided before any is reported, so that several problems at one key
  // (two bad entries of a list) are all reported.
  std::vector<bool> echoes;
  echoes.reserve(problems.size());
  for (const KeyProblem& problem : problems) {
    echoes.push_back(!problem.key.empty() && table.has_issue(problem.key));
  }
  for (std::size_t index = 0; index < problems.size(); ++index) {
    if (!echoes[index]) table.report(problems[index].key, problems[index].message);
  }
}

}  // namespace firetrack::config
