// Gmsh .msh 4.1 and 2.2, ASCII and binary (https://gmsh.info/doc/texinfo/gmsh.html#MSH-file-format).
#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <utility>

#include "reader_support.hpp"

namespace quadify::io::detail {
namespace {

// ---- element types ----

struct ElementType {
  int nodes = 0;  // 0: unknown to us
  const char* name = "";
};

ElementType element_type(int64_t type) {
  switch (type) {
    case 1:
      return {2, "line elements"};
    case 2:
      return {3, "triangles"};
    case 3:
      return {4, "quads"};
    case 4:
      return {4, "tetrahedra"};
    case 5:
      return {8, "hexahedra"};
    case 6:
      return {6, "prisms"};
    case 7:
      return {5, "pyramids"};
    case 8:
      return {3, "second-order line elements"};
    case 9:
      return {6, "second-order triangles"};
    case 10:
      return {9, "second-order quads (9 nodes)"};
    case 11:
      return {10, "second-order tetrahedra"};
    case 12:
      return {27, "second-order hexahedra (27 nodes)"};
    case 13:
      return {18, "second-order prisms (18 nodes)"};
    case 14:
      return {14, "second-order pyramids (14 nodes)"};
    case 15:
      return {1, "point elements"};
    case 16:
      return {8, "second-order quads (8 nodes)"};
    case 17:
      return {20, "second-order hexahedra (20 nodes)"};
    case 18:
      return {15, "second-order prisms (15 nodes)"};
    case 19:
      return {13, "second-order pyramids (13 nodes)"};
    case 20:
      return {9, "third-order triangles (9 nodes)"};
    case 21:
      return {10, "third-order triangles"};
    case 22:
      return {12, "fourth-order triangles (12 nodes)"};
    case 23:
      return {15, "fourth-order triangles"};
    case 24:
      return {15, "fifth-order triangles (15 nodes)"};
    case 25:
      return {21, "fifth-order triangles"};
    case 26:
      return {4, "third-order line elements"};
    case 27:
      return {5, "fourth-order line elements"};
    case 28:
      return {6, "fifth-order line elements"};
    case 29:
      return {20, "third-order tetrahedra"};
    case 30:
      return {35, "fourth-order tetrahedra"};
    case 31:
      return {56, "fifth-order tetrahedra"};
    default:
      return {};
  }
}

constexpr int kLine = 1, kTriangle = 2, kQuad = 3;
constexpr int kMaxElementNodes = 56;

// ---- the reader ----

class MshReader {
 public:
  MshReader(Cursor& cursor, RawMesh& mesh) : c_(cursor), m_(mesh) {}

  void run() {
    c_.skip_whitespace();
    if (section_name() != "MeshFormat") c_.fail("expected $MeshFormat at the start of a Gmsh .msh file");
    read_format();
    bool have_elements = false;
    while (!c_.at_end()) {
      const std::string name = section_name();
      if (name == "PhysicalNames") {
        read_physical_names();
      } else if (name == "Entities" && version_4_) {
        read_entities();
      } else if (name == "Nodes") {
        if (nodes_) c_.fail("a second $Nodes section");
        version_4_ ? read_nodes_41() : read_nodes_22();
      } else if ((name == "NodeData" || name == "ElementData") && nodes_) {
        read_data(name == "ElementData");
      } else if (name == "NodeData" || name == "ElementData") {  // its node tags cannot be told yet
        skip_section(name);
        m_.notes.push_back("skipped a $" + name + " section before $Nodes");
      } else if (name == "Elements") {
        if (!nodes_) c_.fail("$Elements before $Nodes");
        if (have_elements) c_.fail("a second $Elements section");
        version_4_ ? read_elements_41() : read_elements_22();
        have_elements = true;
      } else {
        skip_section(name);
      }
    }
    if (!nodes_) c_.fail_here("expected a $Nodes section, found end of file");
    if (!have_elements) c_.fail_here("expected an $Elements section, found end of file");
  }

 private:
  // "$Name" on its own line; returns Name and moves past the line.
  std::string section_name() {
    const std::string_view tok = c_.line_token("a section header like $Nodes");
    if (tok.size() < 2 || tok[0] != '$') c_.fail("expected a section header like $Nodes, found " + quoted(tok));
    c_.expect_line_end("the section header");
    return std::string(tok.substr(1));
  }

