#include "report.hpp"

#include <gtest/gtest.h>

namespace quadify::client {
namespace {

TEST(Report, JsonHasTheDocumentedKeys) {
  Report report;
  report.metrics.quads = 12;
  report.metrics.triangles = 3;
  report.metrics.mean_e_g = 0.25;
  report.metrics.min_scaled_jacobian = 0.5;
  report.metrics.unmeasured_elements = 2;
  report.timings_ms = {{"validate", 1.5}, {"pairing", 2.0}};
  report.total_ms = 4;
  const nlohmann::json json = to_json(report);
  for (const char* key :
       {"quads", "triangles", "vertices", "e_g", "e_d", "e_t", "e_t_interior", "max_e_g", "min_scaled_jacobian",
        "inverted_elements", "unmeasured_elements", "timings_ms", "warnings"}) {
    EXPECT_TRUE(json.contains(key)) << key;
  }
  EXPECT_EQ(json["quads"], 12);
  EXPECT_EQ(json["triangles"], 3);
  EXPECT_EQ(json["e_g"], 0.25);
  EXPECT_EQ(json["unmeasured_elements"], 2);
  EXPECT_EQ(json["timings_ms"]["validate"], 1.5);
  EXPECT_EQ(json["timings_ms"]["total"], 4.0);
}

TEST(Report, SummaryLineIsOneLineWithTheCounts) {
  Report report;
  report.metrics.quads = 980;
  report.metrics.triangles = 12;
  const std::string line = summary_line(report);
  EXPECT_EQ(line.find('\n'), std::string::npos);
  EXPECT_NE(line.find("quads 980"), std::string::npos);
  EXPECT_NE(line.find("triangles 12"), std::string::npos);
}

}  // namespace
}  // namespace quadify::client
