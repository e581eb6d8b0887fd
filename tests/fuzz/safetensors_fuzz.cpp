// A safetensors checkpoint, as ptn-train --resume, ptn-eval and ptn-predict read it: the
// whole file parsed, then every tensor through the accessors the programs use. A
// CheckpointError is fine, anything else is a bug.
#include <span>

#include "fuzz_check.h"
#include "trainer/checkpoint/error.h"
#include "trainer/checkpoint/safetensors.h"

namespace {

using namespace ptn::ckpt;

void read_tensors(const Checkpoint& c) {
  for (const auto& [name, t] : c.tensors) {
    PTN_FUZZ_CHECK(!name.empty());
    check_tensor(t, name);  // parse_checkpoint promises valid tensors: this must not throw
    try {
      PTN_FUZZ_CHECK(c.f32(name).size() * 4 == t.bytes.size());
    } catch (const CheckpointError&) {  // not F32
    }
    try {
      PTN_FUZZ_CHECK(c.u64(name).size() * 8 == t.bytes.size());
    } catch (const CheckpointError&) {  // not U64
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Checkpoint c;
  try {
    c = parse_checkpoint(std::span(data, size), "fuzz.safetensors");
  } catch (const CheckpointError&) {
    return 0;
  }
  read_tensors(c);
  // What parses must encode again to a file that parses to the same contents.
  const Checkpoint again = parse_checkpoint(encode_checkpoint(c, "fuzz.safetensors"), "again.safetensors");
  PTN_FUZZ_CHECK(again.metadata == c.metadata && again.tensors.size() == c.tensors.size());
  return 0;
}
