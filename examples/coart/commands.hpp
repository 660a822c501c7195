// The coart tool's subcommands: each file adds one to the CLI11 app and runs it.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>

namespace coart::tool {

/// A registered subcommand's action, run after parsing; returns the exit code.
using Action = std::function<int()>;

Action add_inspect(CLI::App& app);

}  // namespace coart::tool
