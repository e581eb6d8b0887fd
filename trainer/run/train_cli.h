// ptn-train's command line, shared by the program and by the fuzz target of its config file
// (tests/fuzz/train_config_fuzz.cpp), so that the fuzzer reads config files exactly as the
// program does.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>

#include "trainer/run/options.h"

namespace ptn::run {

struct TrainCommandLine {
  TrainOptions options;  // holds the preset's values before parsing: they are the defaults
  std::string preset = "small";
  std::filesystem::path out, resume;
  std::string device;
  bool validation = false, freeze = false;
  CLI::Option* steps = nullptr;  // to tell whether --steps was given
};

// Adds every option of ptn-train to `app`, writing into `cl`. Config files (--config-file,
// TOML or INI) take the same names; an unknown one is an error.
void add_train_options(CLI::App& app, TrainCommandLine& cl);

}  // namespace ptn::run