  void expect_section_end(std::string_view name) {
    const std::string want = "$End" + std::string(name);
    const std::string_view tok = c_.token(want);
    if (tok != want) c_.fail("expected " + want + ", found " + quoted(tok));
    c_.expect_line_end(want);
  }

  void skip_section(const std::string& name) {
    const std::string end = "\n$End" + name;
    const size_t at = c_.data().find(end, c_.pos() - 1);
    if (at == std::string_view::npos) c_.fail("section $" + name + " has no $End" + name);
    c_.seek(at + 1);
    c_.next_line();
  }

  void read_format() {
    const std::string_view version = c_.line_token("the format version");
    if (version == "4.1") {
      version_4_ = true;
    } else if (version == "2.2" || version == "2.1" || version == "2.0" || version == "2") {
      version_4_ = false;
    } else {
      c_.fail("expected format version 4.1 or 2.2, found " + quoted(version) + " (unsupported)");
    }
    const int64_t file_type = c_.line_int("the file type (0 ASCII, 1 binary)");
    if (file_type != 0 && file_type != 1) c_.fail("expected file type 0 or 1, found " + std::to_string(file_type));
    const int64_t data_size = c_.line_int("the data size");
    if (data_size != 8 && data_size != 4) c_.fail("expected data size 8 or 4, found " + std::to_string(data_size));
    size_bytes_ = static_cast<int>(data_size);
    c_.expect_line_end("the data size");
    binary_ = file_type == 1;
    if (binary_) {
      c_.use_byte_offsets();
      const auto one = c_.binary<int32_t>(false, "the binary endianness check (int 1)");
      if (one == 0x01000000) {
        swap_ = true;
      } else if (one != 1) {
        c_.fail("expected the int 1 after the binary format line, found " + std::to_string(one));
      }
    }
    expect_section_end("MeshFormat");
  }

  void read_physical_names() {
    const int64_t count = c_.line_int("the number of physical names");
    c_.expect_line_end("the number of physical names");
    if (count < 0) c_.fail("expected a non-negative number of physical names");
    c_.check_count(static_cast<uint64_t>(count), 6, "physical names");
    for (int64_t i = 0; i < count; ++i) {
      const int64_t dim = c_.line_int("the physical group dimension");
      const int64_t tag = c_.line_int("the physical tag");
      std::string_view name = c_.rest_of_line();
      while (!name.empty() && Cursor::is_space(name.front())) name.remove_prefix(1);
      if (name.size() >= 2 && name.front() == '"' && name.back() == '"') name = name.substr(1, name.size() - 2);
      if (dim == 2) m_.region_names[static_cast<int32_t>(tag)] = std::string(name);
      if (dim == 1) m_.edge_tag_names[static_cast<int32_t>(tag)] = std::string(name);
    }
    expect_section_end("PhysicalNames");
  }

  // ---- numbers, ASCII or binary ----

  uint64_t count(std::string_view what) {  // a size_t in binary 4.1, a non-negative integer in ASCII
    if (binary_) {
      return size_bytes_ == 8 ? c_.binary<uint64_t>(swap_, what) : c_.binary<uint32_t>(swap_, what);
    }
    const int64_t value = c_.line_int(what);
    if (value < 0) c_.fail("expected " + std::string(what) + " (non-negative), found " + std::to_string(value));
    return static_cast<uint64_t>(value);
  }
  int64_t integer(std::string_view what) { return binary_ ? c_.binary<int32_t>(swap_, what) : c_.line_int(what); }
  double real(std::string_view what) {
    if (!binary_) return c_.line_real(what);
    const auto value = c_.binary<double>(swap_, what);
    if (!std::isfinite(value)) c_.fail("expected " + std::string(what) + " (a finite number)");
    return value;
  }
  void line_end(std::string_view after) {
    if (!binary_) c_.expect_line_end(after);
  }
  [[noreturn]] void fail(const std::string& message) { binary_ ? c_.fail(message) : c_.fail(message); }

  // ---- 4.1 ----

