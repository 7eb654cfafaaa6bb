// One source of truth per configuration key: every key of the example
// files is described exactly once, what their comments say of a key
// (required, its default, its range) is what its descriptor says, and the
// docs list every key (docs/configuration.md is the descriptors' own
// Markdown, word for word).

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "firetrack/app/config/config.hpp"
#include "firetrack/sim/scenario.hpp"

namespace {

using firetrack::config::KeyInfo;
using firetrack::config::KeyKind;
using firetrack::config::NumberRange;
using firetrack::config::SectionInfo;

const std::filesystem::path kSource(FIRETRACK_SOURCE_DIR);

std::string file_text(const std::filesystem::path& path) {
  std::ifstream file(path);
  EXPECT_TRUE(file.good()) << path;
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

// Every section by its dotted path, every key by its name: a second
// descriptor of either fails the test that builds it.
struct Described {
  std::map<std::string, const SectionInfo*> sections;
  std::vector<SectionInfo> all = firetrack::app::config_sections();

  Described() {
    for (const SectionInfo& section : all) sections.emplace(section.path, &section);
  }

  const KeyInfo* find(const std::string& table, const std::string& key) const {
    const auto section = sections.find(table);
    if (section == sections.end()) return nullptr;
    for (const KeyInfo& info : section->second->keys) {
      if (info.key == key) return &info;
    }
    return nullptr;
  }
};

// A TOML value as the descriptors write a default (toml_text).
std::string text_of(const toml::node& node) {
  if (const auto* integer = node.as_integer()) return std::to_string(integer->get());
  if (const auto* number = node.as_floating_point()) return NumberRange::format(number->get());
  if (const auto* flag = node.as_boolean()) return flag->get() ? "true" : "false";
  if (const auto* text = node.as_string()) return "\"" + text->get() + "\"";
  if (const auto* array = node.as_array()) {
    std::string joined = "[";
    for (std::size_t index = 0; index < array->size(); ++index) {
      joined += (index == 0 ? "" : ", ") + text_of(*array->get(index));
    }
    return joined + "]";
  }
  return "?";
}

// Every key that is not a table: (table path, key, value).
struct FileKey {
  std::string table;
  std::string key;
  const toml::node* value;
};

void collect(const toml::table& table, const std::string& path, std::vector<FileKey>& keys) {
  for (const auto& [key, node] : table) {
    const std::string name(key.str());
    const std::string below = path.empty() ? name : path + "." + name;
    if (const toml::table* sub = node.as_table()) {
      collect(*sub, below, keys);
    } else if (const toml::array* array = node.as_array(); array && array->is_array_of_tables()) {
      for (const toml::node& element : *array) collect(*element.as_table(), below, keys);
    } else {
      keys.push_back({path, name, &node});
    }
  }
}

TEST(ConfigKeys, EverySectionAndKeyIsDescribedOnce) {
  const Described described;
  std::set<std::string> paths;
  std::size_t keys = 0;
  for (const SectionInfo& section : described.all) {
    EXPECT_TRUE(paths.insert(section.path).second)
        << "two descriptions of [" << section.path << "]";
    std::set<std::string> names;
    for (const KeyInfo& info : section.keys) {
      EXPECT_TRUE(names.insert(info.key).second)
          << "two descriptors of " << section.path << "." << info.key;
      EXPECT_FALSE(info.doc.empty()) << section.path << "." << info.key << " has no doc";
      ++keys;
    }
  }
  // Every table of both files, its keys and their shapes: see the next test.
  EXPECT_GT(keys, 300u);
}

TEST(ConfigKeys, EveryDefaultIsInItsRange) {
  const Described described;
  for (const SectionInfo& section : described.all) {
    for (const KeyInfo& info : section.keys) {
      if (info.default_text.empty() || !info.range) continue;
      const toml::table parsed = toml::parse("value = " + info.default_text);
      const toml::node& value = *parsed.get("value");
      const auto check = [&](const toml::node& number) {
        const double as_double = number.value<double>().value_or(std::nan(""));
        EXPECT_TRUE(info.range->contains(as_double))
            << section.path << "." << info.key << " = " << info.default_text << " is not "
            << info.range->describe();
      };
      if (const toml::array* array = value.as_array()) {
        for (const toml::node& element : *array) check(element);
      } else {
        check(value);
      }
    }
  }
}

// The comment block right above a key (the comment lines, and the key
// lines that share it), and the inline comment on the key's own line.
struct CommentedKey {
  std::string table;
  std::string key;
  std::string block;     // the comment lines above, joined
  std::size_t keys = 0;  // keys that share the block
  std::string inline_comment;
  bool table_shows_defaults = false;
  int line = 0;
};

std::vector<CommentedKey> commented_keys(const std::string& text) {
  std::vector<CommentedKey> keys;
  std::istringstream lines(text);
  std::string line;
  std::string table;
  std::string block;
  std::vector<std::size_t> block_keys;
  std::set<std::string> default_tables;
  bool block_open = false;  // keys follow the block
  int number = 0;
  const auto shows_defaults = [&default_tables](const std::string& path) {
    for (const std::string& parent : default_tables) {
      if (path == parent || path.rfind(parent + ".", 0) == 0) return true;
    }
    return false;
  };
  while (std::getline(lines, line)) {
    ++number;
    const std::size_t first = line.find_first_not_of(' ');
    if (first == std::string::npos) {
      block.clear();
      block_open = false;
      continue;
    }
    if (line[first] == '#') {
      if (block_open) {
        block.clear();
        block_open = false;
      }
      block += line.substr(first + 1) + " ";
      continue;
    }
    if (line[first] == '[') {
      table = line.substr(line.find_first_not_of('[', first));
      table = table.substr(0, table.find(']'));
      if (block.find("the values shown are the defaults") != std::string::npos) {
        default_tables.insert(table);
      }
      block.clear();
      block_open = false;
      continue;
    }
    const std::size_t equals = line.find('=');
    if (equals == std::string::npos) continue;
    CommentedKey key;
    key.table = table;
    key.key = line.substr(first, line.find_first_of(" =", first) - first);
    key.block = block;
    key.line = number;
    key.table_shows_defaults = shows_defaults(table);
    const std::size_t hash = line.find('#', equals);
    if (hash != std::string::npos) key.inline_comment = line.substr(hash + 1);
    if (!block_open) block_keys.clear();
    block_open = true;
    block_keys.push_back(keys.size());
    keys.push_back(key);
    for (const std::size_t index : block_keys) keys[index].keys = block_keys.size();
  }
  return keys;
}

// "(default X)": X as TOML writes it, or empty.
std::string stated_default(const std::string& comment) {
  const std::size_t at = comment.find("(default ");
  if (at == std::string::npos) return {};
  const std::string rest = comment.substr(at + 9);
  std::size_t end = 0;
  if (rest.front() == '[') {
    end = rest.find(']') + 1;
  } else if (rest.front() == '"') {
    end = rest.find('"', 1) + 1;
  } else {
    end = rest.find_first_of(",)");
  }
  const toml::table parsed = toml::parse("value = " + rest.substr(0, end));
  return text_of(*parsed.get("value"));
}

void check_file(const std::string& name) {
  const Described described;
  const std::string text = file_text(kSource / "config" / name);
  const toml::table parsed = toml::parse(text, name);

  // Every key of the file is described, under its own table.
  std::vector<FileKey> keys;
  collect(parsed, "", keys);
  std::map<std::string, const toml::node*> values;
  for (const FileKey& key : keys) {
    EXPECT_NE(described.find(key.table, key.key), nullptr)
        << name << ": " << key.table << "." << key.key << " has no descriptor";
    values[key.table + "." + key.key] = key.value;
  }

  const std::regex range(R"((-?\d+(?:\.\d+)?) to (-?\d+(?:\.\d+)?)(?=[.,;)]|$))");
  for (const CommentedKey& key : commented_keys(text)) {
    const KeyInfo* info = described.find(key.table, key.key);
    if (info == nullptr) continue;  // reported above
    const std::string where =
        name + ":" + std::to_string(key.line) + ": " + key.table + "." + key.key;
    const std::string comment = key.block + " " + key.inline_comment;
    if (comment.find("(required)") != std::string::npos) {
      EXPECT_TRUE(info->required) << where << ": the comment says required, the descriptor not";
    }
    // A statement about one key only where its comment is its own.
    const std::string own = key.keys == 1 ? comment : key.inline_comment;
    if (const std::string stated = stated_default(own); !stated.empty()) {
      EXPECT_EQ(stated, info->default_text) << where << ": the comment's default";
    }
    std::smatch bounds;
    if (info->range && std::regex_search(own, bounds, range)) {
      EXPECT_DOUBLE_EQ(std::stod(bounds[1]), info->range->min) << where << ": " << bounds[0];
      EXPECT_DOUBLE_EQ(std::stod(bounds[2]), info->range->max) << where << ": " << bounds[0];
    }
    // Where the table shows its defaults, a value that is not one says so
    // (a required key, or one in one form of the camera, has none).
    if (key.table_shows_defaults && !info->default_text.empty() && stated_default(own).empty()) {
      const toml::node* value = values[key.table + "." + key.key];
      ASSERT_NE(value, nullptr) << where;
      EXPECT_EQ(text_of(*value), info->default_text)
          << where << ": the table shows the defaults, and this is not the descriptor's";
    }
  }
}

TEST(ConfigKeys, TheExampleForRealHardwareMatchesTheDescriptors) { check_file("firetrack.toml"); }

TEST(ConfigKeys, TheSimulatorsConfigurationMatchesTheDescriptors) { check_file("sim.toml"); }

// The keys that Markdown tables name: every `key` in a row's first cell
// ("| `travel_min_deg`, `travel_max_deg` | ...").
std::set<std::string> table_keys(const std::string& text) {
  std::set<std::string> keys;
  const std::regex name("`([a-z0-9_]+)`");
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind("| ", 0) != 0) continue;
    const std::string first_cell = line.substr(2, line.find(" |", 1) - 2);
    for (auto found = std::sregex_iterator(first_cell.begin(), first_cell.end(), name);
         found != std::sregex_iterator(); ++found) {
      keys.insert((*found)[1]);
    }
  }
  return keys;
}

