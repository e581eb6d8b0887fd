// ptn-train's config file (--config-file, TOML or INI), read by CLI11 with the program's own
// options (trainer/run/train_cli.h) over the small preset, then checked as the trainer
// checks its options. CLI::Error (malformed, an unknown option, a value of the wrong type)
// and std::invalid_argument (a bad setting) are fine, anything else is a bug.
#include <sstream>
#include <string>

#include "fuzz_check.h"
#include "trainer/run/train_cli.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using ptn::run::TrainOptions;
  ptn::run::TrainCommandLine cl;
  PTN_FUZZ_CHECK(ptn::run::apply_preset("small", cl.options));
  CLI::App app;
  ptn::run::add_train_options(app, cl);
  std::istringstream file(std::string(reinterpret_cast<const char*>(data), size));
  try {
    app.parse_from_stream(file);
    const TrainOptions& o = cl.options;
    // The options are stored in every checkpoint and must read back unchanged.
    PTN_FUZZ_CHECK(TrainOptions::from_json(o.to_json()).to_json() == o.to_json());
    o.validate();
    o.lambdas();
    ptn::run::view_subset(o.views, 24, 15.0);
  } catch (const CLI::Error&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