  void read_entities() {
    uint64_t counts[4];
    for (int dim = 0; dim < 4; ++dim) counts[dim] = count("the number of entities");
    line_end("the entity counts");
    for (int dim = 0; dim < 4; ++dim) {
      c_.check_count(counts[dim], binary_ ? 4 + 24 + size_bytes_ : 10, "entities");
      for (uint64_t i = 0; i < counts[dim]; ++i) {
        const int64_t tag = integer("an entity tag");
        for (int k = 0; k < (dim == 0 ? 3 : 6); ++k) real("an entity bounding box coordinate");
        const uint64_t physical_count = count("the number of physical tags");
        c_.check_count(physical_count, binary_ ? 4 : 2, "physical tags");
        for (uint64_t p = 0; p < physical_count; ++p) {
          const int64_t physical = integer("a physical tag");
          if (p == 0) {
            entity_physical_[{dim, tag}] = static_cast<int32_t>(physical);
          } else if (p == 1 && (dim == 1 || dim == 2)) {
            m_.notes.push_back("entity " + std::to_string(tag) + " of dimension " + std::to_string(dim) +
                               " is in several physical groups; used the first");
          }
        }
        if (dim > 0) {
          const uint64_t bounding = count("the number of bounding entities");
          c_.check_count(bounding, binary_ ? 4 : 2, "bounding entities");
          for (uint64_t b = 0; b < bounding; ++b) integer("a bounding entity tag");
        }
        line_end("the entity");
      }
    }
    expect_section_end("Entities");
  }

  void read_nodes_41() {
    const uint64_t blocks = count("the number of node blocks");
    const uint64_t total = count("the number of nodes");
    count("the smallest node tag");
    count("the largest node tag");
    line_end("the $Nodes header");
    const size_t min_bytes = binary_ ? size_bytes_ + 24 : 8;
    c_.check_count(total, min_bytes, "nodes");
    c_.check_count(blocks, binary_ ? 12 + size_bytes_ : 8, "node blocks");
    check_index_range(c_, total, "nodes");
    m_.vertices.reserve(total);
    nodes_ = std::make_unique<TagMap>(total);
    std::vector<int64_t> tags;
    for (uint64_t b = 0; b < blocks; ++b) {
      const int64_t dim = integer("the entity dimension");
      integer("the entity tag");
      const int64_t parametric = integer("the parametric flag");
      const uint64_t n = count("the number of nodes in the block");
      line_end("the node block header");
      if (dim < 0 || dim > 3) fail("expected an entity dimension 0 to 3, found " + std::to_string(dim));
      if (n > total - m_.vertices.size())
        fail("node blocks hold more nodes than the header's " + std::to_string(total));
      c_.check_count(n, min_bytes, "nodes in the block");
      tags.resize(n);
      const int params = parametric != 0 ? static_cast<int>(dim) : 0;
      if (binary_ && !swap_ && size_bytes_ == 8 && params == 0) {
        read_node_block_binary(tags);
        continue;
      }
      for (uint64_t i = 0; i < n; ++i) {
        tags[i] = binary_ ? static_cast<int64_t>(count("a node tag")) : c_.line_int("a node tag");
        line_end("the node tag");
      }
      for (uint64_t i = 0; i < n; ++i) {
        const double x = real("the x coordinate"), y = real("the y coordinate"), z = real("the z coordinate");
        for (int p = 0; p < params; ++p) real("a parametric coordinate");
        line_end("the node coordinates");
        add_node(tags[i], {x, y, z});
      }
    }
    if (m_.vertices.size() != total) {
      fail("expected " + std::to_string(total) + " nodes, found " + std::to_string(m_.vertices.size()));
    }
    expect_section_end("Nodes");
  }

  void add_node(int64_t tag, const std::array<double, 3>& p) {
    if (!nodes_->insert(tag, static_cast<Index>(m_.vertices.size()))) {
      fail("node tag " + std::to_string(tag) + " appears twice");
    }
    m_.vertices.push_back(p);
  }

