// Sub-commands of the `semap` program. Each lives in its own file and registers itself with
// SEMAP_COMMAND, so adding one touches no central list.
#pragma once

#include <functional>
#include <span>
#include <string>
#include <vector>

namespace semap::cli {

struct Command {
  std::string name;
  std::string summary;  // one line for `semap --help`
  std::function<int(std::span<const std::string>)> run;
};

std::vector<Command>& commands();

struct Registrar {
  Registrar(std::string name, std::string summary, std::function<int(std::span<const std::string>)> run) {
    commands().push_back({std::move(name), std::move(summary), std::move(run)});
  }
};

}  // namespace semap::cli

#define SEMAP_COMMAND(ident, name, summary, fn) \
  static const ::semap::cli::Registrar semap_command_##ident{name, summary, fn}
