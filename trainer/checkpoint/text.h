// Small text helpers for the checkpoint code's one-line error messages.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace ptn::ckpt {

// True when `s` is well-formed UTF-8 (no overlong forms, surrogates or code points past U+10FFFF),
// as JSON and the reference reader require of names and metadata.
bool valid_utf8(std::string_view s);

// `s` in single quotes, control bytes (and every non-ASCII byte when `s` is not UTF-8) escaped
// as \xNN and long names shortened, so that a name taken from a file keeps the message one line.
std::string quote_name(std::string_view s);

// "[2, 3, 4]".
std::string shape_text(std::span<const std::uint64_t> shape);

}  // namespace ptn::ckpt
