// The crackmesh command's subcommands. Each add_* registers a CLI11 subcommand whose
// callback sets `run` to the work to do; main() runs it and turns errors into messages.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace crackmesh::app {

using Command = std::function<int()>;  // returns the exit code

void add_quality(CLI::App& app, Command& run);
void add_convert(CLI::App& app, Command& run);
void add_validate(CLI::App& app, Command& run);
void add_volume(CLI::App& app, Command& run);
void add_improve(CLI::App& app, Command& run);
void add_info(CLI::App& app, Command& run);
void add_surface(CLI::App& app, Command& run);
void add_run(CLI::App& app, Command& run);

}  // namespace crackmesh::app
