// VTK legacy .vtk, ASCII and big-endian binary: UNSTRUCTURED_GRID and POLYDATA, in the classic cell layout
// (versions up to 4.2) and the OFFSETS/CONNECTIVITY layout of version 5.
// Spec: https://vtk.org/wp-content/uploads/2015/04/file-formats.pdf
#include <algorithm>
#include <cctype>
#include <cmath>
#include <optional>

#include "reader_support.hpp"

namespace quadify::io::detail {
namespace {

struct ValueType {
  size_t bytes = 0;  // 0: unsupported
  bool integer = false;
  bool is_signed = false;
};

std::string upper(std::string_view text) {
  std::string out(text);
  for (char& ch : out) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  return out;
}

ValueType value_type(std::string_view name) {
  const std::string n = upper(name);
  if (n == "FLOAT") return {4, false, true};
  if (n == "DOUBLE") return {8, false, true};
  if (n == "CHAR" || n == "VTKTYPEINT8") return {1, true, true};
  if (n == "UNSIGNED_CHAR" || n == "VTKTYPEUINT8") return {1, true, false};
  if (n == "SHORT" || n == "VTKTYPEINT16") return {2, true, true};
  if (n == "UNSIGNED_SHORT" || n == "VTKTYPEUINT16") return {2, true, false};
  if (n == "INT" || n == "VTKTYPEINT32" || n == "VTKIDTYPE") return {4, true, true};
  if (n == "UNSIGNED_INT" || n == "VTKTYPEUINT32") return {4, true, false};
  if (n == "LONG" || n == "VTKTYPEINT64") return {8, true, true};
  if (n == "UNSIGNED_LONG" || n == "VTKTYPEUINT64") return {8, true, false};
  return {};
}

struct CellArray {  // cells as offsets into a flat connectivity list
  std::vector<int64_t> offsets{0};
  std::vector<int64_t> connectivity;
  size_t size() const { return offsets.size() - 1; }
};

struct NamedArray {
  std::string name;
  bool integer_type = false;
  std::vector<double> values;
};

const char* cell_type_name(int64_t type) {
  switch (type) {
    case 1:
      return "vertex cells";
    case 2:
      return "poly-vertex cells";
    case 3:
      return "line cells";
    case 4:
      return "poly-line cells";
    case 10:
      return "tetrahedra";
    case 11:
      return "voxels";
    case 12:
      return "hexahedra";
    case 13:
      return "wedges";
    case 14:
      return "pyramids";
    case 21:
      return "quadratic edges";
    case 22:
      return "quadratic triangles";
    case 23:
      return "quadratic quads";
    case 24:
      return "quadratic tetrahedra";
    case 25:
      return "quadratic hexahedra";
    default:
      return nullptr;
  }
}

class VtkReader {
 public:
  VtkReader(Cursor& cursor, RawMesh& mesh) : c_(cursor), m_(mesh) {}

  void run() {
    read_header();
    while (!c_.at_end()) {
      const std::string key = upper(c_.token("a VTK keyword"));
      if (key == "POINTS") {
        read_points();
      } else if (key == "CELLS" && !polydata_) {
        read_cells(cells_, "CELLS");
      } else if (key == "CELL_TYPES" && !polydata_) {
        read_cell_types();
      } else if (polydata_ && (key == "VERTICES" || key == "LINES" || key == "POLYGONS" || key == "TRIANGLE_STRIPS")) {
        const int section = key == "VERTICES" ? 0 : key == "LINES" ? 1 : key == "POLYGONS" ? 2 : 3;
        read_cells(poly_[section], key);
      } else if (key == "CELL_DATA" || key == "POINT_DATA") {
        read_attributes(key == "CELL_DATA");
      } else if (key == "FIELD") {
        read_field(std::nullopt, false);
      } else if (key == "METADATA") {
        skip_metadata();
      } else {
        c_.fail("expected a VTK section keyword (POINTS, CELLS, CELL_TYPES, CELL_DATA, ...), found " + quoted(key));
      }
    }
    build();
  }

