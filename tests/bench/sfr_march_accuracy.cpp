// The full ray-by-ray comparison of the SFR marches against the fixed 1e-5 m
// reference (issue 23): for every shipped arm case (tests/core/feasibility/
// sfr_shipped_arms.hpp) and N directions (default 1000), the largest
// relative difference of each mode, how many rays are off by more than
// 0.5 %, how many come out longer than the reference by more than that, and
// the time of the whole region (CPU time of this thread; with --repeat N the
// shortest of N runs, which a machine shared with other builds perturbs
// least). Rays on
// which the reference itself stops at a singularity (the fixed step loses
// the ray; its extent there depends on the step) are counted, not compared.
//   sfr_march_accuracy [--rays N] [--cache DIR] [--only SUBSTRING] [--mode SUBSTRING] [--repeat N] [--by-status 1]
// (--only picks cases, --mode picks marches by name, e.g. "bracketed";
// --by-status 1 adds each mode's steps a ray on the rays it ends singular
// and on the others).
// Besides the shipped arms, the case issue 23 measured its speed target on
// (the in-code LWR-like arm of tests/core/test_models at its bent pose,
// 1000 directions: the 3-D position task with Kc = 3000 I, and the 3-D
// section of the 6-D task), so that target is checked where it was set.
// --cache keeps the reference extents (the slow part, ~30 s a 7-DOF case) in
// DIR/<case>.ref so that a second run only times the candidate modes.
// Not a ctest test: docs/benchmarks.md reports what it printed.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "../core/feasibility/sfr_shipped_arms.hpp"
#include "../core/test_models.hpp"

using namespace stiffrt;

