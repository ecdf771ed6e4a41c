// What every reader shares: a cursor over the file's bytes (text and binary), node-tag lookup, and the raw
// mesh a reader fills before it is checked for planarity and turned into a QuadMesh.
#pragma once

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include <fast_float/fast_float.h>

#include "quadify/data_array.hpp"
#include "quadify/mesh.hpp"

namespace quadify::io::detail {

// A malformed file. Thrown inside the readers only; read_mesh turns it into ReadResult::error.
struct ParseError {
  std::string message;
};

// A position in a file held in memory. Text reads report the line, binary reads the byte offset.
class Cursor {
 public:
  Cursor(std::string_view data, std::string file_name) : data_(data), file_(std::move(file_name)) {}

  const std::string& file_name() const { return file_; }
  size_t pos() const { return pos_; }
  size_t remaining() const { return data_.size() - pos_; }
  std::string_view data() const { return data_; }
  void seek(size_t pos) { pos_ = pos < data_.size() ? pos : data_.size(); }

  // ---- text ----
  // The scans keep the position in a local: a store to pos_ per character would be reloaded on every step,
  // since the compiler must assume the file's chars alias this object.
  void skip_blanks() {  // spaces, tabs and carriage returns; not newlines
    const char* d = data_.data();
    size_t p = pos_;
    while (p < data_.size() && (d[p] == ' ' || d[p] == '\t' || d[p] == '\r')) ++p;
    pos_ = p;
  }
  void skip_whitespace() {
    const char* d = data_.data();
    size_t p = pos_;
    while (p < data_.size() && is_space(d[p])) ++p;
    pos_ = p;
  }
  // Moves past the next run of non-space characters and returns where it started.
  size_t skip_token() {
    const char* d = data_.data();
    const size_t start = pos_;
    size_t p = start;
    while (p < data_.size() && !is_space(d[p])) ++p;
    pos_ = p;
    return start;
  }
  bool at_line_end() {
    skip_blanks();
    return pos_ >= data_.size() || data_[pos_] == '\n' || (hash_comments_ && data_[pos_] == '#');
  }
  // Makes '#' start a comment that runs to the end of the line (OBJ, OFF, Triangle).
  void set_hash_comments(bool on) { hash_comments_ = on; }
  // Moves to the start of the next line with content, past blank and comment lines; false at the end.
  bool next_content_line();
  bool at_end() {
    skip_whitespace();
    return pos_ >= data_.size();
  }
  // Moves past the newline at the current position, or else past the next one (after at_line_end).
  void end_line() {
    if (pos_ < data_.size() && data_[pos_] == '\n') {
      ++pos_;
    } else {
      next_line();
    }
  }
  // Moves past the next newline, ignoring the rest of the line.
  void next_line() {
    const size_t nl = data_.find('\n', pos_);
    pos_ = nl == std::string_view::npos ? data_.size() : nl + 1;
  }
  // The rest of the line without its newline (and trailing blanks); moves past the newline.
  std::string_view rest_of_line();
  // Fails unless only blanks remain on the line; then moves past the newline.
  void expect_line_end(std::string_view after);
  // The next token on this line; fails if the line ends first.
  std::string_view line_token(std::string_view what);
  // The next token anywhere after whitespace; fails at the end of the file.
  std::string_view token(std::string_view what);

  // Numbers: the common case is parsed in place; anything else goes the slow way, through the token, which also
  // words the error.
  int64_t line_int(std::string_view what) {
    skip_blanks();
    int64_t value;
    return plain_int(value) ? value : parse_int(line_token(what), what);
  }
  double line_real(std::string_view what) {
    skip_blanks();
    double value;
    return plain_real(value) ? value : parse_real(line_token(what), what);
  }
  int64_t next_int(std::string_view what) {
    skip_whitespace();
    int64_t value;
    return plain_int(value) ? value : parse_int(token(what), what);
  }
  double next_real(std::string_view what) {
    skip_whitespace();
    double value;
    return plain_real(value) ? value : parse_real(token(what), what);
  }
  int64_t parse_int(std::string_view token, std::string_view what);
  double parse_real(std::string_view token, std::string_view what);

