#include "firetrack/config/config_keys.hpp"

#include <sstream>

namespace firetrack::config {

namespace {

std::string quoted(const std::string& text) { return "\"" + text + "\""; }

std::string one_of(const std::vector<std::string>& choices) {
  std::string text;
  for (const std::string& choice : choices) text += (text.empty() ? "" : ", ") + quoted(choice);
  return text;
}

std::string interval(const NumberRange& range) {
  return std::string(range.min_exclusive ? "(" : "[") + NumberRange::format(range.min) + ", " +
         NumberRange::format(range.max) + (range.max_exclusive ? ")" : "]");
}

std::string number_problem(const NumberRange& range, double value) {
  if (!std::isfinite(value)) return "must be a finite number";
  if (!range.contains(value)) {
    return "must be " + range.describe() + " (got " + NumberRange::format(value) + ")";
  }
  return {};
}

// A Markdown table cell: a pipe would end it.
std::string cell(const std::string& text) {
  std::string escaped;
  for (const char c : text) {
    if (c == '|') escaped += '\\';
    escaped += c;
  }
  return escaped;
}

}  // namespace

std::vector<std::string> as_lines(const std::vector<KeyProblem>& problems) {
  std::vector<std::string> lines;
  lines.reserve(problems.size());
  for (const KeyProblem& problem : problems) lines.push_back(problem.to_string());
  return lines;
}

std::vector<KeyProblem> prefixed(std::string_view prefix, std::vector<KeyProblem> problems) {
  for (KeyProblem& problem : problems) {
    problem.key =
        problem.key.empty() ? std::string(prefix) : std::string(prefix) + "." + problem.key;
  }
  return problems;
}

std::string toml_text(const KeyValue& value) {
  struct Writer {
    std::string operator()(double number) const { return NumberRange::format(number); }
    std::string operator()(long long number) const { return std::to_string(number); }
    std::string operator()(bool flag) const { return flag ? "true" : "false"; }
    std::string operator()(const std::string& text) const { return quoted(text); }
    std::string operator()(const std::vector<double>& numbers) const {
      std::string text = "[";
      for (std::size_t index = 0; index < numbers.size(); ++index) {
        text += (index == 0 ? "" : ", ") + NumberRange::format(numbers[index]);
      }
      return text + "]";
    }
    std::string operator()(const std::vector<std::string>& texts) const {
      std::string text = "[";
      for (std::size_t index = 0; index < texts.size(); ++index) {
        text += (index == 0 ? "" : ", ") + quoted(texts[index]);
      }
      return text + "]";
    }
  };
  return std::visit(Writer{}, value);
}

std::string value_problem(const KeyInfo& info, const KeyValue& value) {
  switch (info.kind) {
    case KeyKind::number:
      if (const double* number = std::get_if<double>(&value); number && info.range) {
        return number_problem(*info.range, *number);
      }
      return {};
    case KeyKind::integer:
      if (const long long* number = std::get_if<long long>(&value); number && info.range) {
        return number_problem(*info.range, static_cast<double>(*number));
      }
      return {};
    case KeyKind::choice:
      if (const std::string* text = std::get_if<std::string>(&value)) {
        for (const std::string& choice : info.choices) {
          if (choice == *text) return {};
        }
        return "must be one of " + one_of(info.choices) + " (got " + quoted(*text) + ")";
      }
      return {};
    case KeyKind::numbers: {
      const auto* numbers = std::get_if<std::vector<double>>(&value);
      if (numbers == nullptr) return {};
      if (info.size != 0 && numbers->size() != info.size) {
        return "must have exactly " + std::to_string(info.size) + " numbers (got " +
               std::to_string(numbers->size()) + ")";
      }
      for (std::size_t index = 0; info.range && index < numbers->size(); ++index) {
        const std::string problem = number_problem(*info.range, (*numbers)[index]);
        if (!problem.empty()) return "element " + std::to_string(index + 1) + " " + problem;
      }
      return {};
    }
    case KeyKind::path:
      if (const std::string* text = std::get_if<std::string>(&value); text && text->empty()) {
        return "must not be empty";
      }
      return {};
    case KeyKind::boolean:
    case KeyKind::text:
    case KeyKind::texts:
    case KeyKind::retired:
      return {};
  }
  return {};
}

std::string KeyInfo::type_text() const {
  switch (kind) {
    case KeyKind::number:
      return "number";
    case KeyKind::integer:
      return "integer";
    case KeyKind::boolean:
      return "true or false";
    case KeyKind::text:
      return "string";
    case KeyKind::path:
      return "path";
    case KeyKind::choice:
      return one_of(choices);
    case KeyKind::numbers:
      if (whole_numbers) return "whole numbers";
      return size == 0 ? "numbers" : std::to_string(size) + " numbers";
    case KeyKind::texts:
      return "strings";
    case KeyKind::retired:
      return "retired";
  }
  return {};
}

std::string KeyInfo::range_text() const {
  if (!range) return {};
  if (kind == KeyKind::integer) {
    return NumberRange::format(range->min) + " to " + NumberRange::format(range->max);
  }
  return interval(*range);
}

std::string markdown_reference(const std::vector<SectionInfo>& sections) {
  std::ostringstream text;
  for (std::size_t index = 0; index < sections.size(); ++index) {
    const SectionInfo& section = sections[index];
    if (index > 0) text << "\n";
    text << "### `[" << section.path << "]`\n\n";
    text << "| key | type | range | default | unit | what it is |\n";
    text << "| --- | --- | --- | --- | --- | --- |\n";
    for (const KeyInfo& key : section.keys) {
      const std::string fallback = key.required                   ? "required"
                                   : key.kind == KeyKind::retired ? ""
                                   : key.default_text.empty()     ? "none"
                                                                  : "`" + key.default_text + "`";
      text << "| `" << key.key << "` | " << cell(key.type_text()) << " | " << key.range_text()
           << " | " << cell(fallback) << " | " << cell(key.unit) << " | " << cell(key.doc)
           << " |\n";
    }
  }
  return text.str();
}

}  // namespace firetrack::config
