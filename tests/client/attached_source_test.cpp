// Data arrays of a mesh file as attached fields (attached_source.hpp), and the point-data:/cell-data: specs.
#include "attached_source.hpp"

#include <gtest/gtest.h>

#include "field_spec.hpp"

namespace quadify::client {
namespace {

io::DataArray array(std::string name, io::DataLocation location, io::DataKind kind, int components,
                    std::vector<double> values) {
  io::DataArray a;
  a.name = std::move(name);
  a.location = location;
  a.kind = kind;
  a.components = components;
  a.values = std::move(values);
  return a;
}

TEST(AttachedSource, SpecsNameTheArrayAndOptionallyTheKind) {
  std::string error;
  const auto cell = parse_field_spec("cell-data:von mises:tensor", error);
  ASSERT_TRUE(cell) << error;
  EXPECT_EQ(cell->kind, FieldKind::kAttached);
  EXPECT_EQ(cell->attached.location, io::DataLocation::kTriangle);
  EXPECT_EQ(cell->attached.name, "von mises");
  EXPECT_EQ(cell->attached.kind, AttachedField::Kind::kTensor);
  const auto point = parse_field_spec("point-data:a:b", error);  // ":b" is part of the name
  ASSERT_TRUE(point) << error;
  EXPECT_EQ(point->attached.location, io::DataLocation::kVertex);
  EXPECT_EQ(point->attached.name, "a:b");
  EXPECT_FALSE(point->attached.kind);
  EXPECT_FALSE(parse_field_spec("cell-data:", error));
  EXPECT_NE(error.find("needs the name of a data array"), std::string::npos) << error;
}

TEST(AttachedSource, TensorsAreReorderedToTheProtosOrder) {
  const std::vector<io::DataArray> arrays = {
      array("full", io::DataLocation::kTriangle, io::DataKind::kTensor, 9, {1, 2, 3, 4, 5, 6, 7, 8, 9}),
      array("six", io::DataLocation::kTriangle, io::DataKind::kTensor6, 6, {1, 2, 3, 4, 5, 6}),
      array("dir", io::DataLocation::kVertex, io::DataKind::kVectors, 3, {1, 0, 0, 0, 1, 0, 0, 0, 1})};
  AttachedField out;
  ASSERT_TRUE(attached_from_arrays(arrays, {io::DataLocation::kTriangle, "full", {}}, "f.vtk", 3, 1, out).is_ok());
  EXPECT_EQ(out.kind, AttachedField::Kind::kTensor);
  EXPECT_EQ(out.at, AttachedField::At::kTriangle);
  ASSERT_EQ(out.components, 6);
  // Row-major [[1 2 3] [4 5 6] [7 8 9]]: xx 1, yy 5, zz 9, yz (6+8)/2, xz (3+7)/2, xy (2+4)/2.
  EXPECT_EQ(out.values, (std::vector<double>{1, 5, 9, 7, 5, 3}));
  ASSERT_TRUE(attached_from_arrays(arrays, {io::DataLocation::kTriangle, "six", {}}, "f.vtk", 3, 1, out).is_ok());
  EXPECT_EQ(out.values, (std::vector<double>{1, 2, 3, 5, 6, 4}));  // VTK's xx yy zz xy yz xz
  ASSERT_TRUE(attached_from_arrays(arrays, {io::DataLocation::kVertex, "dir", {}}, "f.vtk", 3, 1, out).is_ok());
  EXPECT_EQ(out.kind, AttachedField::Kind::kVector);
  EXPECT_EQ(out.at, AttachedField::At::kVertex);
  EXPECT_EQ(out.values, arrays[2].values);
}

TEST(AttachedSource, FaultsNameTheFileAndTheArray) {
  const std::vector<io::DataArray> arrays = {
      array("temperature", io::DataLocation::kVertex, io::DataKind::kScalars, 1, {1, 2, 3}),
      array("dir", io::DataLocation::kVertex, io::DataKind::kVectors, 3, {1, 0, 0, 0, 1, 0}),
      array("stress", io::DataLocation::kTriangle, io::DataKind::kField, 4, {1, 2, 3, 4})};
  AttachedField out;
  auto message = [&](const AttachedSpec& spec) {
    const Status status = attached_from_arrays(arrays, spec, "r.vtk", 3, 1, out);
    EXPECT_FALSE(status.is_ok());
    return status.faults().empty() ? status.message() : status.faults()[0].message;
  };
  EXPECT_EQ(message({io::DataLocation::kVertex, "strain", {}}),
            "r.vtk has no point-data array 'strain'; it has 'temperature', 'dir'");
  EXPECT_NE(message({io::DataLocation::kVertex, "temperature", {}}).find("a scalar has no direction"),
            std::string::npos);
  EXPECT_NE(message({io::DataLocation::kVertex, "dir", {}}).find("2 rows, but the mesh has 3 vertices"),
            std::string::npos);
  EXPECT_NE(message({io::DataLocation::kTriangle, "stress", AttachedField::Kind::kTensor})
                .find("4 components; a tensor field needs 3"),
            std::string::npos);
}

}  // namespace
}  // namespace quadify::client