 private:
  // ---- header ----

  void read_header() {
    const std::string_view first = c_.rest_of_line();
    if (upper(first).rfind("# VTK DATAFILE VERSION", 0) != 0) {
      c_.fail_at(0, "expected \"# vtk DataFile Version x.x\", found " + quoted(first));
    }
    const std::string_view version = first.substr(std::string_view("# vtk DataFile Version").size());
    const size_t digit = version.find_first_of("0123456789");
    version_major_ = digit == std::string_view::npos ? 0 : version[digit] - '0';
    c_.rest_of_line();  // title
    const std::string kind = upper(c_.token("ASCII or BINARY"));
    if (kind != "ASCII" && kind != "BINARY") c_.fail("expected ASCII or BINARY, found " + quoted(kind));
    binary_ = kind == "BINARY";
    if (binary_) c_.use_byte_offsets();
    const std::string_view dataset = c_.token("DATASET");
    if (upper(dataset) != "DATASET") c_.fail("expected DATASET, found " + quoted(dataset));
    const std::string type = upper(c_.token("the dataset type"));
    if (type == "POLYDATA") {
      polydata_ = true;
    } else if (type != "UNSTRUCTURED_GRID") {
      c_.fail("expected dataset UNSTRUCTURED_GRID or POLYDATA, found " + quoted(type) + " (unsupported)");
    }
  }

  // ---- typed arrays ----

  ValueType type_token(std::string_view what) {
    const std::string_view tok = c_.token(what);
    const ValueType type = value_type(tok);
    if (type.bytes == 0) c_.fail("expected " + std::string(what) + " (float, double, int, ...), found " + quoted(tok));
    return type;
  }

  // Ends the keyword line; binary data starts right after its newline.
  void end_keyword_line(std::string_view keyword) {
    if (binary_) c_.expect_line_end(keyword);
  }

  void check_array_size(uint64_t count, const ValueType& type, std::string_view what) {
    c_.check_count(count, binary_ ? type.bytes : 2, what);
  }

  // A big-endian value at `at` as double (exact for integers below 2^53); NaN and infinities pass through.
  static double decode(const ValueType& type, const char* at) {
    uint64_t bits = 0;
    const auto* bytes = reinterpret_cast<const unsigned char*>(at);
    for (size_t i = 0; i < type.bytes; ++i) bits = (bits << 8) | bytes[i];
    if (!type.integer) {
      double value;
      if (type.bytes == 4) {
        const auto narrow = static_cast<uint32_t>(bits);
        float f;
        std::memcpy(&f, &narrow, 4);
        value = f;
      } else {
        std::memcpy(&value, &bits, 8);
      }
      return value;
    }
    if (!type.is_signed) return static_cast<double>(bits);
    const int shift = 64 - 8 * static_cast<int>(type.bytes);
    return static_cast<double>(static_cast<int64_t>(bits << shift) >> shift);
  }

  // Up to `count` binary values in a row, decoded in one pass while `accept` takes them; returns how many were
  // taken. The caller reads the rest value by value (binary_value, integer()), which words the error.
  template <class Accept, class Store>
  uint64_t binary_block(const ValueType& type, uint64_t count, Accept accept, Store store) {
    if (count > c_.remaining() / type.bytes) return 0;
    const char* at = c_.data().data() + c_.pos();
    uint64_t i = 0;
    for (; i < count; ++i) {
      const double v = decode(type, at + i * type.bytes);
      if (!accept(v)) break;
      store(i, v);
    }
    return i;
  }

  // One value decoded from big-endian binary, as double (exact for integers below 2^53); a real must be finite.
  double binary_value(const ValueType& type, std::string_view what) {
    c_.need_bytes(type.bytes, what);
    const double value = decode(type, c_.data().data() + c_.pos());
    c_.skip_bytes(type.bytes, what);
    if (!type.integer && !std::isfinite(value)) c_.fail("expected " + std::string(what) + " (a finite number)");
    return value;
  }