namespace {

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Mode {
  std::string name;
  core::SfrOptions options;
};

std::vector<double> extents_of(const core::SfrRegion& r) {
  std::vector<double> e;
  for (const auto& ray : r.rays) e.push_back(ray.extent_m);
  return e;
}

core::SfrRegion last_region;

struct BenchCase {
  test::ShippedSfrCase c;
  core::RobotModel model;
};

// The shipped arms' cases, then issue 23's measurement case.
std::vector<BenchCase> bench_cases() {
  std::vector<BenchCase> out;
  for (const auto& c : test::shipped_sfr_cases()) out.push_back({c, test::load_case_model(c)});
  const core::JointVector q = test::lwr4_like_bent_pose();
  const std::vector<double> q_rad(q.data(), q.data() + q.size());
  core::RobotModel position = test::make_lwr4_like();
  position.task = core::TaskSpace::kPosition3D;
  out.push_back({{"lwr4_like bent 3-D (issue)", "", q_rad, {3000, 3000, 3000}}, position});
  const core::TaskMatrix K6 = test::lwr4_like_kc6();
  std::vector<double> k6;
  for (int i = 0; i < K6.rows(); ++i) k6.push_back(K6(i, i));
  out.push_back({{"lwr4_like bent 6-D (issue)", "", q_rad, k6}, test::make_lwr4_like()});
  return out;
}

struct Reference {
  std::vector<double> extent_m;
  std::vector<int> at_limit;  // 1: the ray ended on a torque limit (status ok)
  double seconds = 0.0;
};

Reference reference_rays(const core::RobotModel& model, const test::ShippedSfrCase& c, int rays,
                         const std::string& cache) {
  std::string file;
  Reference r;
  if (!cache.empty()) {
    file = cache + "/";
    for (char ch : c.name) file += ch == ' ' ? '_' : ch;
    file += '_';
    file += std::to_string(rays);
    file += ".ref2";
    std::ifstream in(file);
    double v = 0.0;
    int ok = 0;
    while (in >> v >> ok) {
      r.extent_m.push_back(v);
      r.at_limit.push_back(ok);
    }
    if (static_cast<int>(r.extent_m.size()) == rays + 1) {
      r.seconds = r.extent_m.back();
      r.extent_m.pop_back();
      r.at_limit.pop_back();
      return r;
    }
    r = Reference{};
  }
  const double t0 = cpu_seconds();
  const core::SfrRegion region = test::case_region(model, c, rays, test::reference_options());
  r.seconds = cpu_seconds() - t0;
  for (const auto& ray : region.rays) {
    r.extent_m.push_back(ray.extent_m);
    r.at_limit.push_back(ray.status == core::FeasibilityStatus::kOk ? 1 : 0);
  }
  if (!file.empty()) {
    std::ofstream out(file);
    out.precision(17);
    for (std::size_t i = 0; i < r.extent_m.size(); ++i) out << r.extent_m[i] << " " << r.at_limit[i] << "\n";
    out << r.seconds << " 0\n";
  }
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  int rays = 1000;
  std::string cache, only;
  int repeat = 1;
  std::string mode_filter;
  bool by_status = false;
  int verbose = 0;  // > 0: list the rays of the first mode that are off by more than 0.5 %
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--rays") rays = std::stoi(argv[i + 1]);
    else if (a == "--cache") cache = argv[i + 1];
    else if (a == "--only") only = argv[i + 1];
    else if (a == "--verbose") verbose = std::stoi(argv[i + 1]);
    else if (a == "--repeat") repeat = std::max(1, std::stoi(argv[i + 1]));
    else if (a == "--mode") mode_filter = argv[i + 1];
    else if (a == "--by-status") by_status = std::stoi(argv[i + 1]) != 0;
  }
  std::vector<Mode> modes;
  core::SfrOptions def;
  modes.push_back({"bracketed (default)", def});
  modes.push_back({"adaptive (fast_options)", test::adaptive_options()});
  core::SfrOptions fixed3;
  fixed3.mode = core::SfrMarchMode::kFixedStep;
  fixed3.step_m = 1e-3;
  modes.push_back({"fixed 1e-3 m", fixed3});
  std::printf("%-26s %-24s %9s %9s %8s %8s %10s %8s\n", "case", "mode", "max|rel|", "max long", ">0.5%", "long>0.5", "time_s",
              "steps/ray");
  for (const BenchCase& bc : bench_cases()) {
    const test::ShippedSfrCase& c = bc.c;
    if (!only.empty() && c.name.find(only) == std::string::npos) continue;
    const core::RobotModel& model = bc.model;
    const Reference reference = reference_rays(model, c, rays, cache);
    const std::vector<double>& ref = reference.extent_m;
    int not_at_limit = 0;
    for (int ok : reference.at_limit) not_at_limit += ok == 0;
    std::printf("%-26s %-24s %9s %9s %8s %8s %10.3f   (%d rays end at a singularity, not compared)\n", c.name.c_str(),
                "reference 1e-5 m", "-", "-", "-", "-", reference.seconds, not_at_limit);
    for (const Mode& m : modes) {
      if (!mode_filter.empty() && m.name.find(mode_filter) == std::string::npos) continue;
      double secs = 0.0;
      for (int r = 0; r < repeat; ++r) {
        const double t0 = cpu_seconds();
        last_region = test::case_region(model, c, rays, m.options);
        const double t = cpu_seconds() - t0;
        secs = r == 0 ? t : std::min(secs, t);
      }
      const std::vector<double> e = extents_of(last_region);
      double worst = 0.0, longest = 0.0;
      int off = 0, too_long = 0;
      int singular_longer = 0, finer_longer = 0;
      double singular_ratio_max = 0.0, finer_ratio_max = 0.0;
      for (int i = 0; i < rays; ++i) {
        if (!reference.at_limit[i]) {
          // The reference lost the ray here; a mode that claims a longer
          // extent on it is counted, and checked against a 5x finer
          // reference (2e-6 m), whose stop at the singularity moves on.
          singular_ratio_max = std::max(singular_ratio_max, e[i] / ref[i] - 1.0);
          if (e[i] > ref[i] * (1 + 5e-3)) {
            ++singular_longer;
            core::SfrOptions fine = test::reference_options();
            fine.step_m = 2e-6;
            fine.resolution = c.resolution;
            const double f = core::sfr_march(model, test::case_q(c), test::case_kc(c), last_region.rays[i].direction, fine).extent_m;
            finer_ratio_max = std::max(finer_ratio_max, e[i] / f - 1.0);
            finer_longer += e[i] > f * (1 + 5e-3);
          }
          continue;
        }
        const double rel = (e[i] - ref[i]) / ref[i];
        worst = std::max(worst, std::abs(rel));
        longest = std::max(longest, rel);
        off += std::abs(rel) > 5e-3;
        if (verbose && &m == &modes[0] && std::abs(rel) > 5e-3) {
          const auto& r = last_region.rays[i];
          std::printf("  ray %d: %.6g vs ref %.6g, status %s, joint %d, steps %d\n", i, e[i], ref[i],
                      core::to_string(r.status), r.saturating_joint, r.steps);
        }
        too_long += rel > 5e-3;
      }
      long steps = 0;
      for (const auto& r : last_region.rays) steps += r.steps;
      std::printf("%-26s %-24s %8.4f%% %8.4f%% %8d %8d %10.4f %8.1f", c.name.c_str(), m.name.c_str(), 100 * worst,
                  100 * longest, off, too_long, secs, static_cast<double>(steps) / rays);
      if (not_at_limit > 0) {
        std::printf("   singular rays: %d longer (up to %.2f%%); vs 2e-6 m: %d longer (up to %.2f%%)", singular_longer,
                    100 * singular_ratio_max, finer_longer, 100 * finer_ratio_max);
      }
      std::printf("\n");
      if (by_status) {  // where the steps go: rays that end singular cost the most
        long steps_singular = 0;
        int singular = 0;
        for (const auto& r : last_region.rays) {
          if (r.status != core::FeasibilityStatus::kSingular) continue;
          steps_singular += r.steps;
          ++singular;
        }
        const int others = rays - singular;
        std::printf("  (%d rays end singular: %.1f steps a ray; the other %d: %.1f)\n", singular,
                    singular ? static_cast<double>(steps_singular) / singular : 0.0, others,
                    others ? static_cast<double>(steps - steps_singular) / others : 0.0);
      }
      std::fflush(stdout);
    }
  }
  return 0;
}
