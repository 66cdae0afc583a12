// `morphnav slam-eval ESTIMATE GROUNDTRUTH [--max-dt S] [--json]`: ATE and RPE (per 1 m and
// per 1 s) of a TUM trajectory against ground truth, with the TUM benchmark's definitions,
// plus the SLAM run's counters when `slam_summary.json` sits next to the estimate.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "cli_common.hpp"
#include "commands.hpp"
#include "slam/trajectory_eval.hpp"
#include "slam/tum_dataset.hpp"

namespace morphnav::cli {
namespace {

struct SlamEvalArgs {
  std::string estimate;
  std::string ground_truth;
  double max_dt = 0.02;
  bool json = false;
};

// Fields of `morphnav slam`'s summary that the evaluation repeats.
const char* const kSummaryFields[] = {"frames",        "tracking_losses", "relocalizations",
                                      "loop_closures", "ms_per_frame",    "keyframes"};

constexpr double kRadToDeg = 180.0 / M_PI;

slam::Trajectory readTrajectory(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(std::string("cannot open ") + what + " file '" + path + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  try {
    return slam::parseTumTrajectory(ss.str(), path);
  } catch (const slam::DatasetError& e) {
    throw InputError(e.what());
  }
}

nlohmann::json optionalSummary(const std::string& estimate_path) {
  const auto file = std::filesystem::path(estimate_path).parent_path() / "slam_summary.json";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) return nullptr;
  std::ifstream in(file);
  try {
    auto doc = nlohmann::json::parse(in);
    if (!doc.is_object()) throw InputError(file.string() + ": not a JSON object");
    return doc;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string() + ": " + e.what());
  }
}

// NaN (no pair for an RPE delta) becomes null: JSON has no NaN.
nlohmann::json num(double v, double scale = 1.0) {
  return std::isfinite(v) ? nlohmann::json(v * scale) : nlohmann::json(nullptr);
}

nlohmann::json statsJson(const slam::ErrorStats& s, double scale = 1.0) {
  return {{"rmse", num(s.rmse, scale)},     {"mean", num(s.mean, scale)},
          {"median", num(s.median, scale)}, {"std", num(s.std, scale)},
          {"min", num(s.min, scale)},       {"max", num(s.max, scale)}};
}

nlohmann::json rpeJson(const slam::RpeResult& r) {
  nlohmann::json j = {{"delta", r.delta},
                      {"unit", r.unit == slam::RpeUnit::kMetres ? "m" : "s"},
                      {"pairs", r.trans_m.count},
                      {"trans_m", statsJson(r.trans_m)},
                      {"rot_deg", statsJson(r.rot_rad, kRadToDeg)}};
  if (r.unit == slam::RpeUnit::kMetres) j["trans_pct"] = num(r.trans_m.rmse / r.delta, 100.0);
  return j;
}

std::string cell(double v, int digits, double scale = 1.0) {
  return std::isfinite(v) ? fmt(v * scale, digits) : "-";
}

int runSlamEval(const SlamEvalArgs& args) {
  if (!(args.max_dt >= 0.0) || !std::isfinite(args.max_dt)) {
    throw InputError("--max-dt must be a finite, non-negative number of seconds");
  }
  const auto est = readTrajectory(args.estimate, "estimate");
  const auto gt = readTrajectory(args.ground_truth, "ground-truth");
  const nlohmann::json summary = optionalSummary(args.estimate);
  slam::TrajectoryEvaluation ev;
  try {
    ev = slam::evaluateTrajectory(est, gt, args.max_dt);
  } catch (const slam::TrajectoryEvalError& e) {
    throw InputError(args.estimate + " vs " + args.ground_truth + ": " + e.what());
  }

  nlohmann::json doc = {
      {"estimate", args.estimate},
      {"ground_truth", args.ground_truth},
      {"max_dt_s", args.max_dt},
      {"pairs", ev.pairs},
      {"estimate_poses", est.size()},
      {"ground_truth_poses", gt.size()},
      {"ate_m", statsJson(ev.ate.error_m)},
      {"rpe_1m", rpeJson(ev.rpe_1m)},
      {"rpe_1s", rpeJson(ev.rpe_1s)},
  };
  if (summary.is_object()) {
    for (const char* key : kSummaryFields) {
      if (summary.contains(key)) doc[key] = summary[key];
    }
    doc["slam_summary"] = summary;
  }
  if (args.json) {
    printJson(doc);
    return kExitOk;
  }

  std::cout << "slam-eval: " << args.estimate << " vs " << args.ground_truth << " (" << ev.pairs
            << " pairs within " << fmt(args.max_dt, 3) << " s)\n";
  const auto& a = ev.ate.error_m;
  const auto& m = ev.rpe_1m;
  const auto& s = ev.rpe_1s;
  Table t({"metric", "rmse", "mean", "median", "max", "pairs"});
  t.row({"ATE (m)", cell(a.rmse, 4), cell(a.mean, 4), cell(a.median, 4), cell(a.max, 4),
         std::to_string(ev.pairs)});
  t.row({"RPE per 1 m, trans (m)", cell(m.trans_m.rmse, 4), cell(m.trans_m.mean, 4),
         cell(m.trans_m.median, 4), cell(m.trans_m.max, 4), std::to_string(m.trans_m.count)});
  t.row({"RPE per 1 m, trans (%)", cell(m.trans_m.rmse, 2, 100.0), cell(m.trans_m.mean, 2, 100.0),
         cell(m.trans_m.median, 2, 100.0), cell(m.trans_m.max, 2, 100.0),
         std::to_string(m.trans_m.count)});
  t.row({"RPE per 1 m, rot (deg)", cell(m.rot_rad.rmse, 3, kRadToDeg),
         cell(m.rot_rad.mean, 3, kRadToDeg), cell(m.rot_rad.median, 3, kRadToDeg),
         cell(m.rot_rad.max, 3, kRadToDeg), std::to_string(m.rot_rad.count)});
  t.row({"RPE per 1 s, trans (m)", cell(s.trans_m.rmse, 4), cell(s.trans_m.mean, 4),
         cell(s.trans_m.median, 4), cell(s.trans_m.max, 4), std::to_string(s.trans_m.count)});
  t.row({"RPE per 1 s, rot (deg)", cell(s.rot_rad.rmse, 3, kRadToDeg),
         cell(s.rot_rad.mean, 3, kRadToDeg), cell(s.rot_rad.median, 3, kRadToDeg),
         cell(s.rot_rad.max, 3, kRadToDeg), std::to_string(s.rot_rad.count)});
  t.print(std::cout);
  if (summary.is_object()) {
    Table st({"slam run", "value"});
    for (const char* key : kSummaryFields) {
      if (!summary.contains(key)) continue;
      const auto& v = summary[key];
      st.row({key, v.is_number_float() ? fmt(v.get<double>(), 2) : v.dump()});
    }
    st.print(std::cout);
  }
  return kExitOk;
}

}  // namespace

void registerSlamEvalCommand(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<SlamEvalArgs>();
  auto* cmd = app.add_subcommand(
      "slam-eval", "ATE and RPE of a TUM trajectory against ground truth (TUM benchmark)");
  cmd->add_option("estimate", args->estimate, "estimated trajectory (TUM format)")->required();
  cmd->add_option("groundtruth", args->ground_truth, "ground-truth trajectory (TUM format)")
      ->required();
  cmd->add_option("--max-dt", args->max_dt, "largest stamp difference of a pair, s")
      ->capture_default_str();
  cmd->add_flag("--json", args->json, "one JSON document on stdout");
  cmd->callback([args, &exit_code] { exit_code = runGuarded([&] { return runSlamEval(*args); }); });
}

}  // namespace morphnav::cli
