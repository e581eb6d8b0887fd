#include "trainer/checkpoint/dtype.h"

#include <array>

namespace ptn::ckpt {
namespace {

// `order` follows the reference library's Dtype enum (smallest alignment first), so that
// sorting by descending order and then by name reproduces its data layout: every tensor
// then starts at a multiple of its element size, as zero-copy readers need.
constexpr std::array<DtypeInfo, 11> kDtypes{{
    {"BOOL", 1, 0},
    {"U8", 1, 1},
    {"I8", 1, 2},
    {"F16", 2, 7},
    {"BF16", 2, 8},
    {"I32", 4, 9},
    {"U32", 4, 10},
    {"F32", 4, 11},
    {"F64", 8, 12},
    {"I64", 8, 13},
    {"U64", 8, 14},
}};

}  // namespace

const DtypeInfo* find_dtype(std::string_view name) {
  for (const DtypeInfo& d : kDtypes)
    if (d.name == name) return &d;
  return nullptr;
}

std::string known_dtypes() {
  std::string out;
  for (const DtypeInfo& d : kDtypes) {
    if (!out.empty()) out += ' ';
    out += d.name;
  }
  return out;
}

}  // namespace ptn::ckpt