TEST(ConfigKeys, TheDocsNameEveryKey) {
  const Described described;
  std::map<std::string, std::set<std::string>> docs;
  for (const SectionInfo& section : described.all) {
    ASSERT_FALSE(section.doc_file.empty()) << section.path;
    if (!docs.contains(section.doc_file)) {
      docs[section.doc_file] = table_keys(file_text(kSource / section.doc_file));
    }
    for (const KeyInfo& info : section.keys) {
      if (info.kind == KeyKind::retired) continue;
      EXPECT_TRUE(docs[section.doc_file].contains(info.key))
          << section.doc_file << " has no table row for " << section.path << "." << info.key;
    }
  }
}

TEST(ConfigKeys, TheReferenceIsTheDescriptorsOwnMarkdown) {
  const std::string text = file_text(kSource / "docs" / "configuration.md");
  const std::string marker = "<!-- generated by firetrack-calibrate config-keys -->\n";
  const std::size_t at = text.find(marker);
  ASSERT_NE(at, std::string::npos) << "docs/configuration.md lost its marker";
  std::istringstream written(text.substr(at + marker.size()));
  std::istringstream generated(
      firetrack::config::markdown_reference(firetrack::app::config_sections()));
  std::string written_line;
  std::string generated_line;
  int line = 0;
  while (true) {
    const bool more_written = static_cast<bool>(std::getline(written, written_line));
    const bool more_generated = static_cast<bool>(std::getline(generated, generated_line));
    ++line;
    if (!more_written && !more_generated) break;
    ASSERT_EQ(more_written ? written_line : "(the end)",
              more_generated ? generated_line : "(the end)")
        << "generated line " << line
        << " differs: regenerate it with build/release/bin/firetrack-calibrate config-keys";
  }
}

