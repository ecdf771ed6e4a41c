// The pipeline's retriangulate option (issue 13): what it refuses before any retriangulation runs. What flip and
// remesh make is tested in flip_test.cpp and remesh_test.cpp.
#include <gtest/gtest.h>

#include <string>

#include "fixtures.hpp"
#include "quadify/option_names.hpp"
#include "quadify/pipeline.hpp"
#include "surface_meshes.hpp"

namespace quadify {
namespace {

// The message of the first fault of kind kBadOption, or "" when there is none.
std::string bad_option_message(const ConvertResult& result) {
  for (const Fault& fault : result.status.faults())
    if (fault.kind == FaultKind::kBadOption) return fault.message;
  return "";
}

AttachedField attached_per(AttachedField::At at, const TriMesh& mesh) {
  AttachedField field;
  field.at = at;
  field.kind = AttachedField::Kind::kVector;
  field.components = 2;
  const size_t n = at == AttachedField::At::kVertex ? mesh.vertices.size() : mesh.triangles.size();
  for (size_t k = 0; k < n; ++k) field.values.insert(field.values.end(), {1.0, 0.0});
  return field;
}

TEST(Retriangulate, AnAttachedFieldThatCannotFollowIsRefusedByName) {
  const TriMesh mesh = testing::structured_grid(4, 4);
  struct Case {
    Retriangulation method;
    AttachedField::At at;
    bool refused;
  };
  const Case cases[] = {
      {Retriangulation::kFlip, AttachedField::At::kTriangle, true},    // the triangles change
      {Retriangulation::kFlip, AttachedField::At::kVertex, false},     // the vertices stay
      {Retriangulation::kRemesh, AttachedField::At::kTriangle, true},  // both change
      {Retriangulation::kRemesh, AttachedField::At::kVertex, true},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(std::string(option_name(c.method)) +
                 (c.at == AttachedField::At::kVertex ? " per vertex" : " per triangle"));
    ConvertOptions options;
    options.retriangulate = c.method;
    options.field.source = FieldSource::kAttached;
    options.field.attached = attached_per(c.at, mesh);
    FaultList faults;
    check_options(options, faults);
    const std::string message = faults.empty() ? "" : faults.to_status().faults()[0].message;
    if (c.refused) {
      EXPECT_EQ(message.rfind("retriangulate: an attached field per ", 0), 0u) << message;
      const ConvertResult result = convert(mesh, options);
      EXPECT_EQ(result.status.code(), StatusCode::kInvalidArgument);
      EXPECT_EQ(bad_option_message(result), message);
    } else {
      EXPECT_EQ(message, "");
    }
  }
}

TEST(Retriangulate, RemeshRefusesASurfaceAndNamesWhy) {
  ConvertOptions options;
  options.retriangulate = Retriangulation::kRemesh;
  options.field.source = FieldSource::kDirection;
  options.field.direction = Point3(0, 0, 1);
  const ConvertResult result = convert(testing::cylinder_patch(8, 4, 1.0, 1.5, 2.0), options);
  EXPECT_EQ(result.status.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(bad_option_message(result).find("planar meshes only"), std::string::npos) << result.status.message();
}

TEST(Retriangulate, AValueNoTableHasIsAFault) {
  ConvertOptions options;
  options.retriangulate = static_cast<Retriangulation>(7);
  FaultList faults;
  check_options(options, faults);
  ASSERT_FALSE(faults.empty());
  EXPECT_NE(faults.to_status().faults()[0].message.find("retriangulate"), std::string::npos);
}

TEST(Retriangulate, MeshFaultsAreReportedBeforeAnyRetriangulation) {
  TriMesh mesh = testing::structured_grid(3, 3);
  mesh.triangles[4] = {0, 0, 1};  // a repeated vertex
  for (const Retriangulation method : {Retriangulation::kFlip, Retriangulation::kRemesh}) {
    ConvertOptions options;
    options.retriangulate = method;
    const ConvertResult result = convert(mesh, options);
    ASSERT_EQ(result.status.code(), StatusCode::kInvalidArgument);
    ASSERT_FALSE(result.status.faults().empty());
    EXPECT_EQ(result.status.faults()[0].kind, FaultKind::kRepeatedVertex);
    EXPECT_EQ(result.status.faults()[0].index, 4);
    EXPECT_TRUE(result.retriangulated.triangles.empty());
  }
}

}  // namespace
}  // namespace quadify