  double real(const ValueType& type, std::string_view what) {
    return binary_ ? binary_value(type, what) : c_.next_real(what);
  }

  // An integer in [lo, hi]; the error names the offending value and where it is.
  int64_t integer(const ValueType& type, std::string_view what, int64_t lo, int64_t hi) {
    int64_t value;
    if (binary_) {
      const double v = binary_value(type, what);
      if (!(v >= -9.2e18 && v <= 9.2e18)) c_.fail("expected " + std::string(what) + ", found " + std::to_string(v));
      value = static_cast<int64_t>(v);
    } else {
      value = c_.next_int(what);
    }
    if (value < lo || value > hi) {
      const std::string message = "expected " + std::string(what) + " in [" + std::to_string(lo) + ", " +
                                  std::to_string(hi) + "], found " + std::to_string(value);
      c_.fail(message);
    }
    return value;
  }

  // ---- sections ----

  void read_points() {
    if (!m_.vertices.empty()) c_.fail("a second POINTS section");
    const int64_t n = c_.next_int("the number of points");
    if (n < 0) c_.fail("expected a non-negative number of points");
    const ValueType type = type_token("the point data type");
    end_keyword_line("POINTS");
    check_array_size(3 * static_cast<uint64_t>(n), type, "point coordinates");
    check_index_range(c_, static_cast<uint64_t>(n), "points");
    m_.vertices.reserve(static_cast<size_t>(n));
    if (binary_) {  // a block first; from a bad value on, the loop below words the error
      std::array<double, 3> p;
      binary_block(
          type, 3 * static_cast<uint64_t>(n), [](double v) { return std::isfinite(v); },
          [&](uint64_t i, double v) {
            p[i % 3] = v;
            if (i % 3 == 2) m_.vertices.push_back(p);
          });
      c_.seek(c_.pos() + 3 * type.bytes * m_.vertices.size());  // past the whole points taken
    }
    for (auto i = static_cast<int64_t>(m_.vertices.size()); i < n; ++i) {
      const double x = real(type, "a point coordinate"), y = real(type, "a point coordinate");
      m_.vertices.push_back({x, y, real(type, "a point coordinate")});
    }
    have_points_ = true;
  }

