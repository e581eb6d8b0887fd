// The reader's half of the safetensors format: every number is checked before it is used.
#include <algorithm>

#include <nlohmann/json.hpp>

#include "trainer/checkpoint/dtype.h"
#include "trainer/checkpoint/error.h"
#include "trainer/checkpoint/header_json.h"
#include "trainer/checkpoint/safetensors.h"
#include "trainer/checkpoint/text.h"

namespace ptn::ckpt {
namespace {

using nlohmann::json;

struct Entry {
  const std::string* name;
  const DtypeInfo* dtype;
  std::vector<std::uint64_t> shape;
  std::uint64_t begin, end;
};

// A short, ASCII-only rendering of a value for a message.
std::string brief(const json& v) {
  std::string s = v.dump(-1, ' ', /*ensure_ascii=*/true);
  if (s.size() > 40) s = s.substr(0, 40) + "...";
  return s;
}

// One tensor's entry; `data_size` bounds its offsets.
Entry parse_entry(const std::string& key, const json& v, std::uint64_t data_size, const std::string& file) {
  const std::string what = file + ": tensor " + quote_name(key);
  if (!v.is_object()) throw CheckpointError(what + ": entry is " + v.type_name() + ", expected an object");
  for (const auto& [field, _] : v.items())
    if (field != "dtype" && field != "shape" && field != "data_offsets")
      throw CheckpointError(what + ": unknown field " + quote_name(field));
  for (const char* field : {"dtype", "shape", "data_offsets"})
    if (!v.contains(field)) throw CheckpointError(what + ": no '" + field + "'");

  Entry e{&key, nullptr, {}, 0, 0};
  const json& dtype = v["dtype"];
  if (!dtype.is_string()) throw CheckpointError(what + ": dtype is " + dtype.type_name() + ", expected a string");
  e.dtype = find_dtype(dtype.get_ref<const std::string&>());
  if (e.dtype == nullptr)
    throw CheckpointError(what + ": unknown dtype " + quote_name(dtype.get_ref<const std::string&>()) +
                          " (known: " + known_dtypes() + ")");

  const json& shape = v["shape"];
  if (!shape.is_array()) throw CheckpointError(what + ": shape is " + shape.type_name() + ", expected an array");
  e.shape.reserve(shape.size());
  for (const json& d : shape) {
    if (!d.is_number_unsigned()) throw CheckpointError(what + ": shape has " + brief(d) + ", expected integers >= 0");
    e.shape.push_back(d.get<std::uint64_t>());
  }

  const json& offsets = v["data_offsets"];
  if (!offsets.is_array() || offsets.size() != 2 || !offsets[0].is_number_unsigned() ||
      !offsets[1].is_number_unsigned())
    throw CheckpointError(what + ": data_offsets is " + brief(offsets) + ", expected [begin, end] of integers >= 0");
  e.begin = offsets[0].get<std::uint64_t>();
  e.end = offsets[1].get<std::uint64_t>();
  // Built with append: GCC 12 warns falsely (-Wrestrict) about "[" + std::to_string(...).
  std::string range = "[";
  range.append(std::to_string(e.begin)).append(", ").append(std::to_string(e.end)).append("]");
  if (e.end < e.begin) throw CheckpointError(what + ": data_offsets " + range + " end before they begin");
  if (e.end > data_size)
    throw CheckpointError(what + ": data_offsets " + range + " run past the " + std::to_string(data_size) +
                          "-byte data section");

  const auto n = element_count(e.shape);
  if (!n || *n > UINT64_MAX / e.dtype->size)
    throw CheckpointError(what + ": shape " + shape_text(e.shape) + " overflows 64 bits");
  if (*n * e.dtype->size != e.end - e.begin)
    throw CheckpointError(what + ": shape " + shape_text(e.shape) + " of " + std::string(e.dtype->name) + " needs " +
                          std::to_string(*n * e.dtype->size) + " bytes, data_offsets " + range + " hold " +
                          std::to_string(e.end - e.begin));
  return e;
}

}  // namespace

Checkpoint parse_checkpoint(std::span<const std::uint8_t> bytes, const std::string& name) {
  const auto fail = [&](const std::string& problem) { return CheckpointError(name + ": " + problem); };
  if (bytes.size() < 8)
    throw fail("file is " + std::to_string(bytes.size()) + " bytes, too short for the 8-byte header length");
  std::uint64_t n = 0;
  for (int i = 7; i >= 0; --i) n = (n << 8) | bytes[static_cast<std::size_t>(i)];
  if (n > kMaxHeaderBytes)
    throw fail("header length " + std::to_string(n) + " exceeds the limit of " + std::to_string(kMaxHeaderBytes) +
               " bytes (not a safetensors file?)");
  if (n > bytes.size() - 8)
    throw fail("header length " + std::to_string(n) + " runs past the end of the " + std::to_string(bytes.size()) +
               "-byte file (truncated?)");
  if (n == 0 || bytes[8] != '{') throw fail("header does not start with '{' (not a safetensors file?)");

  const std::span<const std::uint8_t> header = bytes.subspan(8, static_cast<std::size_t>(n));
  const std::span<const std::uint8_t> data = bytes.subspan(8 + static_cast<std::size_t>(n));
  if (const std::string problem = header_json_problem(header); !problem.empty()) throw fail(problem);
  json root;
  try {
    root = json::parse(header.begin(), header.end());
  } catch (const json::exception& e) {  // header_json_problem has seen the same bytes parse
    throw fail(std::string("header is not valid JSON: ") + e.what());
  }

  Checkpoint c;
  std::vector<Entry> entries;
  for (const auto& [key, value] : root.items()) {
    if (key == "__metadata__") {
      if (!value.is_object()) throw fail(std::string("__metadata__ is ") + value.type_name() + ", expected an object");
      for (const auto& [mkey, mvalue] : value.items()) {
        if (!mvalue.is_string())
          throw fail("metadata " + quote_name(mkey) + " is " + mvalue.type_name() + ", expected a string");
        c.metadata.emplace(mkey, mvalue.get<std::string>());
      }
      continue;
    }
    if (key.empty()) throw fail("a tensor has an empty name");
    entries.push_back(parse_entry(key, value, data.size(), name));
  }

  // The data section must be tiled exactly: sorted by offsets, each tensor starts where the
  // previous one ended, and the last one ends at the end of the file.
  std::sort(entries.begin(), entries.end(),
            [](const Entry& a, const Entry& b) { return a.begin != b.begin ? a.begin < b.begin : a.end < b.end; });
  std::uint64_t covered = 0;
  const Entry* previous = nullptr;
  for (const Entry& e : entries) {
    if (e.begin < covered)
      throw fail("tensor " + quote_name(*e.name) + " at bytes " + std::to_string(e.begin) + ".." +
                 std::to_string(e.end) + " overlaps tensor " + quote_name(*previous->name) + " at " +
                 std::to_string(previous->begin) + ".." + std::to_string(previous->end));
    if (e.begin > covered)
      throw fail("data bytes " + std::to_string(covered) + ".." + std::to_string(e.begin) +
                 " belong to no tensor (gap before " + quote_name(*e.name) + ")");
    covered = e.end;
    previous = &e;
  }
  if (covered != data.size())
    throw fail("the last " + std::to_string(data.size() - covered) + " of the " + std::to_string(data.size()) +
               " data bytes belong to no tensor");

  for (const Entry& e : entries) {
    TensorData t;
    t.dtype = std::string(e.dtype->name);
    t.shape = e.shape;
    t.bytes.assign(data.begin() + static_cast<std::ptrdiff_t>(e.begin),
                   data.begin() + static_cast<std::ptrdiff_t>(e.end));
    c.tensors.emplace(*e.name, std::move(t));
  }
  return c;
}

}  // namespace ptn::ckpt