  // A binary block in this machine's order with 8-byte tags and no parametric coordinates, copied as it lies:
  // the tags, then x, y, z of each node.
  void read_node_block_binary(std::vector<int64_t>& tags) {
    const size_t n = tags.size();
    if (n == 0) return;  // an empty block (and memcpy must not see the empty vector's null data())
    c_.need_bytes(8 * n, "the node tags of the block");
    std::memcpy(tags.data(), c_.data().data() + c_.pos(), 8 * n);
    c_.skip_bytes(8 * n, "the node tags of the block");
    c_.need_bytes(24 * n, "the node coordinates of the block");
    const size_t start = c_.pos();
    const char* bytes = c_.data().data() + start;
    for (size_t i = 0; i < n; ++i) {
      std::array<double, 3> p;
      std::memcpy(p.data(), bytes + 24 * i, 24);
      if (!std::isfinite(p[0] + p[1] + p[2])) {
        c_.seek(start + 24 * i);  // the value-by-value reader words the error, at the same byte
        real("the x coordinate"), real("the y coordinate"), real("the z coordinate");
      }
      if (!nodes_->insert(tags[i], static_cast<Index>(m_.vertices.size()))) {
        c_.seek(start + 24 * i + 16);  // where the value-by-value reader's error points
        c_.mark();
        fail("node tag " + std::to_string(tags[i]) + " appears twice");
      }
      m_.vertices.push_back(p);
    }
    c_.seek(start + 24 * n);
  }

  void read_elements_41() {
    const uint64_t blocks = count("the number of element blocks");
    const uint64_t total = count("the number of elements");
    count("the smallest element tag");
    count("the largest element tag");
    line_end("the $Elements header");
    c_.check_count(total, binary_ ? 2 * size_bytes_ : 4, "elements");
    c_.check_count(blocks, binary_ ? 12 + size_bytes_ : 8, "element blocks");
    m_.triangles.reserve(total);  // mostly triangles in the files we read; bounded by the file size
    m_.triangle_regions.reserve(total);
    uint64_t seen = 0;
    for (uint64_t b = 0; b < blocks; ++b) {
      const int64_t dim = integer("the entity dimension");
      const int64_t entity = integer("the entity tag");
      const int64_t type = integer("the element type");
      const uint64_t n = count("the number of elements in the block");
      line_end("the element block header");
      if (n > total - seen) fail("element blocks hold more elements than the header's " + std::to_string(total));
      seen += n;
      const ElementType info = element_type(type);
      if (info.nodes == 0) {
        if (binary_) fail("unknown element type " + std::to_string(type) + " (cannot tell its size)");
        c_.check_count(n, 2, "elements");
        for (uint64_t i = 0; i < n; ++i) c_.next_line();
        m_.skip("elements of unknown type " + std::to_string(type), n);
        continue;
      }
      c_.check_count(n, binary_ ? (info.nodes + 1) * size_bytes_ : 2 * (info.nodes + 1), "elements in the block");
      const auto physical = entity_physical_.find({static_cast<int>(dim), entity});
      const bool has_physical = physical != entity_physical_.end();
      const int32_t physical_tag = has_physical ? physical->second : 0;
      Index corners[kMaxElementNodes];
      for (uint64_t i = 0; i < n; ++i) {
        const int64_t element_tag =
            binary_ ? static_cast<int64_t>(count("an element tag")) : c_.line_int("an element tag");
        read_element_nodes(info, element_tag, corners);
        add_element(static_cast<int>(type), info, corners, has_physical, physical_tag, element_tag);
      }
    }
    if (seen != total) fail("expected " + std::to_string(total) + " elements, found " + std::to_string(seen));
    expect_section_end("Elements");
  }

  // The node tags of one element (the rest of its line in ASCII), as vertex indices.
  void read_element_nodes(const ElementType& info, int64_t element_tag, Index* corners) {
    for (int k = 0; k < info.nodes; ++k) {
      int64_t tag;
      if (binary_) {
        tag = version_4_ ? static_cast<int64_t>(count("a node tag")) : c_.binary<int32_t>(swap_, "a node tag");
      } else {
        if (c_.at_line_end()) {
          c_.mark();
          c_.fail("expected " + std::to_string(info.nodes) + " node tags, found " + std::to_string(k));
        }
        tag = c_.line_int("a node tag");
      }
      const Index index = nodes_->find(tag);
      if (index == TagMap::kAbsent) {
        fail("element " + std::to_string(element_tag) + " refers to node tag " + std::to_string(tag) +
             ", which is not in $Nodes");
      }
      corners[k] = index;
    }
    if (!binary_) {
      if (!c_.at_line_end()) {
        c_.mark();
        c_.fail("expected " + std::to_string(info.nodes) + " node tags, found more");
      }
      c_.end_line();
    }
  }