  void read_cells(CellArray& cells, std::string_view keyword) {
    if (!have_points_) c_.fail(std::string(keyword) + " before POINTS");
    if (cells.size() != 0) c_.fail("a second " + std::string(keyword) + " section");
    const int64_t first = c_.next_int("the number of cells");
    const int64_t second = c_.next_int("the size of the cell list");
    if (first < 0 || second < 0) c_.fail("expected non-negative cell counts");
    end_keyword_line(keyword);
    const auto point_max = static_cast<int64_t>(m_.vertices.size()) - 1;
    if (version_major_ >= 5) {  // OFFSETS type (first values), CONNECTIVITY type (second values)
      const size_t before = c_.pos();
      const std::string_view offsets_key = c_.token("OFFSETS");
      if (upper(offsets_key) != "OFFSETS") {
        if (first == 0) {  // no cells: writers may leave out OFFSETS and CONNECTIVITY
          c_.seek(before);
          return;
        }
        c_.fail("expected OFFSETS, found " + quoted(offsets_key));
      }
      if (first == 0) c_.fail("expected at least one offset");
      ValueType type = type_token("the offsets data type");
      end_keyword_line("OFFSETS");
      check_array_size(static_cast<uint64_t>(first), type, "offsets");
      cells.offsets.resize(static_cast<size_t>(first));
      int64_t previous = 0;
      for (auto& offset : cells.offsets) previous = offset = integer(type, "an offset", previous, second);
      if (cells.offsets.front() != 0) c_.fail("expected the first offset to be 0");
      if (cells.offsets.back() != second) c_.fail("expected the last offset to equal the connectivity size");
      const std::string_view connectivity_key = c_.token("CONNECTIVITY");
      if (upper(connectivity_key) != "CONNECTIVITY") {
        c_.fail("expected CONNECTIVITY, found " + quoted(connectivity_key));
      }
      type = type_token("the connectivity data type");
      end_keyword_line("CONNECTIVITY");
      check_array_size(static_cast<uint64_t>(second), type, "connectivity entries");
      cells.connectivity.resize(static_cast<size_t>(second));
      for (auto& id : cells.connectivity) id = integer(type, "a point index", 0, point_max);
      return;
    }
    // Classic layout: `first` cells as (count, ids...) in `second` ints.
    const ValueType int32{4, true, true};
    check_array_size(static_cast<uint64_t>(second), int32, "cell list entries");
    if (static_cast<uint64_t>(first) > static_cast<uint64_t>(second)) c_.fail("more cells than cell list entries");
    cells.offsets.reserve(static_cast<size_t>(first) + 1);
    cells.connectivity.reserve(static_cast<size_t>(second - first));
    int64_t left = second;
    int64_t i = 0;
    if (binary_ && c_.remaining() / 4 >= static_cast<uint64_t>(second)) {
      // A block first, cell by cell; from a bad count or index on, the loop below reads again and words the error.
      const char* at = c_.data().data() + c_.pos();
      auto value = [&](int64_t k) { return static_cast<int64_t>(decode(int32, at + 4 * k)); };
      int64_t taken = 0;
      for (; i < first; ++i) {
        const int64_t k = value(taken);
        if (k < 0 || k > left - 1) break;
        bool in_range = true;
        for (int64_t j = 1; j <= k && in_range; ++j) in_range = value(taken + j) >= 0 && value(taken + j) <= point_max;
        if (!in_range) break;
        for (int64_t j = 1; j <= k; ++j) cells.connectivity.push_back(value(taken + j));
        cells.offsets.push_back(static_cast<int64_t>(cells.connectivity.size()));
        taken += k + 1;
        left -= k + 1;
      }
      c_.seek(c_.pos() + 4 * static_cast<size_t>(taken));
    }
    for (; i < first; ++i) {
      const int64_t k = integer(int32, "the number of points of a cell", 0, left - 1);
      left -= k + 1;
      for (int64_t j = 0; j < k; ++j) cells.connectivity.push_back(integer(int32, "a point index", 0, point_max));
      cells.offsets.push_back(static_cast<int64_t>(cells.connectivity.size()));
    }
    if (left != 0) c_.fail_here("expected " + std::to_string(second) + " cell list entries, found fewer");
  }

  void read_cell_types() {
    const int64_t n = c_.next_int("the number of cell types");
    end_keyword_line("CELL_TYPES");
    if (n != static_cast<int64_t>(cells_.size())) {
      c_.fail("expected " + std::to_string(cells_.size()) + " cell types (one per cell), found " + std::to_string(n));
    }
    const ValueType int32{4, true, true};
    cell_types_.resize(static_cast<size_t>(n));
    for (size_t i = 0; i < cell_types_.size(); ++i) {
      cell_types_[i] = integer(int32, "a cell type", 0, 255);
      const int64_t points = cells_.offsets[i + 1] - cells_.offsets[i];
      const int64_t needs = cell_types_[i] == 5 ? 3 : cell_types_[i] == 8 || cell_types_[i] == 9 ? 4 : points;
      if (points != needs) {
        c_.fail("cell " + std::to_string(i) + " has " + std::to_string(points) + " points, but VTK type " +
                std::to_string(cell_types_[i]) + " needs " + std::to_string(needs));
      }
    }
  }

  size_t cell_count() const {
    if (!polydata_) return cells_.size();
    size_t total = 0;
    for (const auto& section : poly_) total += section.size();
    return total;
  }

