// convert-batch's report and output names (the conversions themselves: tests/e2e/batch_test.py).
#include "batch.hpp"

#include <gtest/gtest.h>

namespace quadify::client {
namespace {

TEST(BatchReport, OneRowPerFileWithMetricsOnlyWhenConverted) {
  BatchRow ok;
  ok.file = "parts/a.msh";
  ok.quads = 12;
  ok.triangles = 3;
  ok.e_g = 0.25;
  ok.e_d = 0.125;
  ok.milliseconds = 7.25;
  BatchRow failed;
  failed.file = "parts/b, \"second\".obj";
  failed.status = "bad_input";
  failed.error = "parts/b.obj:4: expected \"v\", found x";
  failed.milliseconds = 0.5;
  EXPECT_EQ(report_csv({ok, failed}),
            "file,status,quads,triangles,e_g,e_d,milliseconds,error\n"
            "parts/a.msh,ok,12,3,0.25,0.125,7.2,\n"  // %.1f rounds 7.25 to even
            "\"parts/b, \"\"second\"\".obj\",bad_input,,,,,0.5,\"parts/b.obj:4: expected \"\"v\"\", found x\"\n");
}

TEST(BatchOutputs, OneFilePerInputInTheOutputFolder) {
  std::vector<std::filesystem::path> paths;
  ASSERT_TRUE(output_paths({"a/part.msh", "b/other.node", "c.vtk"}, "out", "vtk", paths).ok());
  EXPECT_EQ(paths, (std::vector<std::filesystem::path>{"out/part.vtk", "out/other.vtk", "out/c.vtk"}));
}

TEST(BatchOutputs, TwoInputsWithTheSameNameAreRefused) {
  std::vector<std::filesystem::path> paths;
  const Outcome clash = output_paths({"a/part.msh", "x.obj", "b/part.obj"}, "out", "msh", paths);
  EXPECT_EQ(clash.exit_code, kExitUsage);
  EXPECT_NE(clash.message.find("b/part.obj and a/part.msh"), std::string::npos) << clash.message;
}

}  // namespace
}  // namespace quadify::client
