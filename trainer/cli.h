// What every program does with its command line and its errors: --help prints and exits
// 0, a bad option and any failure print one "error: ..." line and exit 1.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <optional>

namespace ptn {

// Parses argv into `app`; returns the exit status when the program should stop here.
inline std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return std::nullopt;
}

// Runs `body` (returning the exit status) and turns any exception into one error line.
template <class Body>
int run_reporting_errors(Body&& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}

}  // namespace ptn