  // POINT_DATA or CELL_DATA: attribute arrays until the next dataset keyword.
  void read_attributes(bool cell_data) {
    const int64_t n = c_.next_int("the number of data values");
    const auto expected = static_cast<int64_t>(cell_data ? cell_count() : m_.vertices.size());
    if (n != expected) {
      c_.fail("expected " + std::to_string(expected) + (cell_data ? " cell" : " point") + " data values, found " +
              std::to_string(n));
    }
    const auto count = static_cast<uint64_t>(n);
    while (!c_.at_end()) {
      const size_t before = c_.pos();
      const std::string key = upper(c_.token("an attribute keyword"));
      if (key == "SCALARS") {
        NamedArray array{std::string(c_.token("the array name")), false, {}};
        const ValueType type = type_token("the scalar data type");
        int64_t components = 1;
        if (!c_.at_line_end()) components = c_.next_int("the number of components");
        if (components < 1 || components > 4) c_.fail("expected 1 to 4 components");
        end_keyword_line("SCALARS");
        skip_lookup_table_line();
        array.integer_type = type.integer;
        read_array(array, count * static_cast<uint64_t>(components), type, static_cast<int>(components));
        keep(array, cell_data, DataKind::kScalars, static_cast<int>(components));
        if (cell_data && components == 1) cell_arrays_.push_back(std::move(array));
      } else if (key == "COLOR_SCALARS") {
        c_.token("the array name");
        const int64_t components = c_.next_int("the number of values");
        if (components < 1 || components > 4) c_.fail("expected 1 to 4 values");
        end_keyword_line("COLOR_SCALARS");
        skip_values(count * static_cast<uint64_t>(components), binary_ ? ValueType{1, true, false} : ValueType{4});
      } else if (key == "LOOKUP_TABLE") {
        c_.token("the table name");
        const int64_t size = c_.next_int("the table size");
        if (size < 0) c_.fail("expected a non-negative table size");
        c_.check_count(static_cast<uint64_t>(size), 4, "lookup table entries");
        end_keyword_line("LOOKUP_TABLE");
        skip_values(4 * static_cast<uint64_t>(size), binary_ ? ValueType{1, true, false} : ValueType{4});
      } else if (key == "VECTORS" || key == "NORMALS" || key == "TENSORS" || key == "TENSORS6") {
        NamedArray array{std::string(c_.token("the array name")), false, {}};
        const ValueType type = type_token("the data type");
        end_keyword_line(key);
        const int per = key == "TENSORS" ? 9 : key == "TENSORS6" ? 6 : 3;
        read_array(array, static_cast<uint64_t>(per) * count, type, per);
        keep(array, cell_data,
             key == "TENSORS"    ? DataKind::kTensor
             : key == "TENSORS6" ? DataKind::kTensor6
                                 : DataKind::kVectors,
             per);
      } else if (key == "TEXTURE_COORDINATES") {
        c_.token("the array name");
        const int64_t dim = c_.next_int("the texture dimension");
        if (dim < 1 || dim > 3) c_.fail("expected a texture dimension 1 to 3");
        const ValueType type = type_token("the data type");
        end_keyword_line(key);
        skip_values(static_cast<uint64_t>(dim) * count, type);
      } else if (key == "GLOBAL_IDS" || key == "PEDIGREE_IDS") {
        c_.token("the array name");
        const ValueType type = type_token("the data type");
        end_keyword_line(key);
        skip_values(count, type);
      } else if (key == "FIELD") {
        read_field(count, cell_data);
      } else if (key == "METADATA") {
        skip_metadata();
      } else {
        c_.seek(before);  // a dataset keyword: the attributes are done
        return;
      }
    }
  }

  void skip_lookup_table_line() {
    const size_t before = c_.pos();
    c_.skip_whitespace();
    const std::string_view ahead = c_.data().substr(c_.pos(), 12);
    if (upper(ahead) == "LOOKUP_TABLE") {
      c_.token("LOOKUP_TABLE");
      c_.token("the table name");
      end_keyword_line("LOOKUP_TABLE");
    } else {
      c_.seek(before);
    }
  }