  void add_element(int type, const ElementType& info, const Index* v, bool has_physical, int32_t physical,
                   int64_t element_tag) {
    if (type == kTriangle || type == kQuad) {
      if (has_physical) m_.has_regions = true;
      const int32_t region = has_physical ? physical : 0;
      if (type == kTriangle) {
        m_.add_triangle(v[0], v[1], v[2], region);
        m_.triangle_ids.push_back(element_tag);  // for $ElementData
      } else {
        m_.add_quad(v[0], v[1], v[2], v[3], region);
      }
    } else if (type == kLine && has_physical) {
      m_.tagged_edges.push_back({v[0], v[1], physical});
    } else if (type == kLine) {
      m_.skip("line elements outside physical lines");
    } else {
      m_.skip(info.name);
    }
  }

  // ---- $NodeData and $ElementData (both versions) ----

  // String tags (the first is the name), real tags (the time), integer tags (time step, components, rows, ...),
  // then rows of a tag and its values (binary: an int tag and doubles).
  void read_data(bool element_data) {
    const std::string section = element_data ? "ElementData" : "NodeData";
    const int64_t strings = count_22("the number of string tags");
    c_.check_count(static_cast<uint64_t>(strings), 1, "string tags");
    std::string name;
    for (int64_t i = 0; i < strings; ++i) {
      std::string_view tag = c_.rest_of_line();
      while (!tag.empty() && Cursor::is_space(tag.front())) tag.remove_prefix(1);
      if (tag.size() >= 2 && tag.front() == '"' && tag.back() == '"') tag = tag.substr(1, tag.size() - 2);
      if (i == 0) name = tag;
    }
    if (name.empty()) name = section + " " + std::to_string(m_.arrays.size());
    const int64_t reals = count_22("the number of real tags");
    c_.check_count(static_cast<uint64_t>(reals), 2, "real tags");
    for (int64_t i = 0; i < reals; ++i) {
      c_.line_real("a real tag");
      c_.expect_line_end("the real tag");
    }
    const int64_t integers = count_22("the number of integer tags");
    c_.check_count(static_cast<uint64_t>(integers), 2, "integer tags");
    std::vector<int64_t> tags;
    for (int64_t i = 0; i < integers; ++i) {
      tags.push_back(c_.line_int("an integer tag"));
      c_.expect_line_end("the integer tag");
    }
    const std::string array = "array " + quoted(name);
    if (tags.size() < 3) c_.fail(array + ": expected 3 integer tags (time step, components, rows)");
    const int64_t components = tags[1], rows = tags[2];
    if (components < 1 || components > 9) {
      c_.fail(array + ": expected 1 to 9 components, found " + std::to_string(components));
    }
    if (rows < 0) c_.fail(array + ": expected a non-negative number of rows, found " + std::to_string(rows));
    const auto width = static_cast<size_t>(components);
    c_.check_count(static_cast<uint64_t>(rows), binary_ ? 4 + 8 * width : 2 * (width + 1), "data rows");
    RawArray raw;
    raw.array.name = name;
    raw.array.location = element_data ? DataLocation::kTriangle : DataLocation::kVertex;
    raw.array.kind = components == 3   ? DataKind::kVectors
                     : components == 9 ? DataKind::kTensor
                     : components == 1 ? DataKind::kScalars
                                       : DataKind::kField;
    raw.array.components = static_cast<int>(components);
    raw.array.values.resize(static_cast<size_t>(rows) * width);
    raw.items.resize(static_cast<size_t>(rows));
    int64_t r = 0;
    try {
      for (; r < rows; ++r) {
        const int64_t tag = binary_ ? c_.binary<int32_t>(swap_, "a row's tag")
                                    : c_.line_int(element_data ? "an element tag" : "a node tag");
        for (size_t k = 0; k < width; ++k) raw.array.values[static_cast<size_t>(r) * width + k] = real("a value");
        line_end("the row");
        if (element_data) {
          raw.items[static_cast<size_t>(r)] = tag;
        } else {
          const Index v = nodes_->find(tag);
          if (v == TagMap::kAbsent) fail("node tag " + std::to_string(tag) + ", which is not in $Nodes");
          raw.items[static_cast<size_t>(r)] = v;
        }
      }
    } catch (ParseError& e) {
      e.message += " (" + array + ", row " + std::to_string(r) + ")";
      throw;
    }
    expect_section_end(section);
    m_.add_array(std::move(raw));
  }

