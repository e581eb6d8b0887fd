// Strict checks of a safetensors header's JSON that a DOM parser would not make.
#pragma once

#include <cstdint>
#include <span>
#include <string>

namespace ptn::ckpt {

// Empty when `header` is one valid JSON value with no duplicate keys in any object and no
// nesting deeper than a safetensors header has (root object, tensor object, shape array);
// otherwise a one-line description of the first problem.
std::string header_json_problem(std::span<const std::uint8_t> header);

}  // namespace ptn::ckpt
