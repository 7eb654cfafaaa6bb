#pragma once
// The commissioning subcommands register themselves here, each from its own
// file (`*_command.cpp`), so that main.cpp needs no line per command.

#include <CLI/CLI.hpp>
#include <memory>
#include <vector>

namespace firetrack::tools {

class Subcommand {
 public:
  virtual ~Subcommand() = default;
  // Declares the subcommand and its options on `app`; returns it.
  virtual CLI::App* add(CLI::App& app) = 0;
  // Runs it once it was the one parsed; returns the exit status (0 done, 2
  // bad arguments or input, with the reason on stderr).
  virtual int run() = 0;
};

std::vector<std::unique_ptr<Subcommand>>& registered_subcommands();

// `static RegisterSubcommand<MyCommand> registered;` in the command's file.
template <typename Command>
struct RegisterSubcommand {
  RegisterSubcommand() { registered_subcommands().push_back(std::make_unique<Command>()); }
};

}  // namespace firetrack::tools
