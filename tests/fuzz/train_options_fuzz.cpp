// ptn-train's options as JSON, as --resume reads them back from a checkpoint's metadata
// ("ptn.train_options"): parsed, validated, and turned into the loss weights and views.
// nlohmann::json::exception (malformed JSON, a missing key, a wrong type) and
// std::invalid_argument (a bad setting) are fine, anything else is a bug.
#include <string>

#include "fuzz_check.h"
#include "trainer/run/options.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using ptn::run::TrainOptions;
  try {
    const TrainOptions o = TrainOptions::from_json(nlohmann::json::parse(data, data + size));
    // What was read must be stored again unchanged, as every checkpoint of a run does.
    PTN_FUZZ_CHECK(TrainOptions::from_json(o.to_json()).to_json() == o.to_json());
    o.validate();
    o.lambdas();
    ptn::run::view_subset(o.views, 24, 15.0);
  } catch (const nlohmann::json::exception&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
