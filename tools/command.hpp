#pragma once
/// \file command.hpp
/// The `mitl` subcommands. Each registers its options on the CLI11 app and returns the
/// callback that runs it; exit codes follow the README (0 ok, 1 negative answer, 2 bad input).
#include <CLI/CLI.hpp>
#include <functional>
#include <string>

#include "mitl/base/diagnostic.hpp"

namespace mitl::cli {

/// Thrown by commands to end with a given exit code after printing `message` on stderr.
struct Exit {
  int code;
  std::string message;
};

/// The exit code for bad input.
inline constexpr int kBadInput = 2;

/// Ends the command with exit code 2 and the formatted diagnostic.
[[noreturn]] inline void fail(const Diagnostic& d) { throw Exit{kBadInput, d.format()}; }
/// Ends the command with exit code 2 and `message`.
[[noreturn]] inline void fail(std::string message) { throw Exit{kBadInput, std::move(message)}; }

using Runner = std::function<int()>;

Runner add_check(CLI::App& app);
Runner add_plan(CLI::App& app);
Runner add_decompose(CLI::App& app);
Runner add_sim(CLI::App& app);
Runner add_launch(CLI::App& app);
Runner add_render(CLI::App& app);
Runner add_trace(CLI::App& app);
Runner add_replay(CLI::App& app);
Runner add_generate(CLI::App& app);
Runner add_experiment(CLI::App& app);
Runner add_task(CLI::App& app);  ///< runs mitl-operator (live tasks over DDS)
Runner add_planning_run(CLI::App& app);  ///< hidden: one run of a planning campaign (planning_study.hpp)

}  // namespace mitl::cli