// The scenario files' plain tables are read by descriptors too (the
// others by hand, their keys depending on the kind): every key of them in
// scenarios/ is described, and docs/simulator.md lists each.
TEST(ScenarioKeys, EveryPlainKeyIsDescribedAndDocumented) {
  const std::vector<SectionInfo> sections = firetrack::sim::scenario_sections();
  const std::set<std::string> documented = table_keys(file_text(kSource / "docs" / "simulator.md"));
  std::map<std::string, std::set<std::string>> described;
  for (const SectionInfo& section : sections) {
    for (const KeyInfo& info : section.keys) {
      described[section.path].insert(info.key);
      EXPECT_TRUE(documented.contains(info.key))
          << "docs/simulator.md has no table row for " << section.path << "." << info.key;
    }
  }
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kSource / "scenarios")) {
    if (entry.path().extension() != ".toml") continue;
    ++files;
    std::vector<FileKey> keys;
    collect(toml::parse_file(entry.path().string()), "", keys);
    for (const FileKey& key : keys) {
      if (!described.contains(key.table)) continue;  // a table read by hand
      EXPECT_TRUE(described[key.table].contains(key.key))
          << entry.path().filename() << ": " << key.table << "." << key.key << " has no descriptor";
    }
  }
  EXPECT_GT(files, 0u);
}

}  // namespace
