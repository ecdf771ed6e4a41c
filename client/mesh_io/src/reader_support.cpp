#include "reader_support.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace quadify::io::detail {

std::string quoted(std::string_view token) {
  if (token.empty()) return "end of line";
  constexpr size_t kMax = 40;
  std::string out = "\"";
  for (char c : token.substr(0, kMax)) out += (static_cast<unsigned char>(c) < 32 || c == 127) ? '?' : c;
  if (token.size() > kMax) out += "...";
  return out + "\"";
}

size_t Cursor::line_of(size_t pos) const {
  pos = std::min(pos, data_.size());
  return 1 + static_cast<size_t>(std::count(data_.begin(), data_.begin() + static_cast<ptrdiff_t>(pos), '\n'));
}

void Cursor::fail_at(size_t pos, const std::string& message) const {
  if (byte_offsets_) throw ParseError{file_ + ": byte " + std::to_string(pos) + ": " + message};
  throw ParseError{file_ + ":" + std::to_string(line_of(pos)) + ": " + message};
}

std::string_view Cursor::rest_of_line() {
  const size_t start = pos_;
  next_line();
  std::string_view line = data_.substr(start, pos_ - start);
  while (!line.empty() && is_space(line.back())) line.remove_suffix(1);
  return line;
}

bool Cursor::next_content_line() {
  while (true) {
    skip_blanks();
    if (pos_ >= data_.size()) return false;
    if (data_[pos_] == '\n' || (hash_comments_ && data_[pos_] == '#')) {
      next_line();
      continue;
    }
    return true;
  }
}

void Cursor::expect_line_end(std::string_view after) {
  skip_blanks();
  mark();
  if (hash_comments_ && pos_ < data_.size() && data_[pos_] == '#') {
    next_line();
    return;
  }
  if (pos_ < data_.size() && data_[pos_] != '\n') {
    size_t end = pos_;
    while (end < data_.size() && !is_space(data_[end])) ++end;
    fail("expected end of line after " + std::string(after) + ", found " + quoted(data_.substr(pos_, end - pos_)));
  }
  if (pos_ < data_.size()) ++pos_;
}

std::string_view Cursor::line_token(std::string_view what) {
  if (at_line_end()) {
    mark();
    fail("expected " + std::string(what) + ", found end of line");
  }
  mark();
  const size_t start = skip_token();
  return data_.substr(start, pos_ - start);
}

std::string_view Cursor::token(std::string_view what) {
  skip_whitespace();
  mark();
  const size_t start = skip_token();
  if (pos_ == start) fail("expected " + std::string(what) + ", found end of file");
  return data_.substr(start, pos_ - start);
}

int64_t Cursor::parse_int(std::string_view token, std::string_view what) {
  std::string_view digits = token;
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  int64_t value = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (ec == std::errc::result_out_of_range)
    fail("expected " + std::string(what) + ", found " + quoted(token) + " (out of range)");
  if (ec != std::errc() || end != digits.data() + digits.size() || digits.empty()) {
    fail("expected " + std::string(what) + " (an integer), found " + quoted(token));
  }
  return value;
}

double Cursor::parse_real(std::string_view token, std::string_view what) {
  std::string_view digits = token;
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  double value = 0;
  const auto [end, ec] = fast_float::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (ec != std::errc() || end != digits.data() + digits.size() || digits.empty() || !std::isfinite(value)) {
    fail("expected " + std::string(what) + " (a finite number), found " + quoted(token));
  }
  return value;
}

void Cursor::need_bytes(size_t count, std::string_view what) {
  mark();
  if (count > remaining()) {
    fail("expected " + std::string(what) + " (" + std::to_string(count) + " bytes), but the file ends after " +
         std::to_string(remaining()) + " more");
  }
}

void Cursor::check_count(uint64_t count, size_t min_bytes, std::string_view what) {
  if (count > remaining() / std::max<size_t>(min_bytes, 1)) {
    fail("header says " + std::to_string(count) + " " + std::string(what) + ", more than the " +
         std::to_string(remaining()) + " bytes left in the file can hold");
  }
}

bool TagMap::insert(int64_t tag, Index index) {
  if (consecutive_) {
    if (count_ == 0 && index == 0) first_tag_ = tag;
    if (index == count_ && tag == first_tag_ + static_cast<int64_t>(count_) && tag < INT64_MAX) {
      ++count_;
      return true;
    }
    consecutive_ = false;  // move the run so far into the table
    for (size_t i = 0; i < count_; ++i) insert_mapped(first_tag_ + static_cast<int64_t>(i), static_cast<Index>(i));
  }
  return insert_mapped(tag, index);
}

bool TagMap::insert_mapped(int64_t tag, Index index) {
  if (tag >= 0 && static_cast<uint64_t>(tag) < dense_limit_) {
    const auto slot = static_cast<size_t>(tag);
    if (slot >= dense_.size()) {
      dense_.resize(std::max<size_t>(slot + 1, std::min<uint64_t>(2 * dense_.size(), dense_limit_)), kAbsent);
    }
    if (dense_[slot] != kAbsent) return false;
    dense_[slot] = index;
    return true;
  }
  return sparse_.emplace(tag, index).second;
}

void check_index_range(const Cursor& cursor, uint64_t count, std::string_view what) {
  if (count >= TagMap::kAbsent) {
    cursor.fail("header says " + std::to_string(count) + " " + std::string(what) + "; at most " +
                std::to_string(TagMap::kAbsent - 1) + " are supported");
  }
}

}  // namespace quadify::io::detail
