// `firetrack-calibrate config-keys`: every key of the configuration file,
// table by table, as Markdown: type, range, default, unit and what it is,
// from the descriptors the reader reads by. docs/configuration.md is its
// output; a test holds the two together.

#include <iostream>

#include "firetrack/app/config/config.hpp"
#include "subcommand_registry.hpp"

namespace firetrack::tools {
namespace {

class ConfigKeysCommand : public Subcommand {
 public:
  CLI::App* add(CLI::App& app) override {
    return app.add_subcommand("config-keys",
                              "every configuration key with its type, range, default and doc, "
                              "as Markdown (not JSON): docs/configuration.md");
  }

  int run() override {
    std::cout << config::markdown_reference(app::config_sections());
    return 0;
  }
};

const RegisterSubcommand<ConfigKeysCommand> registered;

}  // namespace
}  // namespace firetrack::tools
