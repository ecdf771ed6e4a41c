// STL, ASCII and binary (the de-facto format of 3D Systems' StereoLithography Interface Specification, 1989).
// An STL file lists each facet with its own three corners; the corners that coincide are welded into shared
// vertices here, within a tolerance relative to the bounding box.
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <string>
#include <unordered_map>

#include "reader_support.hpp"

namespace quadify::io::detail {
namespace {

using Corner = std::array<double, 3>;

constexpr size_t kBinaryHeader = 84;  // 80 bytes of text, then the facet count (uint32, little-endian)
constexpr size_t kBinaryFacet = 50;   // normal and three corners as 12 floats, then a 16-bit attribute

bool starts_with_word(std::string_view text, std::string_view word) {
  if (text.size() < word.size()) return false;
  for (size_t i = 0; i < word.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(text[i])) != word[i]) return false;
  }
  return text.size() == word.size() || Cursor::is_space(text[word.size()]);
}

bool equals_word(std::string_view token, std::string_view word) {
  return token.size() == word.size() && starts_with_word(token, word);
}

// Binary when the size is exactly what the count at byte 80 says, unless the text after a "solid" line reads as
// ASCII STL (a binary header may itself begin with "solid", which is why the size decides first).
bool is_binary(std::string_view data) {
  std::string_view text = data;
  while (!text.empty() && Cursor::is_space(text.front())) text.remove_prefix(1);
  const bool says_solid = starts_with_word(text, "solid");
  if (data.size() < kBinaryHeader) return !says_solid;
  uint32_t count;
  std::memcpy(&count, data.data() + 80, 4);
  if constexpr (std::endian::native == std::endian::big) count = __builtin_bswap32(count);
  const bool size_fits = data.size() == kBinaryHeader + kBinaryFacet * uint64_t{count};
  if (!says_solid) return true;
  if (!size_fits) return false;
  const size_t line_end = text.find('\n');
  if (line_end == std::string_view::npos) return true;
  std::string_view next = text.substr(line_end + 1);
  while (!next.empty() && Cursor::is_space(next.front())) next.remove_prefix(1);
  return !starts_with_word(next, "facet") && !starts_with_word(next, "endsolid");
}

// ---- welding ----

// Welds corners closer than `tolerance` (Euclidean) into one vertex, in file order: each corner joins the first
// vertex within the tolerance found in its hash-grid cell, else in the neighbouring cells it lies near (in a fixed
// order), else it starts a vertex of its own. Cells are 64 tolerances wide, so most corners look in one cell.
class Welder {
 public:
  // Corners lie in the box from `origin` with the given diagonal; cells are counted from the origin.
  Welder(const Corner& origin, double tolerance, size_t expected)
      : origin_(origin), tolerance_(tolerance), cell_(64 * tolerance) {
    cells_.reserve(expected);
  }