  // FIELD name n, then n arrays "name components tuples type" (tuples must match `expected` when given: the
  // arrays of POINT_DATA or CELL_DATA, which are kept; the dataset's own FIELD is read past).
  void read_field(std::optional<uint64_t> expected, bool cell_data) {
    c_.token("the field name");
    const int64_t arrays = c_.next_int("the number of field arrays");
    if (arrays < 0) c_.fail("expected a non-negative number of field arrays");
    end_keyword_line("FIELD");
    c_.check_count(static_cast<uint64_t>(arrays), 8, "field arrays");
    for (int64_t a = 0; a < arrays; ++a) {
      NamedArray array{std::string(c_.token("a field array name")), false, {}};
      const int64_t components = c_.next_int("the number of components");
      const int64_t tuples = c_.next_int("the number of tuples");
      if (components < 1 || tuples < 0) c_.fail("expected positive components and non-negative tuples");
      const ValueType type = type_token("the field array data type");
      end_keyword_line("the field array header");
      if (expected && static_cast<uint64_t>(tuples) != *expected) {
        c_.fail("expected " + std::to_string(*expected) + " tuples in field array " + quoted(array.name) + ", found " +
                std::to_string(tuples));
      }
      array.integer_type = type.integer;
      c_.check_count(static_cast<uint64_t>(components), 1, "components");
      c_.check_count(static_cast<uint64_t>(tuples), 1, "tuples");
      read_array(array, static_cast<uint64_t>(components) * static_cast<uint64_t>(tuples), type,
                 static_cast<int>(std::min<int64_t>(components, INT32_MAX)));
      if (expected) keep(array, cell_data, DataKind::kField, static_cast<int>(components));
      if (expected && cell_data && components == 1) cell_arrays_.push_back(std::move(array));
      skip_metadata_if_next();
    }
  }

  // `count` values, `components` a row; an error names the array and the row.
  void read_array(NamedArray& array, uint64_t count, const ValueType& type, int components) {
    check_array_size(count, type, "data values");
    array.values.resize(count);
    size_t i = 0;
    try {
      for (; i < array.values.size(); ++i) array.values[i] = real(type, "a data value");
    } catch (ParseError& e) {
      e.message +=
          " (array " + quoted(array.name) + ", row " + std::to_string(i / static_cast<size_t>(components)) + ")";
      throw;
    }
  }

  // A POINT_DATA or CELL_DATA array for ReadResult::data_arrays (a copy: cell scalars also serve as regions).
  void keep(const NamedArray& array, bool cell_data, DataKind kind, int components) {
    RawArray raw;
    raw.array = {array.name, cell_data ? DataLocation::kTriangle : DataLocation::kVertex, kind, components,
                 array.values};
    m_.add_array(std::move(raw));
    if (cell_data) cell_ids_ = true;
  }

  void skip_values(uint64_t count, const ValueType& type) {
    check_array_size(count, type, "data values");
    if (binary_) {
      c_.skip_bytes(count * type.bytes, "data values");
      return;
    }
    for (uint64_t i = 0; i < count; ++i) c_.next_real("a data value");
  }

  // METADATA blocks (version 5) end at an empty line.
  void skip_metadata() {
    c_.expect_line_end("METADATA");
    while (c_.remaining() > 0) {
      const bool blank = c_.at_line_end();
      c_.next_line();
      if (blank) return;
    }
  }
  void skip_metadata_if_next() {
    const size_t before = c_.pos();
    c_.skip_whitespace();
    if (upper(c_.data().substr(c_.pos(), 8)) == "METADATA") {
      c_.token("METADATA");
      skip_metadata();
    } else {
      c_.seek(before);
    }
  }

  // ---- faces ----

  const NamedArray* region_array() const {
    for (const char* wanted : {"region", "gmsh:physical", "CellEntityIds"}) {
      for (const auto& array : cell_arrays_) {
        if (array.name == wanted) return &array;
      }
    }
    for (const auto& array : cell_arrays_) {
      if (array.integer_type) return &array;
    }
    return nullptr;
  }

