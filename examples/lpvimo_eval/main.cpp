// lpvimo_eval: APE / RPE of one or more estimates against a reference, computed as evo computes
// them, with stats.json and PNG plots written into --out.
//
//   lpvimo_eval --ref KITTI_00_gt.txt --est KITTI_00_ORB.txt --align se3 --out D1
//   lpvimo_eval --ref gt.csv --est a.txt --est b.txt --est-name A --est-name B
//               --align posyaw --rpe-delta 10 --rpe-unit m --out D2
#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "lpvimo/core/error.hpp"
#include "lpvimo/eval/align.hpp"
#include "lpvimo/eval/associate.hpp"
#include "lpvimo/eval/metrics.hpp"
#include "lpvimo/eval/plot.hpp"
#include "lpvimo/eval/report.hpp"
#include "lpvimo/io/trajectory_io.hpp"

namespace {

struct Args {
  std::string ref_path, ref_format = "auto", ref_times, ref_name = "reference";
  std::vector<std::string> est_paths, est_names, est_times;
  std::string est_format = "auto";
  double t_max_diff_s = 0.01, t_offset_s = 0.0;
  std::string align = "se3";
  double rpe_delta = 1.0;
  std::string rpe_unit = "f", rpe_pairs = "estimate";
  bool rpe_all_pairs = false;
  std::string out_dir, plot_plane = "auto";
  int precision = 10;
  bool no_plots = false;
};

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw lpvimo::InputError(path.string() + ": cannot write");
}