  // ---- binary ----
  template <class T>
  T binary(bool swap, std::string_view what) {
    need_bytes(sizeof(T), what);
    T value;
    std::memcpy(&value, data_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    if (swap) value = byte_swapped(value);
    return value;
  }
  void need_bytes(size_t count, std::string_view what);  // errors from fail() then point at the current byte
  void skip_bytes(size_t count, std::string_view what) {
    need_bytes(count, what);
    pos_ += count;
  }

  // Fails unless `count` items of at least `min_bytes` each fit in the rest of the file, so that no lying
  // header makes a reader reserve more than the file could hold.
  void check_count(uint64_t count, size_t min_bytes, std::string_view what);

  // ---- errors: "file:line: message", or "file: byte N: message" once binary offsets are on ----
  [[noreturn]] void fail(const std::string& message) const { fail_at(token_start_, message); }
  [[noreturn]] void fail_here(const std::string& message) const { fail_at(pos_, message); }
  [[noreturn]] void fail_at(size_t pos, const std::string& message) const;
  void use_byte_offsets() { byte_offsets_ = true; }  // for binary files, from the end of their text header
  size_t line_of(size_t pos) const;
  void mark() { token_start_ = pos_; }  // errors from fail() point here

  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

 private:
  // A non-negative integer of at most 18 digits followed by a space or the end, at pos_: read it and move past.
  bool plain_int(int64_t& value) {
    const char* d = data_.data();
    const size_t start = pos_;
    size_t p = start;
    value = 0;
    while (p < data_.size() && p - start < 18 && d[p] >= '0' && d[p] <= '9') value = 10 * value + (d[p++] - '0');
    if (p == start || (p < data_.size() && !is_space(d[p]))) return false;
    token_start_ = start;
    pos_ = p;
    return true;
  }
  // A finite number (an optional '+' first) followed by a space or the end, at pos_: read it and move past.
  bool plain_real(double& value) {
    const char* d = data_.data();
    const char* end = d + data_.size();
    const char* first = d + pos_;
    if (first < end && *first == '+') ++first;
    const auto [ptr, ec] = fast_float::from_chars(first, end, value);
    if (ec != std::errc() || ptr == first || (ptr < end && !is_space(*ptr)) || !std::isfinite(value)) return false;
    token_start_ = pos_;
    pos_ = static_cast<size_t>(ptr - d);
    return true;
  }

  template <class T>
  static T byte_swapped(T value) {
    std::array<unsigned char, sizeof(T)> bytes;
    std::memcpy(bytes.data(), &value, sizeof(T));
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
    std::memcpy(&value, bytes.data(), sizeof(T));
    return value;
  }

  std::string_view data_;
  std::string file_;
  size_t pos_ = 0;
  size_t token_start_ = 0;
  bool hash_comments_ = false;
  bool byte_offsets_ = false;
};

// A token shown in an error message: quoted, shortened, "end of line" when empty.
std::string quoted(std::string_view token);

// File node tags to vertex indices, which are given in order 0, 1, 2 ... While the tags run consecutively
// (the usual case) a lookup is a subtraction; otherwise a dense table for compact ranges, a hash for sparse ones.
class TagMap {
 public:
  static constexpr Index kAbsent = UINT32_MAX;
  explicit TagMap(size_t expected_count) : dense_limit_(4 * expected_count + 1024) {}
  bool insert(int64_t tag, Index index);  // false if the tag is already there
  Index find(int64_t tag) const {
    if (consecutive_) {
      return tag >= first_tag_ && tag - first_tag_ < static_cast<int64_t>(count_) ? static_cast<Index>(tag - first_tag_)
                                                                                  : kAbsent;
    }
    if (tag >= 0 && static_cast<uint64_t>(tag) < dense_limit_) {
      return static_cast<uint64_t>(tag) < dense_.size() ? dense_[tag] : kAbsent;
    }
    const auto it = sparse_.find(tag);
    return it == sparse_.end() ? kAbsent : it->second;
  }

 private:
  bool insert_mapped(int64_t tag, Index index);

  bool consecutive_ = true;  // tags so far are first_tag_, first_tag_ + 1, ... for indices 0, 1, ...
  int64_t first_tag_ = 0;
  size_t count_ = 0;
  uint64_t dense_limit_;
  std::vector<Index> dense_;
  std::unordered_map<int64_t, Index> sparse_;
};

// Vertex coordinates as read, x, y, z.
struct RawVertices {
  std::vector<Point3> points;

  size_t size() const { return points.size(); }
  bool empty() const { return points.empty(); }
  void reserve(size_t n) { points.reserve(n); }
  void push_back(const std::array<double, 3>& p) { points.emplace_back(p[0], p[1], p[2]); }
  std::array<double, 3> at(size_t i) const { return {points[i].x(), points[i].y(), points[i].z()}; }
};

// A data array as the file gives it, before its rows are put in mesh order.
struct RawArray {
  DataArray array;             // rows in file order
  std::vector<int64_t> items;  // the raw vertex index or triangle id of each row; empty: row i is item i
};

// What a reader found, before unused vertices are dropped and the mesh is found planar or not.
struct RawMesh {
  RawVertices vertices;
  std::vector<std::array<Index, 3>> triangles;
  std::vector<std::array<Index, 4>> quads;
  std::vector<int32_t> triangle_regions;  // filled alongside the faces; dropped unless has_regions
  std::vector<int32_t> quad_regions;
  bool has_regions = false;
  std::vector<TaggedEdge> tagged_edges;
  std::map<std::string, size_t> skipped;  // kind of element -> count, reported in notes
  std::vector<std::string> notes;
  std::map<int32_t, std::string> region_names;
  std::map<int32_t, std::string> edge_tag_names;
  std::vector<RawArray> arrays;
  std::vector<int64_t> triangle_ids;  // empty, or per triangle the id its cell rows use (VTK cell, .msh element tag)

  void add_triangle(Index a, Index b, Index c, int32_t region) {
    triangles.push_back({a, b, c});
    triangle_regions.push_back(region);
  }
  // Adds an array, replacing one of the same name and location (an earlier time step).
  void add_array(RawArray array) {
    for (auto& a : arrays) {
      if (a.array.name == array.array.name && a.array.location == array.array.location) {
        a = std::move(array);
        return;
      }
    }
    arrays.push_back(std::move(array));
  }
  void add_quad(Index a, Index b, Index c, Index d, int32_t region) {
    quads.push_back({a, b, c, d});
    quad_regions.push_back(region);
  }
  void skip(const std::string& kind, size_t count = 1) { skipped[kind] += count; }
};

// Fails unless a vertex count fits the 32-bit indices of the core.
void check_index_range(const Cursor& cursor, uint64_t count, std::string_view what);

// Readers, one per format; each throws ParseError.
void read_msh(Cursor& cursor, RawMesh& mesh);
void read_vtk(Cursor& cursor, RawMesh& mesh);
void read_obj(Cursor& cursor, RawMesh& mesh);
void read_off(Cursor& cursor, RawMesh& mesh);
void read_triangle(Cursor& node_cursor, Cursor& ele_cursor, RawMesh& mesh);
void read_stl(Cursor& cursor, RawMesh& mesh);

}  // namespace quadify::io::detail