  void build() {
    if (!have_points_) c_.fail_here("expected POINTS, found end of file");
    if (!polydata_ && cell_types_.size() != cells_.size()) c_.fail_here("expected CELL_TYPES, found end of file");
    const NamedArray* regions = region_array();
    if (regions) {
      for (double v : regions->values) {
        if (v != std::floor(v) || std::abs(v) > 2147483647.0) {
          c_.fail_here("cell array " + quoted(regions->name) + " holds " + std::to_string(v) +
                       ", not an integer region");
        }
      }
      m_.has_regions = true;
      m_.notes.push_back("regions from cell data array " + quoted(regions->name));
    }
    auto region_of = [&](size_t cell) { return regions ? static_cast<int32_t>(regions->values[cell]) : 0; };
    if (!polydata_) {
      for (size_t i = 0; i < cells_.size(); ++i) add_cell(cells_, i, cell_types_[i], region_of(i), i);
      return;
    }
    constexpr int64_t kPolyTypes[4] = {1, 3, 7, 6};  // vertices, lines, polygons, strips
    size_t base = 0;
    for (int s = 0; s < 4; ++s) {
      for (size_t i = 0; i < poly_[s].size(); ++i) add_cell(poly_[s], i, kPolyTypes[s], region_of(base + i), base + i);
      base += poly_[s].size();
    }
  }

  void add_cell(const CellArray& cells, size_t i, int64_t type, int32_t region, size_t cell_index) {
    add_faces(cells, i, type, region, cell_index);
    if (cell_ids_) m_.triangle_ids.resize(m_.triangles.size(), static_cast<int64_t>(cell_index));
  }

  void add_faces(const CellArray& cells, size_t i, int64_t type, int32_t region, size_t cell_index) {
    const int64_t* v = cells.connectivity.data() + cells.offsets[i];
    const int64_t k = cells.offsets[i + 1] - cells.offsets[i];
    auto at = [&](int j) { return static_cast<Index>(v[j]); };
    auto expect_points = [&](int64_t want) {
      if (k != want) {
        c_.fail_here("cell " + std::to_string(cell_index) + " of type " + std::to_string(type) + " has " +
                     std::to_string(k) + " points, expected " + std::to_string(want));
      }
    };
    switch (type) {
      case 5:
        expect_points(3);
        m_.add_triangle(at(0), at(1), at(2), region);
        return;
      case 9:
        expect_points(4);
        m_.add_quad(at(0), at(1), at(2), at(3), region);
        return;
      case 8:  // pixel: corners in x-then-y order
        expect_points(4);
        m_.add_quad(at(0), at(1), at(3), at(2), region);
        return;
      case 7:
        if (k == 3) {
          m_.add_triangle(at(0), at(1), at(2), region);
        } else if (k == 4) {
          m_.add_quad(at(0), at(1), at(2), at(3), region);
        } else {
          m_.skip("polygons with more than 4 corners");
        }
        return;
      case 6:
        for (int j = 0; j + 2 < k; ++j) {
          j % 2 == 0 ? m_.add_triangle(at(j), at(j + 1), at(j + 2), region)
                     : m_.add_triangle(at(j + 1), at(j), at(j + 2), region);
        }
        return;
      default: {
        const char* name = cell_type_name(type);
        m_.skip(name ? name : "cells of VTK type " + std::to_string(type));
      }
    }
  }

  Cursor& c_;
  RawMesh& m_;
  int version_major_ = 0;
  bool binary_ = false;
  bool polydata_ = false;
  bool have_points_ = false;
  CellArray cells_;
  std::vector<int64_t> cell_types_;
  CellArray poly_[4];
  std::vector<NamedArray> cell_arrays_;
  bool cell_ids_ = false;  // some cell array is kept: each triangle records its cell
};

}  // namespace

void read_vtk(Cursor& cursor, RawMesh& mesh) { VtkReader(cursor, mesh).run(); }

}  // namespace quadify::io::detail
