#include "markdown_examples.hpp"

#include <algorithm>
#include <fstream>
#include <stdexcept>

namespace firetrack::docs_testing {
namespace {

bool starts_with(const std::string& text, const std::string& prefix) {
  return text.rfind(prefix, 0) == 0;
}

// The mark in "<!-- example: MARK -->", or empty.
std::string mark_of(const std::string& line) {
  const std::string text = trimmed(line);
  const std::string open = "<!-- example:";
  const std::string close = "-->";
  if (!starts_with(text, open) || text.size() < open.size() + close.size() ||
      text.compare(text.size() - close.size(), close.size(), close) != 0) {
    return {};
  }
  return trimmed(text.substr(open.size(), text.size() - open.size() - close.size()));
}

void add_inline_code(const std::string& line, int number, const std::filesystem::path& file,
                     std::vector<InlineCode>& spans) {
  std::size_t at = 0;
  while ((at = line.find('`', at)) != std::string::npos) {
    const std::size_t end = line.find('`', at + 1);
    if (end == std::string::npos) return;
    spans.push_back({file, number, line.substr(at + 1, end - at - 1)});
    at = end + 1;
  }
}

}  // namespace

std::string trimmed(std::string text) {
  const auto space = [](unsigned char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!text.empty() && space(static_cast<unsigned char>(text.back()))) text.pop_back();
  std::size_t first = 0;
  while (first < text.size() && space(static_cast<unsigned char>(text[first]))) ++first;
  return text.substr(first);
}

std::string CodeBlock::where() const { return file.string() + ":" + std::to_string(line); }

MarkdownPage read_markdown(const std::filesystem::path& path,
                           const std::filesystem::path& shown_as) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + ": cannot be read");
  MarkdownPage page;
  std::string line;
  std::string last_text_line;  // the last non-blank line outside a block
  int number = 0;
  CodeBlock* open = nullptr;
  while (std::getline(in, line)) {
    ++number;
    if (open) {
      if (starts_with(trimmed(line), "```")) {
        open = nullptr;
        last_text_line.clear();
      } else {
        open->text += line + '\n';
      }
      continue;
    }
    if (starts_with(line, "```")) {
      CodeBlock block;
      block.file = shown_as;
      block.line = number;
      block.language = trimmed(line.substr(3));
      block.mark = mark_of(last_text_line);
      page.blocks.push_back(std::move(block));
      open = &page.blocks.back();
      continue;
    }
    if (!trimmed(line).empty()) last_text_line = line;
    add_inline_code(line, number, shown_as, page.inline_code);
  }
  if (open) throw std::runtime_error(open->where() + ": the code block is never closed");
  return page;
}

std::vector<MarkdownPage> read_every_page(const std::filesystem::path& source_dir) {
  std::vector<std::filesystem::path> names{"README.md"};
  std::vector<std::filesystem::path> docs;
  for (const auto& entry : std::filesystem::directory_iterator(source_dir / "docs")) {
    if (entry.path().extension() == ".md") {
      docs.push_back(std::filesystem::path("docs") / entry.path().filename());
    }
  }
  std::sort(docs.begin(), docs.end());
  names.insert(names.end(), docs.begin(), docs.end());
  std::vector<MarkdownPage> pages;
  for (const auto& name : names) pages.push_back(read_markdown(source_dir / name, name));
  return pages;
}

}  // namespace firetrack::docs_testing
