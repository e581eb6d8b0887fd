#include "runtime/limits.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <sstream>

#include "runtime/error.h"

namespace ptn::rt {
namespace {

std::uint64_t parse_size(const std::string& key, const std::string& value) {
  char* end = nullptr;
  const unsigned long long v = std::strtoull(value.c_str(), &end, 10);
  std::uint64_t scale = 1;
  const std::string suffix = end ? end : "";
  if (suffix == "K" || suffix == "k")
    scale = 1ull << 10;
  else if (suffix == "M" || suffix == "m")
    scale = 1ull << 20;
  else if (suffix == "G" || suffix == "g")
    scale = 1ull << 30;
  else if (!suffix.empty())
    end = nullptr;
  if (value.empty() || !std::isdigit(static_cast<unsigned char>(value[0])) || end == nullptr || end == value.c_str() ||
      v == 0)
    throw Error("limit override '" + key + "=" + value + "': expected a positive number, optionally with K, M or G");
  return v * scale;
}

template <class T>
void lower(T& limit, const std::optional<T>& value) {
  if (value) limit = std::min(limit, *value);
}

}  // namespace

LimitOverrides LimitOverrides::parse(const std::string& text) {
  LimitOverrides o;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    const auto eq = item.find('=');
    if (eq == std::string::npos) throw Error("limit override '" + item + "': expected key=value");
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    const std::uint64_t v = parse_size(key, value);
    const auto u32 = static_cast<std::uint32_t>(std::min<std::uint64_t>(v, UINT32_MAX));
    if (key == "workgroup_count")
      o.max_workgroup_count = u32;
    else if (key == "invocations")
      o.max_workgroup_invocations = u32;
    else if (key == "shared_memory")
      o.max_shared_memory = u32;
    else if (key == "storage_buffer_range")
      o.max_storage_buffer_range = v;
    else if (key == "loop_iterations")
      o.max_loop_iterations = u32;
    else if (key == "texel_buffer_elements")
      o.max_texel_buffer_elements = v;
    else
      throw Error("limit override '" + key +
                  "': unknown; use workgroup_count, invocations, shared_memory, storage_buffer_range, "
                  "loop_iterations or texel_buffer_elements");
  }
  return o;
}

Limits apply(Limits limits, const LimitOverrides& o) {
  for (auto& c : limits.max_workgroup_count) lower(c, o.max_workgroup_count);
  lower(limits.max_workgroup_invocations, o.max_workgroup_invocations);
  for (auto& s : limits.max_workgroup_size) s = std::min(s, limits.max_workgroup_invocations);
  lower(limits.max_shared_memory, o.max_shared_memory);
  lower(limits.max_storage_buffer_range, o.max_storage_buffer_range);
  lower(limits.max_loop_iterations, o.max_loop_iterations);
  lower(limits.max_texel_buffer_elements, o.max_texel_buffer_elements);
  return limits;
}

}  // namespace ptn::rt