  Index add(const Corner& p, RawVertices& vertices) {
    if (!(tolerance_ > 0)) return exact(p, vertices);
    std::array<int64_t, 3> key, lo, hi;
    for (int k = 0; k < 3; ++k) {
      const double at = std::floor((p[k] - origin_[k]) / cell_);  // below 2^25: the box is 1.6e7 cells wide
      key[k] = static_cast<int64_t>(at);
      key[k] = static_cast<int64_t>(at);
      const double offset = (p[k] - origin_[k]) - at * cell_;  // in [0, cell_)
      lo[k] = offset < tolerance_ ? -1 : 0;
      hi[k] = cell_ - offset <= tolerance_ ? 1 : 0;
    }
    if (const Index found = find(key, p, vertices); found != kNone) return found;
    for (int64_t dx = lo[0]; dx <= hi[0]; ++dx) {
      for (int64_t dy = lo[1]; dy <= hi[1]; ++dy) {
        for (int64_t dz = lo[2]; dz <= hi[2]; ++dz) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          const Index found = find({key[0] + dx, key[1] + dy, key[2] + dz}, p, vertices);
          if (found != kNone) return found;
        }
      }
    }
    const auto index = static_cast<Index>(vertices.size());
    vertices.push_back(p);
    next_.push_back(kNone);
    auto [it, inserted] = cells_.try_emplace(key, index);
    if (!inserted) {  // append to the cell's list, keeping file order
      Index last = it->second;
      while (next_[last] != kNone) last = next_[last];
      next_[last] = index;
    }
    return index;
  }

  size_t inexact() const { return inexact_; }

 private:
  static constexpr Index kNone = UINT32_MAX;

  struct KeyHash {
    size_t operator()(const std::array<int64_t, 3>& k) const {
      uint64_t h = static_cast<uint64_t>(k[0]) * 0x9E3779B97F4A7C15ull;
      h ^= static_cast<uint64_t>(k[1]) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
      h ^= static_cast<uint64_t>(k[2]) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
      return static_cast<size_t>(h ^ (h >> 29));
    }
  };

  Index find(const std::array<int64_t, 3>& key, const Corner& p, const RawVertices& vertices) {
    const auto it = cells_.find(key);
    if (it == cells_.end()) return kNone;
    for (Index v = it->second; v != kNone; v = next_[v]) {
      const Corner q = vertices.at(v);
      const double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
      if (dx * dx + dy * dy + dz * dz <= tolerance_ * tolerance_) {
        if (dx != 0 || dy != 0 || dz != 0) ++inexact_;
        return v;
      }
    }
    return kNone;
  }

  // A zero tolerance (a box too small for one, or none at all): only identical corners weld.
  Index exact(const Corner& p, RawVertices& vertices) {
    const auto [it, inserted] = identical_.try_emplace(p, static_cast<Index>(vertices.size()));
    if (inserted) vertices.push_back(p);
    return it->second;
  }

  struct CornerHash {
    size_t operator()(const Corner& p) const {
      size_t h = 0;
      for (double v : p) h = h * 0x9E3779B97F4A7C15ull + std::hash<double>()(v);
      return h;
    }
  };

  Corner origin_;
  double tolerance_, cell_;
  std::unordered_map<Corner, Index, CornerHash> identical_;
  std::unordered_map<std::array<int64_t, 3>, Index, KeyHash> cells_;  // cell -> its first vertex
  std::vector<Index> next_;                                           // the next vertex in the same cell
  size_t inexact_ = 0;
};

// ---- the reader ----

class StlReader {
 public:
  StlReader(Cursor& cursor, RawMesh& mesh) : c_(cursor), m_(mesh) {}

  void run() {
    is_binary(c_.data()) ? read_binary() : read_ascii();
    if (corners_.empty()) throw ParseError{c_.file_name() + ": no facets found"};
    weld();
  }

 private:
  void read_binary() {
    c_.use_byte_offsets();
    c_.skip_bytes(80, "the 80-byte binary STL header");
    const auto count = c_.binary<uint32_t>(std::endian::native == std::endian::big, "the facet count");
    const uint64_t needs = kBinaryFacet * uint64_t{count};
    if (c_.remaining() != needs) {
      c_.fail("the header says " + std::to_string(count) + " facets, which take " + std::to_string(needs) +
              " bytes, but " + std::to_string(c_.remaining()) + " bytes follow (a binary STL of another size, or " +
              "an ASCII STL that does not begin with \"solid\")");
    }
    corners_.reserve(3 * size_t{count});
    const bool swap = std::endian::native == std::endian::big;
    for (uint32_t f = 0; f < count; ++f) {
      c_.skip_bytes(12, "the facet normal");
      for (int corner = 0; corner < 3; ++corner) {
        Corner p;
        for (double& v : p) {
          v = c_.binary<float>(swap, "a corner coordinate");
          if (!std::isfinite(v)) {
            c_.fail("facet " + std::to_string(f) + ": corner " + std::to_string(corner) +
                    " has a non-finite coordinate");
          }
        }
        corners_.push_back(p);
      }
      c_.skip_bytes(2, "the facet attribute");
    }
  }