  // ---- 2.2 ----

  void read_nodes_22() {
    const uint64_t total = count_22("the number of nodes");
    const size_t min_bytes = binary_ ? 28 : 8;
    c_.check_count(total, min_bytes, "nodes");
    check_index_range(c_, total, "nodes");
    m_.vertices.reserve(total);
    nodes_ = std::make_unique<TagMap>(total);
    for (uint64_t i = 0; i < total; ++i) {
      const int64_t tag = integer("a node tag");
      const double x = real("the x coordinate"), y = real("the y coordinate"), z = real("the z coordinate");
      line_end("the node");
      if (!nodes_->insert(tag, static_cast<Index>(i))) fail("node tag " + std::to_string(tag) + " appears twice");
      m_.vertices.push_back({x, y, z});
    }
    expect_section_end("Nodes");
  }

  uint64_t count_22(std::string_view what) {  // the count line of a 2.2 section is ASCII even in binary files
    const int64_t value = c_.line_int(what);
    if (value < 0) c_.fail("expected " + std::string(what) + " (non-negative), found " + std::to_string(value));
    c_.expect_line_end(what);
    return static_cast<uint64_t>(value);
  }

  void read_elements_22() {
    const uint64_t total = count_22("the number of elements");
    c_.check_count(total, binary_ ? 12 : 8, "elements");
    m_.triangles.reserve(total);
    m_.triangle_regions.reserve(total);
    Index corners[kMaxElementNodes];
    if (binary_) {
      uint64_t seen = 0;
      while (seen < total) {
        const int64_t type = integer("the element type of a block");
        const int64_t n = integer("the number of elements in the block");
        const int64_t tag_count = integer("the number of tags");
        const ElementType info = element_type(type);
        if (info.nodes == 0) fail("unknown element type " + std::to_string(type) + " (cannot tell its size)");
        if (n < 0 || static_cast<uint64_t>(n) > total - seen) fail("element block larger than the header's count");
        if (tag_count < 0 || tag_count > 1000)
          fail("expected a small number of tags, found " + std::to_string(tag_count));
        c_.need_bytes(static_cast<size_t>(n) * 4 * (1 + tag_count + info.nodes), "the element block");
        for (int64_t i = 0; i < n; ++i) {
          const int64_t element_tag = integer("an element tag");
          int64_t physical = 0;
          for (int64_t t = 0; t < tag_count; ++t) {
            const int64_t value = integer("an element tag value");
            if (t == 0) physical = value;
          }
          read_element_nodes(info, element_tag, corners);
          add_element(static_cast<int>(type), info, corners, physical != 0, static_cast<int32_t>(physical),
                      element_tag);
        }
        seen += static_cast<uint64_t>(n);
      }
    } else {
      for (uint64_t i = 0; i < total; ++i) {
        const int64_t element_tag = c_.line_int("an element tag");
        const int64_t type = c_.line_int("the element type");
        const int64_t tag_count = c_.line_int("the number of tags");
        if (tag_count < 0) c_.fail("expected a non-negative number of tags, found " + std::to_string(tag_count));
        int64_t physical = 0;
        for (int64_t t = 0; t < tag_count; ++t) {
          const int64_t value = c_.line_int("an element tag value");
          if (t == 0) physical = value;
        }
        const ElementType info = element_type(type);
        if (info.nodes == 0) {
          c_.next_line();
          m_.skip("elements of unknown type " + std::to_string(type));
          continue;
        }
        read_element_nodes(info, element_tag, corners);
        add_element(static_cast<int>(type), info, corners, physical != 0, static_cast<int32_t>(physical), element_tag);
      }
    }
    expect_section_end("Elements");
  }

  Cursor& c_;
  RawMesh& m_;
  bool version_4_ = true;
  bool binary_ = false;
  bool swap_ = false;
  int size_bytes_ = 8;
  std::unique_ptr<TagMap> nodes_;
  std::map<std::pair<int, int64_t>, int32_t> entity_physical_;  // (dim, entity tag) -> first physical tag
};

}  // namespace

void read_msh(Cursor& cursor, RawMesh& mesh) { MshReader(cursor, mesh).run(); }

}  // namespace quadify::io::detail
