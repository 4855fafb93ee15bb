// stiffrt-analyze map: the stiffness capability map of a box of task points
// (core/maps/capability_map.hpp): per point the inverse kinematics from the
// seed postures, then σ (eq. 8), the SFR extent (eq. 3) and the largest push
// force resisted at Kc before and after the nullspace optimisation of
// eq. (9)-(11). Writes the CSV of capability_table.hpp, optionally the
// figure; stops cleanly on Ctrl-C. docs/capability-maps.md.
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>

#include "analysis/analysis_report.hpp"
#include "analysis/analysis_setup.hpp"
#include "analysis/map_box.hpp"
#include "analysis/map_csv.hpp"
#include "figures/svg_map.hpp"
#include "map_progress.hpp"
#include "stiffrt/common/output_file.hpp"

namespace stiffrt::core::cli {
namespace {

std::vector<FlagSpec> map_flags() {
  std::vector<FlagSpec> f = {
      {"--config", "FILE", true, "analysis config, runtime config, or a bare robot model (then --kc and --direction)"},
      {"--box", "x0:x1:dx,y0:y1:dy[,z0:z1:dz]", true, "the task points (m): 2 ranges planar, 3 spatial"},
      {"--out", "FILE", true, "the CSV (one row per point, capability_table columns)"},
      {"--orientations", "FILE", false, "6-D tasks: one orientation a line (qw qx qy qz, or roll pitch yaw in deg)"},
      {"--pose", "NAME", false, "start pose: first IK seed, 6-D default orientation, drawn arm (default: initial)"},
      {"--kc", "k11,k12,...", false, "Cartesian stiffness in N/m: m*m values row-major, or m values (diagonal)"},
      {"--direction", "dx,dy[,dz]", false, "the push direction (default: the config's)"},
      {"--resolution", "pinv|dyn", false, "redundancy resolution of the SFR march (default: the config's, else pinv)"},
      {"--seeds", "N", false, "IK seeds spread over the joint ranges, after the start pose (0..1000, default 8)"},
      {"--iterations", "N", false, "largest number of optimiser iterations a point (default 200)"},
      {"--no-optimize", "", false, "skip the nullspace optimisation (final = initial)"},
      {"--threads", "N", false, "worker threads (1..256, default 1); the output does not depend on it"},
      {"--max-points", "N", false, "refuse a box of more points (default 1000000, at most 1e8)"},
      {"--figure", "FILE", false, "write the heat maps (SVG)"},
      {"--progress", "", false, "progress lines on stderr even when it is not a terminal"},
  };
  for (FlagSpec& c : chain_flags()) f.push_back(std::move(c));
  return f;
}

std::string usage() {
  return "usage: stiffrt-analyze map --config FILE --box x0:x1:dx,y0:y1:dy[,z0:z1:dz] --out FILE\n"
         "                           [--orientations FILE] [--pose NAME] [--kc ...] [--direction ...]\n"
         "                           [--threads N] [--max-points N] [--figure FILE] [--progress] ...\n\n"
         "For every point of the box (x fastest, then y, z, orientation): inverse kinematics from the\n"
         "start pose and spread seeds within the joint limits, then sigma (eq. 8), the SFR extent\n"
         "(eq. 3) and force_max = extent * p'Kc p along the push p, before and after the nullspace\n"
         "optimisation (eq. 9-11). A range a:b:d is a, a+d, ... up to the last point less than half a\n"
         "step beyond b. 6-D tasks without --orientations use the tool orientation at the start pose.\n"
         "Unreachable points are rows with status unreachable. Ctrl-C (SIGINT) or SIGTERM stops at the\n"
         "next point, writes the rows finished and exits 130.\n\nflags:\n" +
         flags_usage(map_flags()) +
         "\nexit codes: 0 ok, 2 bad input, 3 output lost (naming the file), 130 stopped by SIGINT/SIGTERM\n";
}

// A whole number in [lo, hi] from the flag `name`, else `fallback`.
int whole_flag(const Flags& flags, const std::string& name, int lo, int hi, int fallback) {
  if (!flags.has(name)) return fallback;
  const std::vector<double> v = parse_number_list(flags.value(name), name);
  if (v.size() != 1 || v[0] != std::floor(v[0]) || v[0] < lo || v[0] > hi) {
    throw UsageError(name + ": expected one whole number from " + std::to_string(lo) + " to " + std::to_string(hi) +
                     ", got '" + flags.value(name) + "'");
  }
  return static_cast<int>(v[0]);
}

struct MapJob {
  AnalysisConfig config;
  CapabilitySettings settings;
  MapBox box;
  JointVector q_start;
  int threads = 1;
};

void resolve_box(const Flags& flags, MapJob& job, double max_points) {
  const RobotModel& model = job.config.model;
  job.box.ranges = parse_map_box(flags.value("--box"), model, max_points);
  if (model.task == TaskSpace::kPose6D) {
    if (flags.has("--orientations")) {
      job.box.orientations = read_orientations(flags.value("--orientations"));
    } else {
      job.box.orientations = {map_default_orientation(model, job.q_start)};
    }
  } else if (flags.has("--orientations")) {
    throw UsageError("--orientations: only for a 6-D task (pose_6d); " + model.name + " has a " +
                     task_name(model.task) + " task");
  }
  check_map_size(job.box, max_points);
}

MapJob resolve_job(const Flags& flags) {
  MapJob job;
  const double max_points = flags.has("--max-points") ? parse_max_points(flags.value("--max-points")) : kDefaultMaxPoints;
  job.config = load_analysis_config(flags.value("--config"), chain_choice(flags));
  const RobotModel& model = job.config.model;
  const std::optional<JointVector> start =
      map_start_pose(job.config, flags.has("--pose") ? std::optional(flags.value("--pose")) : std::nullopt);
  const int seeds = whole_flag(flags, "--seeds", 0, 1000, 8);
  job.q_start = map_reference_posture(model, start);
  resolve_box(flags, job, max_points);
  CapabilitySettings& s = job.settings;
  s.Kc = stiffness_or_config(
      flags.has("--kc") ? std::optional<TaskMatrix>(parse_stiffness(flags.value("--kc"), model.task_dim(), "--kc"))
                        : std::nullopt,
      job.config, "--kc");
  const std::optional<TaskVector> push = direction_or_config(
      flags.has("--direction") ? std::optional(parse_number_list(flags.value("--direction"), "--direction"))
                               : std::nullopt,
      job.config, "--direction");
  if (!push) throw UsageError("--direction: required (the config " + job.config.source + " gives no push direction)");
  s.push = *push;
  s.sfr.resolution = resolution_or_config(
      flags.has("--resolution") ? std::optional(flags.value("--resolution")) : std::nullopt, job.config, "--resolution");
  s.seeds = map_seeds(model, start, seeds);
  s.optimizer.max_iterations = whole_flag(flags, "--iterations", 1, 100000, 200);
  s.optimize = !flags.has("--no-optimize");
  job.threads = whole_flag(flags, "--threads", 1, 256, 1);
  check_capability_settings(model, s);
  return job;
}

// Points are computed a chunk at a time; its CSV rows are streamed to the
// output and its results let go but for what the figure needs (24 bytes a
// point, none without --figure): a map of 10^7 points holds one chunk, not
// its 5 GB of CSV (the numbers of a point do not depend on the chunking).
constexpr std::size_t kChunkPoints = 4096;

struct MapOutput {
  std::size_t done = 0;
  std::size_t count[3] = {0, 0, 0};  // per CapabilityStatus: ok, unreachable, singular
  std::vector<MapCell> cells;        // one per finished point, with --figure only
};

std::string summary(const MapOutput& map) {
  std::ostringstream os;
  os << map.count[0] << " ok, " << map.count[1] << " unreachable, " << map.count[2] << " singular";
  return os.str();
}

MapOutput run_in_chunks(const MapJob& job, common::OutputFile& csv, bool keep_cells, MapProgress& progress,
                        const std::atomic<bool>* stop) {
  const RobotModel& model = job.config.model;
  const std::size_t total = job.box.points(), per_orientation = map_points_per_orientation(job.box);
  MapOutput out;
  if (keep_cells) out.cells.reserve(total);
  csv.append(capability_csv_header(model));
  std::vector<CapabilityResult> results;
  std::string rows;
  for (std::size_t first = 0; first < total; first += kChunkPoints) {
    const std::vector<TaskTarget> chunk = map_points(job.box, first, std::min(kChunkPoints, total - first));
    CapabilityRun run;
    run.threads = job.threads;
    run.stop = stop;
    run.progress = [&progress, first](std::size_t k) { progress(first + k); };
    const std::size_t k = capability_map(model, job.settings, chunk, results, run);
    rows.clear();
    append_capability_rows(rows, model, chunk, first, per_orientation, results, k);
    csv.append(rows);
    out.done += k;
    for (std::size_t i = 0; i < k; ++i) {
      const MapCell cell = map_cell(results[i]);
      ++out.count[static_cast<int>(cell.status)];
      if (keep_cells) out.cells.push_back(cell);
    }
    if (k < chunk.size()) break;  // stopped: the rows so far are the finished prefix
  }
  return out;
}

std::string figure_title(const MapJob& job) {
  const CapabilitySettings& s = job.settings;
  std::ostringstream os;
  os << std::setprecision(4) << job.config.model.name << ": largest force resisted along the push p = [";
  for (int i = 0; i < s.push.size(); ++i) os << (i ? ", " : "") << s.push[i];
  os << "] before a joint saturates, p'Kc p = " << s.push.dot(s.Kc * s.push) << " N/m";
  return os.str();
}

int run_map(const std::vector<std::string>& args) {
  const Flags flags = parse_flags(args, map_flags());
  if (printed_help(flags, usage)) return kExitOk;
  const MapJob job = resolve_job(flags);
  const RobotModel& model = job.config.model;
  // Opened before the work: an unwritable path fails now, not after the run.
  common::OutputFile out(flags.value("--out"), "--out");
  std::optional<common::OutputFile> figure;
  if (flags.has("--figure")) figure.emplace(flags.value("--figure"), "--figure");

  const std::size_t total = job.box.points();
  MapProgress progress(total, flags.has("--progress"));
  // The handlers stay until the files are written: a Ctrl-C while they are
  // written does not leave a temporary behind.
  const MapStopSignals signals;
  MapOutput map;
  try {
    map = run_in_chunks(job, out, figure.has_value(), progress, signals.flag());
  } catch (...) {
    progress.finish();  // a lost --out ends the terminal's progress line before its error line
    throw;
  }
  const std::size_t done = map.done;
  progress.finish();
  out.commit("");
  if (figure) figure->commit(map_svg(figure_title(job), model, job.box, map.cells, done, job.q_start));
  if (done < total) {
    std::cerr << "stiffrt-analyze map: stopped after " << done << " of " << total << " points; " << out.path()
              << " holds the first " << done << "\n";
    return kExitInterrupted;
  }
  std::cout << "map: " << total << " points (" << summary(map) << ") at " << std::llround(progress.rate())
            << " points/s on " << job.threads << " thread(s) -> " << out.path() << "\n";
  return kExitOk;
}

const bool kRegistered = register_subcommand(
    {"map", "stiffness capability map of a box of task points (IK, sigma, SFR, force before/after eq. 9-11)",
     run_map});

}  // namespace
}  // namespace stiffrt::core::cli
