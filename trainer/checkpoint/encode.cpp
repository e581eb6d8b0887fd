// The writer's half of the safetensors format.
#include <algorithm>

#include <nlohmann/json.hpp>

#include "trainer/checkpoint/dtype.h"
#include "trainer/checkpoint/error.h"
#include "trainer/checkpoint/safetensors.h"
#include "trainer/checkpoint/text.h"

namespace ptn::ckpt {

EncodedHeader encode_header(const Checkpoint& c, const std::string& name) {
  struct Item {
    const std::string* name;
    const TensorData* tensor;
    int order;
  };
  std::vector<Item> items;
  items.reserve(c.tensors.size());
  for (const auto& [key, t] : c.tensors) {
    const std::string what = name + ": tensor " + quote_name(key);
    if (key.empty()) throw CheckpointError(name + ": a tensor has an empty name");
    if (key == "__metadata__") throw CheckpointError(what + ": the name is reserved for the metadata");
    if (!valid_utf8(key)) throw CheckpointError(what + ": the name is not valid UTF-8");
    check_tensor(t, what);
    items.push_back({&key, &t, find_dtype(t.dtype)->order});
  }
  for (const auto& [key, value] : c.metadata)
    if (!valid_utf8(key) || !valid_utf8(value))
      throw CheckpointError(name + ": metadata " + quote_name(key) + " is not valid UTF-8");
  // The reference writer's order: descending alignment, then name (bytewise), so each tensor
  // starts at a multiple of its element size once the header is padded to 8 bytes.
  std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) {
    return a.order != b.order ? a.order > b.order : *a.name < *b.name;
  });

  nlohmann::ordered_json header = nlohmann::ordered_json::object();
  if (!c.metadata.empty()) {
    nlohmann::ordered_json meta = nlohmann::ordered_json::object();
    for (const auto& [key, value] : c.metadata) meta[key] = value;
    header["__metadata__"] = std::move(meta);
  }
  EncodedHeader out;
  for (const Item& item : items) {
    const std::uint64_t begin = out.data_bytes;
    out.data_bytes += item.tensor->bytes.size();
    nlohmann::ordered_json info = nlohmann::ordered_json::object();
    info["dtype"] = item.tensor->dtype;
    info["shape"] = item.tensor->shape;
    info["data_offsets"] = std::vector<std::uint64_t>{begin, out.data_bytes};
    header[*item.name] = std::move(info);
    out.order.push_back(item.tensor);
  }
  std::string json;
  try {
    json = header.dump();  // compact, UTF-8 kept as is: what the reference writer emits
  } catch (const nlohmann::json::exception& e) {
    throw CheckpointError(name + ": cannot write the header: " + e.what());
  }
  json.append((8 - json.size() % 8) % 8, ' ');
  if (json.size() > kMaxHeaderBytes)
    throw CheckpointError(name + ": header of " + std::to_string(json.size()) + " bytes exceeds the " +
                          std::to_string(kMaxHeaderBytes) + "-byte limit of readers");
  out.prefix.resize(8 + json.size());
  const std::uint64_t n = json.size();
  for (int i = 0; i < 8; ++i) out.prefix[i] = static_cast<std::uint8_t>(n >> (8 * i));
  std::copy(json.begin(), json.end(), out.prefix.begin() + 8);
  return out;
}

std::vector<std::uint8_t> encode_checkpoint(const Checkpoint& c, const std::string& name) {
  const EncodedHeader h = encode_header(c, name);
  std::vector<std::uint8_t> out;
  out.reserve(h.prefix.size() + h.data_bytes);
  out.insert(out.end(), h.prefix.begin(), h.prefix.end());
  for (const TensorData* t : h.order) out.insert(out.end(), t->bytes.begin(), t->bytes.end());
  return out;
}

}  // namespace ptn::ckpt
