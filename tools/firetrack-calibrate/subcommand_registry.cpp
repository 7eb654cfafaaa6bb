#include "subcommand_registry.hpp"

namespace firetrack::tools {

std::vector<std::unique_ptr<Subcommand>>& registered_subcommands() {
  // A function-local static: filled by the registrars during static
  // initialisation, whatever their order.
  static std::vector<std::unique_ptr<Subcommand>> commands;
  return commands;
}

}  // namespace firetrack::tools
