#include "trainer/checkpoint/header_json.h"

#include <set>
#include <vector>

#include <nlohmann/json.hpp>

#include "trainer/checkpoint/text.h"

namespace ptn::ckpt {
namespace {

constexpr int kMaxDepth = 3;  // {"name": {"shape": [1, 2]}}

// nlohmann's message, without its "[json.exception...] " prefix and with every byte outside
// printable ASCII escaped, since it quotes the bytes it last read.
std::string clean_message(const std::string& what) {
  std::string s = what;
  if (const auto p = s.find("] "); s.rfind("[json.exception", 0) == 0 && p != std::string::npos) s = s.substr(p + 2);
  std::string out;
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c >= 0x7F) {
      static const char* hex = "0123456789ABCDEF";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += ch;
    }
    if (out.size() > 300) {
      out += "...";
      break;
    }
  }
  return out;
}

// Watches the parse: one set of seen keys per open object, and the depth.
class StrictSax {
 public:
  std::string problem;

  bool null() { return true; }
  bool boolean(bool) { return true; }
  bool number_integer(nlohmann::json::number_integer_t) { return true; }
  bool number_unsigned(nlohmann::json::number_unsigned_t) { return true; }
  bool number_float(nlohmann::json::number_float_t, const std::string&) { return true; }
  bool string(std::string&) { return true; }
  bool binary(nlohmann::json::binary_t&) { return true; }

  bool start_object(std::size_t) {
    if (!enter()) return false;
    keys_.emplace_back();
    return true;
  }
  bool key(std::string& k) {
    if (!keys_.back().insert(k).second) {
      problem = "duplicate key " + quote_name(k) +
                (keys_.size() == 1 ? std::string(" in the header") : " in the entry of " + quote_name(root_key_));
      return false;
    }
    if (keys_.size() == 1) root_key_ = k;
    return true;
  }
  bool end_object() {
    keys_.pop_back();
    --depth_;
    return true;
  }
  bool start_array(std::size_t) { return enter(); }
  bool end_array() {
    --depth_;
    return true;
  }
  bool parse_error(std::size_t position, const std::string&, const nlohmann::json::exception& e) {
    problem = "header is not valid JSON (byte " + std::to_string(position) + "): " + clean_message(e.what());
    return false;
  }

 private:
  bool enter() {
    if (++depth_ > kMaxDepth) {
      problem = "header nests deeper than a safetensors header (" + std::to_string(kMaxDepth) + " levels)" +
                (root_key_.empty() ? std::string() : " in the entry of " + quote_name(root_key_));
      return false;
    }
    return true;
  }

  int depth_ = 0;
  std::vector<std::set<std::string>> keys_;
  std::string root_key_;
};

}  // namespace

std::string header_json_problem(std::span<const std::uint8_t> header) {
  // nlohmann's lexer takes a NUL byte for the end of input and would accept "{}\0junk";
  // valid JSON text never holds a raw NUL (strings must escape it).
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == 0) return "header is not valid JSON: NUL byte at header offset " + std::to_string(i);
  StrictSax sax;
  const bool ok = nlohmann::json::sax_parse(header.begin(), header.end(), &sax, nlohmann::json::input_format_t::json,
                                            /*strict=*/true, /*ignore_comments=*/false);
  if (!ok && sax.problem.empty()) return "header is not valid JSON";
  return ok ? std::string() : sax.problem;
}

}  // namespace ptn::ckpt
