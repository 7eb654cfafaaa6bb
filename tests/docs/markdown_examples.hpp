#pragma once
// The examples a Markdown page shows, as the docs tests read them: fenced
// code blocks with their language, the line of their opening fence and the
// mark of docs/doc-examples.md that precedes them (an HTML comment
// `<!-- example: ... -->` on the last non-blank line before the fence),
// and inline code spans.

#include <filesystem>
#include <string>
#include <vector>

namespace firetrack::docs_testing {

struct CodeBlock {
  std::filesystem::path file;  // as given to read_markdown
  int line = 0;                // the opening fence's line, from 1
  std::string language;        // what follows the fence ("toml", "sh"; empty for none)
  std::string mark;            // the text after "example:", trimmed; empty where unmarked
  std::string text;            // the lines between the fences, each ending in '\n'
  // "docs/modbus.md:215", for failure messages.
  std::string where() const;
};

struct InlineCode {
  std::filesystem::path file;
  int line = 0;
  std::string text;  // between the backticks
};

struct MarkdownPage {
  std::vector<CodeBlock> blocks;
  std::vector<InlineCode> inline_code;  // outside code blocks
};

// `shown_as` names the file in messages (a path from the source tree).
MarkdownPage read_markdown(const std::filesystem::path& path,
                           const std::filesystem::path& shown_as);

// Every page the docs tests read: README.md and docs/*.md, in name order.
std::vector<MarkdownPage> read_every_page(const std::filesystem::path& source_dir);

std::string trimmed(std::string text);

}  // namespace firetrack::docs_testing
