// Internal to the mesh parsers: lines, tokens and numbers of a text, without
// allocation and without trusting the text (no NUL terminator, any bytes).
#pragma once

#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>

namespace ptn::data::text {

inline bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f'; }

// Splits a text into lines ending at "\n", "\r" or "\r\n" (as tinyobjloader does),
// counting them from 1 so that errors can name the line.
class Lines {
 public:
  explicit Lines(std::string_view text) : text_(text) {}

  // The next line, without its terminator; false at the end of the text.
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    std::size_t end = pos_;
    while (end < text_.size() && text_[end] != '\n' && text_[end] != '\r') ++end;
    line = text_.substr(pos_, end - pos_);
    if (end < text_.size()) {  // step over the terminator: "\r\n" is one
      const bool cr = text_[end] == '\r';
      ++end;
      if (cr && end < text_.size() && text_[end] == '\n') ++end;
    }
    pos_ = end;
    ++number_;
    return true;
  }
  // 1-based number of the line last returned.
  std::size_t number() const { return number_; }
  // Bytes not yet returned.
  std::size_t remaining() const { return text_.size() - pos_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t number_ = 0;
};

// Blank-separated tokens of one line.
class Tokens {
 public:
  explicit Tokens(std::string_view line) : line_(line) {}

  // The next token; false when the line has no more.
  bool next(std::string_view& token) {
    while (pos_ < line_.size() && is_blank(line_[pos_])) ++pos_;
    if (pos_ >= line_.size()) return false;
    const std::size_t start = pos_;
    while (pos_ < line_.size() && !is_blank(line_[pos_])) ++pos_;
    token = line_.substr(start, pos_ - start);
    return true;
  }

 private:
  std::string_view line_;
  std::size_t pos_ = 0;
};

// The line up to its first '#'.
inline std::string_view strip_comment(std::string_view line) {
  const auto hash = line.find('#');
  return hash == std::string_view::npos ? line : line.substr(0, hash);
}

// True if the line holds only blanks.
inline bool is_empty(std::string_view line) {
  for (char c : line)
    if (!is_blank(c)) return false;
  return true;
}

// A token in quotes, cut to 40 characters, for error messages. Built by appending:
// GCC 12 warns falsely (-Wrestrict) on "'" + std::string(...).
inline std::string quote(std::string_view token) {
  std::string out;
  out += '\'';
  out.append(token.substr(0, 40));
  if (token.size() > 40) out += "...";
  out += '\'';
  return out;
}

enum class Number { Ok, NotANumber, NonFinite };

// Parses a whole token as a finite float (decimal, optional sign and exponent).
// Values beyond the float range, inf and nan are NonFinite; underflow gives 0.
inline Number parse_float(std::string_view token, float& out) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty() || token.front() == '+') return Number::NotANumber;
  double value = 0;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ptr != token.data() + token.size()) return Number::NotANumber;
  if (ec == std::errc::result_out_of_range) {
    // from_chars reports underflow and overflow alike; a negative exponent means underflow.
    const auto e = token.find_first_of("eE");
    if (e != std::string_view::npos && e + 1 < token.size() && token[e + 1] == '-') {
      out = 0;
      return Number::Ok;
    }
    return Number::NonFinite;
  }
  if (ec != std::errc()) return Number::NotANumber;
  if (!std::isfinite(value) || std::fabs(value) > std::numeric_limits<float>::max()) return Number::NonFinite;
  out = static_cast<float>(value);
  return Number::Ok;
}

// Parses a whole token as a signed decimal integer; false if it is not one or overflows.
inline bool parse_int(std::string_view token, std::int64_t& out) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty() || token.front() == '+') return false;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), out);
  return ec == std::errc() && ptr == token.data() + token.size();
}

// Appends the shortest decimal that reads back as exactly `value`.
inline void append_float(std::string& out, float value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

}  // namespace ptn::data::text
