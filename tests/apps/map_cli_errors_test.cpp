// stiffrt-analyze map's bad inputs (one line, exit 2), orientations files,
// and lost output (exit 3 naming the file).

#include "map_test_support.hpp"

namespace stiffrt::test_cli {
namespace {

TEST(AnalyzeMap, BadInputsAreOneLineErrors) {
  const std::string out = " --out '" + temp_path("bad.csv") + "'";
  expect_bad_inputs(k4Link + out, {
      {"--box ''", "--box: empty"},
      {"--box 0:1:0.1", "1 ranges in '0:1:0.1'; the planar_xy task needs 2"},
      {"--box 0:1:0.1,0:1:0.1,0:1:0.1", "3 ranges"},
      {"--box 1:0:0.1,0:1:0.1", "x range '1:0:0.1': the end 0 is below the start 1"},
      {"--box 0:1:0,0:1:0.1", "the step must be > 0, got 0"},
      {"--box 0:1:0.1,0:1:-0.1", "y range '0:1:-0.1': the step must be > 0"},
      {"--box 0:1:nan,0:1:0.1", "'nan' is not a finite decimal number"},
      {"--box 0:1,0:1:0.1", "expected start:end:step"},
      {"--box 0:1:1e-12,0:1:1e-12", "positions, more than --max-points 1e+06"},
      {"--box 0:1:1e-6,0:1:1e-6", "positions, more than --max-points"},
      {"--box 0:1:1e-3,0:1:1e-3", "holds more than 1e+06 points (--max-points)"},
      {"--box 0:1:0.1,0:1:0.1 --max-points 100", "holds more than 100 points"},
      {"--box 0:1:0.1,0:1:0.1 --max-points 0", "--max-points: expected a whole number"},
      {"--box 0:1:0.1,0:1:0.1 --max-points 1e12", "--max-points: expected a whole number from 1 to 1e+08"},
      {"--box 0:1:0.1,0:1:0.1 --kc 1000,200,200,-2000", "symmetric positive definite"},
      {"--box 0:1:0.1,0:1:0.1 --direction 0,0", "zero length"},
      {"--box 0:1:0.1,0:1:0.1 --direction 1,0,0", "got 3 components"},
      {"--box 0:1:0.1,0:1:0.1 --threads 0", "--threads: expected one whole number from 1 to 256"},
      {"--box 0:1:0.1,0:1:0.1 --seeds 1.5", "--seeds: expected one whole number"},
      {"--box 0:1:0.1,0:1:0.1 --pose Z", "--pose: no configuration 'Z'"},
      {"--box 0:1:0.1,0:1:0.1 --orientations /dev/null", "--orientations: only for a 6-D task"},
  });
  // No direction anywhere: a bare model.
  expect_bad_input("map --config '" + kConfigDir + "robots/paper_4link.yaml' --kc 1000,1000 --box 0:1:0.1,0:1:0.1" + out,
                   "--direction: required");
}

TEST(AnalyzeMap, BadOrientationsFilesAreOneLineErrors) {
  const std::string lwr = "map --config '" + kConfigDir + "demo_lwr4_sim.yaml' --box 0.4:0.4:1,0:0:1,0.5:0.5:1 --out '" +
                          temp_path("bad6.csv") + "' --orientations ";
  const std::vector<std::pair<std::string, std::string>> files = {
      {"1 0 0 0\n0.5 0.5\n", ":2: 2 numbers; expected 4 (quaternion qw qx qy qz) or 3 (roll pitch yaw in degrees)"},
      {"0 0 0 0\n", ":1: the quaternion has zero length"},
      {"# only a comment\n\n", "no orientation"},
      {"1 0 0 x\n", ":1: 'x' is not a finite decimal number"},
  };
  for (std::size_t i = 0; i < files.size(); ++i) {
    const std::string path = scratch_file("orient" + std::to_string(i) + ".txt", files[i].first);
    expect_bad_input(lwr + "'" + path + "'", files[i].second);
    std::filesystem::remove(path);
  }
  expect_bad_input(lwr + "'" + temp_path("missing.txt") + "'", "--orientations: ");
  expect_bad_input("map --config '" + kConfigDir + "demo_lwr4_sim.yaml' --box 0:1:0.1,0:1:0.1 --out x.csv",
                   "2 ranges in '0:1:0.1,0:1:0.1'; the pose_6d task needs 3");
}

// Orientations from a file: quaternion and roll-pitch-yaw lines give the
// same rotation; the orientation is the slowest index of the rows.
TEST(AnalyzeMap, OrientationsFileGivesOneBlockOfRowsEach) {
  const std::string path = scratch_file("orient.txt", "# qw qx qy qz, or roll pitch yaw (deg)\n0 1 0 0\n180, 0, 0\n");
  int code = 0;
  const Csv c = parse_csv(run_map("map --config '" + kConfigDir + "demo_lwr4_sim.yaml' --no-optimize --orientations '" +
                                      path + "' --box 0.4:0.5:0.1,0:0:1,0.4:0.4:1",
                                  "orient.csv", code));
  ASSERT_EQ(code, 0);
  ASSERT_EQ(c.rows.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(c.num(i, "orientation"), static_cast<double>(i / 2));
    EXPECT_NEAR(std::abs(c.num(i, "qx")), 1.0, 1e-12);  // 180° about x, either way
  }
  EXPECT_EQ(c.num(1, "x_m"), 0.5);
  std::filesystem::remove(path);
}

// Output that cannot be written is exit 3 naming the file (no rows claimed).
TEST(AnalyzeMap, LostOutputIsExit3) {
  for (const std::string& args : {std::string(" --out /dev/full"),
                                  " --out '" + temp_path("ok.csv") + "' --figure /dev/full"}) {
    const RunResult r = run_cli(k4Link + " --box 0.3:0.4:0.1,0.1:0.1:1" + args);
    EXPECT_EQ(r.exit_code, 3) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("/dev/full"), std::string::npos) << r.err;
  }
  std::filesystem::remove(temp_path("ok.csv"));
}

}  // namespace
}  // namespace stiffrt::test_cli
