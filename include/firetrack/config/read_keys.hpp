#pragma once
// The one reader of a table's plain keys: each key by its descriptor
// (config_keys.hpp), into the struct given. A key that is absent leaves the
// struct's value, its default; a key that is wrong is reported (file:line:
// key: what is wrong) and leaves it too. Unknown keys are left for the
// caller's reject_unknown_keys(), once it has read its sub-tables.

#include <deque>
#include <filesystem>

#include "firetrack/config/config_keys.hpp"
#include "firetrack/config/toml_reader.hpp"

namespace firetrack::config {

namespace keys_detail {

std::optional<KeyValue> read_value(TableReader& table, const KeyInfo& info,
                                   const std::filesystem::path& folder);

}  // namespace keys_detail

// `folder` anchors relative paths (KeyKind::path): the configuration
// file's folder.
template <typename Struct>
void read_keys(TableReader& table, const Keys<Struct>& keys, Struct& value,
               const std::filesystem::path& folder = {}) {
  for (const Key<Struct>& key : keys) {
    if (std::optional<KeyValue> read = keys_detail::read_value(table, key.info, folder)) {
      key.set(value, *read);
    }
  }
}

// The tables of a document read by their descriptors, kept open so that a
// section's reader can read its keys of special shape before the unknown
// keys are reported.
class OpenedTables {
 public:
  explicit OpenedTables(TableReader& root) : root_(root) {}
  // The table at a dotted path ("" the root), or nullptr where the file has
  // none (or it was wrong, and has been reported).
  TableReader* find(std::string_view path);
  // Opens the table at `path` below one already open (nullptr where it is
  // absent); a required one that is absent is reported.
  TableReader* open(const std::string& path, bool required);
  // Reports the unknown keys of every table opened below the root (the
  // root's are read_document's). Call once, last.
  void reject_unknown_keys();

 private:
  TableReader& root_;
  std::deque<std::pair<std::string, TableReader>> opened_;  // stable addresses
};

template <typename Root>
void read_tables(OpenedTables& opened, const Tables<Root>& tables, Root& value,
                 const std::filesystem::path& folder = {}) {
  for (const Table<Root>& table : tables) {
    if (TableReader* reader = opened.open(table.path, table.required)) {
      read_keys(*reader, table.keys, value, folder);
    }
  }
}

// A section whose keys are all plain: its tables read, then every unknown
// key of them and of `table` reported.
template <typename Struct>
void read_section(TableReader& table, const Tables<Struct>& tables, Struct& value,
                  const std::filesystem::path& folder = {}) {
  OpenedTables opened(table);
  read_tables(opened, tables, value, folder);
  opened.reject_unknown_keys();
  table.reject_unknown_keys();
}

// Problems found in values already read (the rules across keys), each at
// its key's line; none at a key that has a problem already (a value that
// was wrong, missing or of the wrong type, whose fallback would only echo
// it).
void report_problems(TableReader& table, const std::vector<KeyProblem>& problems);

}  // namespace firetrack::config