  void read_ascii() {
    const std::string_view solid = c_.token("\"solid\"");
    if (!equals_word(solid, "solid"))
      c_.fail("expected \"solid\" at the start of an ASCII STL, found " + quoted(solid));
    c_.rest_of_line();  // the solid's name
    size_t facet = 0;
    while (true) {
      const std::string_view word = c_.token("\"facet\" or \"endsolid\"");
      if (equals_word(word, "endsolid")) {
        c_.rest_of_line();
        if (c_.at_end()) return;
        const std::string_view again = c_.token("\"solid\"");  // files that hold several solids
        if (!equals_word(again, "solid")) c_.fail("expected \"solid\" or the end of the file, found " + quoted(again));
        c_.rest_of_line();
        continue;
      }
      const std::string at = "facet " + std::to_string(facet) + ": ";
      if (!equals_word(word, "facet")) c_.fail(at + "expected \"facet\" or \"endsolid\", found " + quoted(word));
      keyword("normal", at);
      for (int k = 0; k < 3; ++k) c_.next_real("a normal component");
      keyword("outer", at);
      keyword("loop", at);
      for (int corner = 0; corner < 3; ++corner) {
        const std::string_view vertex = c_.token("\"vertex\"");
        if (!equals_word(vertex, "vertex")) {
          c_.fail(at + "expected \"vertex\" (corner " + std::to_string(corner) + " of 3), found " + quoted(vertex));
        }
        Corner p;
        for (double& v : p) v = c_.next_real("a corner coordinate");
        corners_.push_back(p);
      }
      const std::string_view end_loop = c_.token("\"endloop\"");
      if (!equals_word(end_loop, "endloop")) {
        c_.fail(at + "expected \"endloop\" after 3 vertices, found " + quoted(end_loop) +
                (equals_word(end_loop, "vertex") ? " (only triangular facets are supported)" : ""));
      }
      keyword("endfacet", at);
      ++facet;
    }
  }

  void keyword(std::string_view word, const std::string& at) {
    std::string want(1, '"');  // (not "\"" + ...: GCC 12 warns falsely about that)
    want.append(word).push_back('"');
    const std::string_view tok = c_.token(want);
    if (!equals_word(tok, word)) c_.fail(at + "expected " + want + ", found " + quoted(tok));
  }

  // Corners to shared vertices, with a tolerance of kRelativeTolerance × the bounding box diagonal.
  void weld() {
    static constexpr double kRelativeTolerance = 1e-9;
    Corner lo = corners_[0], hi = corners_[0];
    for (const Corner& p : corners_) {
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], p[k]);
        hi[k] = std::max(hi[k], p[k]);
      }
    }
    // Half extents first: the full one may overflow between coordinates of opposite sign near the double limit.
    const double half_diagonal = std::hypot(hi[0] / 2 - lo[0] / 2, hi[1] / 2 - lo[1] / 2, hi[2] / 2 - lo[2] / 2);
    const double tolerance = kRelativeTolerance * 2 * half_diagonal;
    Welder welder(lo, tolerance, corners_.size() / 4);
    m_.vertices.reserve(corners_.size() / 4);
    std::array<Index, 3> v;
    for (size_t i = 0; i < corners_.size(); ++i) {
      v[i % 3] = welder.add(corners_[i], m_.vertices);
      if (i % 3 == 2) m_.add_triangle(v[0], v[1], v[2], 0);  // degenerate facets too: validation names them
    }
    char tol[32];
    std::snprintf(tol, sizeof tol, "%.3g", tolerance);
    m_.notes.push_back("welded " + std::to_string(corners_.size()) + " facet corners into " +
                       std::to_string(m_.vertices.size()) + " vertices (" +
                       std::to_string(corners_.size() - m_.vertices.size()) + " welded; tolerance 1e-9 x the " +
                       "bounding box diagonal = " + tol + "; " + std::to_string(welder.inexact()) +
                       " of them within it but not identical)");
  }

  Cursor& c_;
  RawMesh& m_;
  std::vector<Corner> corners_;
};

}  // namespace

void read_stl(Cursor& cursor, RawMesh& mesh) { StlReader(cursor, mesh).run(); }

}  // namespace quadify::io::detail