int run(const Args& args) {
  using namespace lpvimo;
  if (!args.est_names.empty() && args.est_names.size() != args.est_paths.size()) {
    throw ConfigError("give one --est-name per --est (" + std::to_string(args.est_paths.size()) +
                      " estimates, " + std::to_string(args.est_names.size()) + " names)");
  }
  if (!args.est_times.empty() && args.est_times.size() != args.est_paths.size()) {
    throw ConfigError("give one --est-times per --est or none");
  }
  if (args.precision < 0) {
    throw ConfigError("--precision must be >= 0 (0 = full round-trip precision), got " +
                      std::to_string(args.precision));
  }
  const PlotPlane plot_plane = parse_plot_plane(args.plot_plane);
  EvalReport report;
  report.ref_path = args.ref_path;
  report.align = parse_align_mode(args.align);
  report.association = {args.t_max_diff_s, args.t_offset_s};
  report.rpe.delta = args.rpe_delta;
  report.rpe.unit = parse_rpe_unit(args.rpe_unit);
  report.rpe.pairs_from = parse_rpe_pairs(args.rpe_pairs);
  report.rpe.all_pairs = args.rpe_all_pairs;

  PoseTrajectory ref =
      read_trajectory(args.ref_path, parse_trajectory_format(args.ref_format), args.ref_times);
  ref.name = args.ref_name;
  std::vector<PoseTrajectory> aligned_estimates;
  std::vector<ApeCurve> curves;
  for (std::size_t k = 0; k < args.est_paths.size(); ++k) {
    const std::string& path = args.est_paths[k];
    PoseTrajectory est = read_trajectory(path, parse_trajectory_format(args.est_format),
                                         args.est_times.empty() ? "" : args.est_times[k]);
    est.name =
        args.est_names.empty() ? std::filesystem::path(path).stem().string() : args.est_names[k];
    const Association a = associate(ref, est, report.association);
    EstimateReport e;
    e.name = est.name;
    e.path = path;
    e.matched = a.ref.size();
    e.ref_total = a.ref_total;
    e.est_total = a.est_total;
    e.alignment = align(a.ref, a.est, report.align);
    PoseTrajectory aligned = apply_alignment(e.alignment, a.est);
    e.ape = compute_ape(a.ref, aligned);
    e.rpe = compute_rpe(a.ref, aligned, report.rpe);

    ApeCurve curve;
    curve.name = est.name;
    curve.error_xyz_m = e.ape.translation_xyz_m;
    for (const std::size_t i : a.ref_index) {
      // One time origin for all estimates: the reference's first stamp (or its first index).
      curve.time.push_back(ref.has_stamps() ? ns_to_s(ref.t_ns[i] - ref.t_ns.front())
                                            : static_cast<double>(i));
    }
    curves.push_back(std::move(curve));
    aligned_estimates.push_back(std::move(aligned));
    report.estimates.push_back(std::move(e));
  }

  std::cout << format_table(report, args.precision);
  const std::filesystem::path out(args.out_dir);
  std::filesystem::create_directories(out);
  write_text(out / "stats.json", to_json(report));
  std::cout << "wrote " << (out / "stats.json").string() << "\n";
  if (!args.no_plots) {
    const std::string align_text =
        report.align == AlignMode::kNone ? "no alignment" : to_string(report.align) + " alignment";
    write_top_view_png((out / "trajectory_top.png").string(), ref, aligned_estimates, plot_plane,
                       "Trajectories, top view (" + align_text + ")");
    write_ape_png((out / "ape_xyz.png").string(), curves,
                  ref.has_stamps() ? "time since start [s]" : "frame index",
                  "APE translation error per axis and in 3-D (" + align_text + ")");
    std::cout << "wrote " << (out / "trajectory_top.png").string() << ", "
              << (out / "ape_xyz.png").string() << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"lpvimo_eval: trajectory APE/RPE as evo computes them, with plots"};
  app.option_defaults()->always_capture_default();  // --help shows each default
  Args args;
  app.add_option("--ref", args.ref_path, "reference trajectory (TUM, KITTI or ASL)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--est", args.est_paths, "estimated trajectory; repeat for several")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--est-name", args.est_names, "legend/table name of each --est, in order");
  app.add_option("--ref-name", args.ref_name, "legend name of the reference");
  app.add_option("--ref-format", args.ref_format, "auto|tum|kitti|asl")->capture_default_str();
  app.add_option("--est-format", args.est_format, "auto|tum|kitti|asl (all estimates)")
      ->capture_default_str();
  app.add_option("--ref-times", args.ref_times, "KITTI times file of the reference (seconds)");
  app.add_option("--est-times", args.est_times, "KITTI times file of each --est, in order");
  app.add_option("--t-max-diff", args.t_max_diff_s, "max stamp difference to associate [s]")
      ->capture_default_str();
  app.add_option("--t-offset", args.t_offset_s, "offset added to estimate stamps [s]")
      ->capture_default_str();
  app.add_option("--align", args.align, "se3|sim3|origin|posyaw|none")->capture_default_str();
  app.add_option("--rpe-delta", args.rpe_delta, "RPE delta (frames or metres)")
      ->capture_default_str();
  app.add_option("--rpe-unit", args.rpe_unit, "f (frames) or m (metres of path)")
      ->capture_default_str();
  app.add_option("--rpe-pairs", args.rpe_pairs,
                 "estimate|reference: whose path picks the metre pairs (evo: estimate)")
      ->capture_default_str();
  app.add_flag("--rpe-all-pairs", args.rpe_all_pairs,
               "every start pose instead of consecutive sub-sequences");
  app.add_option("--out", args.out_dir, "output directory (stats.json, PNG plots)")->required();
  app.add_option("--plot-plane", args.plot_plane, "auto|xy|xz|yz for the top view")
      ->capture_default_str();
  app.add_option("--precision", args.precision,
                 "significant digits in the table (0 = full round-trip precision)")
      ->capture_default_str();
  app.add_flag("--no-plots", args.no_plots, "skip the PNG plots");
  CLI11_PARSE(app, argc, argv);
  try {
    return run(args);
  } catch (const std::exception& e) {
    std::cerr << "lpvimo_eval: error: " << e.what() << "\n";
    return 1;
  }
}
