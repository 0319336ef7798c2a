// `mission-planner evaluate MISSION [--method dla|sif] [--trajectory NAME] [--json] [--csv FILE]
// [--png FILE]`: per-primitive and total risk of the mission's named trajectories by the DLA or
// SIF corridor of 000. The SIF's non-dimensional table is computed once per set of inputs and
// kept in a cache directory (--cache-dir, else $XDG_CACHE_HOME/riskplan, else
// ~/.cache/riskplan), named by the hash of its key; the library itself reads and writes no
// files.

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include <unistd.h>

#include "cli_common.hpp"
#include "commands.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/missions/mission.hpp"
#include "riskplan/plot/map_plot.hpp"
#include "riskplan/risk/dla_corridor.hpp"
#include "riskplan/risk/sif_corridor.hpp"
#include "riskplan/risk/sif_table.hpp"

namespace riskplan::cli {
namespace {

namespace fs = std::filesystem;

struct EvaluateArgs {
  std::string mission_file;
  std::string method = "dla";
  std::vector<std::string> trajectories;
  std::string csv_file;
  std::string png_file;
  std::string fall = "parabolic";
  std::string failure_rate = "ballistic";
  std::string sheltering = "linear";
  SifOptions sif;  // navigation errors, samples, tail and weighting
  std::string tail = "spread";
  std::string weighting = "conserving";
  std::string cache_dir;
  bool no_cache = false;
  int png_pixels = 1000;
  std::optional<double> max_risk_per_h;  // --max-risk: limit on fatalities per flight hour
  CommonOptions common;
};

struct Evaluated {
  const NamedTrajectory* trajectory = nullptr;
  CorridorEvaluation evaluation;
};

// Where SIF tables are cached, or nothing when no folder can be named.
std::optional<fs::path> cache_folder(const EvaluateArgs& args) {
  if (!args.cache_dir.empty())
    return fs::path(args.cache_dir);
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
    return fs::path(xdg) / "riskplan";
  if (const char* home = std::getenv("HOME"); home && *home)
    return fs::path(home) / ".cache" / "riskplan";
  return std::nullopt;
}

void note(const EvaluateArgs& args, const std::string& text) {
  if (!args.common.quiet)
    std::cerr << "mission-planner: " << text << "\n";
}

std::optional<SifTable> read_cached(const fs::path& file, const SifTableSpec& spec,
                                    const EvaluateArgs& args) {
  std::ifstream in(file);
  if (!in)
    return std::nullopt;
  try {
    SifTable table = SifTable::deserialize(in);
    if (table.spec().key() == spec.key())
      return table;
    note(args, "cached SIF table " + file.string() + " is for other inputs; rebuilding it");
  } catch (const InputError& e) {
    note(args, "ignoring unreadable cached SIF table " + file.string() + ": " + e.what());
  }
  return std::nullopt;
}

void write_cached(const fs::path& file, const SifTable& table, const EvaluateArgs& args) {
  std::error_code ec;
  fs::create_directories(file.parent_path(), ec);
  const fs::path tmp = file.string() + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp);
    if (out)
      table.serialize(out);
    if (!out) {
      note(args,
           "cannot write the SIF table cache " + tmp.string() + "; it will be rebuilt next time");
      fs::remove(tmp, ec);
      return;
    }
  }
  fs::rename(tmp, file, ec);
  if (ec) {
    note(args, "cannot move the SIF table to " + file.string() + ": " + ec.message());
    fs::remove(tmp, ec);
  }
}

std::shared_ptr<const SifTable> sif_table_for(const SifOptions& options, const RiskScene& scene,
                                              const EvaluateArgs& args) {
  const SifTableSpec spec = sif_table_spec(options, scene);
  const auto folder = args.no_cache ? std::nullopt : cache_folder(args);
  const fs::path file = folder ? *folder / ("sif-table-" + spec.key_hash() + ".txt") : fs::path();
  if (folder) {
    if (auto cached = read_cached(file, spec, args))
      return std::make_shared<const SifTable>(std::move(*cached));
  }
  const SifTableAxes& a = spec.axes;
  note(args, "computing the SIF table once (" +
                 std::to_string(a.sqrt_pi_nodes * a.h_hat_nodes * a.climb_nodes) + " states x " +
                 std::to_string(spec.samples) + " draws)" +
                 (folder ? "; it is cached in " + file.string() : std::string()));
  auto table = std::make_shared<const SifTable>(SifTable::build(spec));
  if (folder)
    write_cached(file, *table, args);
  return table;
}

CorridorOptions corridor_options(const EvaluateArgs& args) {
  CorridorOptions o;
  o.fall_model = parse_fall_model(args.fall);
  o.failure_rate = parse_failure_rate_source(args.failure_rate);
  o.sheltering = parse_sheltering_model(args.sheltering);
  return o;
}

std::vector<const NamedTrajectory*> selected(const Mission& m, const EvaluateArgs& args) {
  std::vector<const NamedTrajectory*> out;
  if (args.trajectories.empty()) {
    for (const NamedTrajectory& t : m.trajectories)
      out.push_back(&t);
    if (out.empty())
      throw InputError(m.file.string() + ": the mission has no named trajectories to evaluate");
    return out;
  }
  for (const std::string& name : args.trajectories) {
    const NamedTrajectory* t = m.find_trajectory(name);
    if (!t) {
      std::string names;
      for (const NamedTrajectory& n : m.trajectories)
        names += (names.empty() ? "" : ", ") + n.name;
      throw InputError(m.file.string() + ": no trajectory named '" + name + "' (the mission has: " +
                       (names.empty() ? std::string("none") : names) + ")");
    }
    out.push_back(t);
  }
  return out;
}

nlohmann::json result_json(const Evaluated& e) {
  const RiskResult& r = e.evaluation.result;
  nlohmann::json primitives = nlohmann::json::array();
  for (const PrimitiveRisk& p : r.primitives) {
    primitives.push_back(
        {{"index", p.index},
         {"fatalities_per_mission", number_or_null(p.fatalities_per_mission)},
         {"fatalities_per_flight_hour", number_or_null(p.fatalities_per_flight_hour)},
         {"duration_s", p.duration_s}});
  }
  return {{"name", e.trajectory->name},
          {"fatalities_per_mission", number_or_null(r.fatalities_per_mission)},
          {"fatalities_per_flight_hour", number_or_null(r.fatalities_per_flight_hour)},
          {"duration_s", r.duration_s},
          {"lost_mass", number_or_null(r.lost_mass)},
          {"report", r.report},
          {"primitives", primitives}};
}

void print_human(const Mission& m, const std::string& method, const std::vector<Evaluated>& all) {
  std::cout << "Mission " << m.name << " (" << m.file.string()
            << "): " << (method == "dla" ? "DLA" : "SIF") << " corridor risk (000)\n";
  for (const Evaluated& e : all) {
    const RiskResult& r = e.evaluation.result;
    std::cout << "\nTrajectory " << e.trajectory->name << ": " << format_number(r.duration_s)
              << " s, " << format_number(r.fatalities_per_flight_hour)
              << " fatalities per flight hour, " << format_number(r.fatalities_per_mission)
              << " per mission\n"
              << "   #    dt s  fatalities/mission  fatalities/h\n";
    for (const PrimitiveRisk& p : r.primitives) {
      std::cout << std::setw(4) << p.index << std::setw(8) << format_number(p.duration_s)
                << std::setw(20) << format_number(p.fatalities_per_mission) << std::setw(14)
                << format_number(p.fatalities_per_flight_hour) << "\n";
    }
    std::cout << "  " << r.report << "\n";
  }
}

void write_csv(const fs::path& file, const std::string& method, const std::vector<Evaluated>& all) {
  std::ofstream out(file);
  if (!out)
    throw FileError(file.string() + ": cannot open the CSV file for writing");
  out << "trajectory,method,primitive,duration_s,fatalities_per_mission,fatalities_per_flight_"
         "hour\n";
  out << std::setprecision(10);
  for (const Evaluated& e : all) {
    const RiskResult& r = e.evaluation.result;
    for (const PrimitiveRisk& p : r.primitives) {
      out << e.trajectory->name << "," << method << "," << p.index << "," << p.duration_s << ","
          << p.fatalities_per_mission << "," << p.fatalities_per_flight_hour << "\n";
    }
    out << e.trajectory->name << "," << method << ",total," << r.duration_s << ","
        << r.fatalities_per_mission << "," << r.fatalities_per_flight_hour << "\n";
  }
  if (!out)
    throw FileError(file.string() + ": error while writing the CSV file");
}

// 000 Fig. 16: population in grey, the corridors coloured by the risk per m^2 they put on the
// people there (log scale over three decades), the ground tracks in blue.
void write_png_figure(const fs::path& file, const Mission& m, const std::vector<Evaluated>& all,
                      int pixels) {
  const Layers& layers = m.layers;
  const plot::MapView view(layers.geometry(), pixels);
  plot::Image image(view.width(), view.height());
  double rho_max = 0.0;
  for (double v : layers.population_ppm2.values())
    rho_max = std::max(rho_max, v);
  plot::draw_raster(image, view, layers.population_ppm2, [rho_max](double v) {
    return plot::grey_colour(rho_max > 0.0 ? std::sqrt(v / rho_max) : 0.0);
  });
  std::vector<double> risk(
      static_cast<std::size_t>(view.width()) * static_cast<std::size_t>(view.height()), 0.0);
  for (const Evaluated& e : all) {
    for (const CorridorPiece& piece : e.evaluation.pieces) {
      plot::for_each_pixel_in(view, piece.polygon, view.width(), view.height(),
                              [&](int x, int y, const Vec2& p) {
                                const double rho = layers.population_ppm2.value_at(p).value_or(0.0);
                                risk[static_cast<std::size_t>(y) * view.width() + x] +=
                                    piece.fatalities_per_density_area * rho;
                              });
    }
  }
  double risk_max = 0.0;
  for (double v : risk)
    risk_max = std::max(risk_max, v);
  for (int y = 0; y < view.height(); ++y) {
    for (int x = 0; x < view.width(); ++x) {
      const double v = risk[static_cast<std::size_t>(y) * view.width() + x];
      if (v > 0.0 && risk_max > 0.0)
        image.blend(x, y, plot::heat_colour(1.0 + std::log10(v / risk_max) / 3.0), 0.85);
    }
  }
  for (const Evaluated& e : all) {
    const auto track = e.trajectory->trajectory.ground_track(view.metres_per_pixel());
    plot::draw_polyline(image, view, track, {0, 70, 160}, 2);
  }
  plot::write_png(image, file);
}

int run_evaluate(EvaluateArgs& args) {
  const Mission mission = load_mission(args.mission_file);
  const RiskScene scene{mission.layers,        mission.vehicle,         mission.wind,
                        mission.failure_rates, mission.reference.alt_m,
                        args.common.seed_or(mission.seed)};
  const auto chosen = selected(mission, args);
  const CorridorOptions corridor = corridor_options(args);
  std::unique_ptr<DlaCorridorEvaluator> dla;
  std::unique_ptr<SifCorridorEvaluator> sif;
  if (args.method == "dla") {
    dla = std::make_unique<DlaCorridorEvaluator>(corridor);
  } else {
    SifOptions o = args.sif;
    o.corridor = corridor;
    o.tail_mass = parse_sif_tail_mass(args.tail);
    o.weighting = parse_sif_weighting(args.weighting);
    o.validate();
    sif = std::make_unique<SifCorridorEvaluator>(o, sif_table_for(o, scene, args));
  }
  std::vector<Evaluated> all;
  for (const NamedTrajectory* t : chosen) {
    Evaluated e;
    e.trajectory = t;
    e.evaluation = dla ? dla->evaluate_with_corridors(t->trajectory, scene)
                       : sif->evaluate_with_corridors(t->trajectory, scene);
    all.push_back(std::move(e));
  }
  if (!args.csv_file.empty())
    write_csv(args.csv_file, args.method, all);
  if (!args.png_file.empty())
    write_png_figure(args.png_file, mission, all, args.png_pixels);
  // With --max-risk, a trajectory above the limit is a result outside limits (exit code 1).
  const auto above_limit = [&](const Evaluated& e) {
    return args.max_risk_per_h &&
           e.evaluation.result.fatalities_per_flight_hour > *args.max_risk_per_h;
  };
  bool within = true;
  for (const Evaluated& e : all)
    within = within && !above_limit(e);
  if (args.common.json) {
    nlohmann::json trajectories = nlohmann::json::array();
    for (const Evaluated& e : all) {
      trajectories.push_back(result_json(e));
      if (args.max_risk_per_h)
        trajectories.back()["within_max_risk"] = !above_limit(e);
    }
    nlohmann::json out = {
        {"method", args.method}, {"mission", mission.name}, {"trajectories", trajectories}};
    if (args.max_risk_per_h) {
      out["max_risk_per_flight_hour"] = *args.max_risk_per_h;
      out["within_max_risk"] = within;
    }
    print_json(out);
  } else if (!args.common.quiet) {
    print_human(mission, args.method, all);
    for (const Evaluated& e : all) {
      if (above_limit(e)) {
        std::cout << "\n! trajectory " << e.trajectory->name << ": "
                  << format_number(e.evaluation.result.fatalities_per_flight_hour)
                  << " fatalities per flight hour is above --max-risk "
                  << format_number(*args.max_risk_per_h) << "\n";
      }
    }
  }
  return within ? kOk : kOutsideLimits;
}

}  // namespace

void register_evaluate_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<EvaluateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "evaluate",
      "Risk of the mission's trajectories, per primitive and in total, by the DLA or "
      "SIF corridor of Avanzini & Martinez (exit 0 ok, 2 bad input)");
  cmd->add_option("mission", args->mission_file, "Mission file (riskplan-mission/1 YAML)")
      ->required();
  cmd->add_option("--method", args->method,
                  "dla (deterministic lethal area) or sif (statistical "
                  "impact footprint)")
      ->check(CLI::IsMember({"dla", "sif"}))
      ->capture_default_str();
  cmd->add_option("--trajectory", args->trajectories,
                  "Evaluate only this named trajectory (repeatable; default: all)");
  cmd->add_option("--csv", args->csv_file, "Also write per-primitive risk to this CSV file");
  cmd->add_option("--png", args->png_file,
                  "Also draw population, corridors shaded by risk and ground tracks to this PNG");
  cmd->add_option("--png-size", args->png_pixels, "Longer side of the PNG [pixels]")
      ->check(CLI::Range(16, 8000))
      ->capture_default_str();
  cmd->add_option("--fall", args->fall,
                  "Fall after the failure: parabolic (000) or ballistic "
                  "(quadratic drag, 003)")
      ->check(CLI::IsMember({"parabolic", "ballistic"}))
      ->capture_default_str();
  cmd->add_option("--failure-rate", args->failure_rate,
                  "p_F: the ballistic event's rate, or the total of all four events")
      ->check(CLI::IsMember({"ballistic", "total"}))
      ->capture_default_str();
  cmd->add_option("--sheltering", args->sheltering,
                  "Sheltering layer: none, linear (p_S = S/10) or fatality_001 (001 eq 8)")
      ->check(CLI::IsMember({"none", "linear", "fatality_001"}))
      ->capture_default_str();
  cmd->add_option("--sigma-h", args->sif.sigma_altitude_m, "SIF: height error sigma_h [m]")
      ->capture_default_str();
  cmd->add_option("--sigma-v", args->sif.sigma_airspeed_mps, "SIF: speed error sigma_V [m/s]")
      ->capture_default_str();
  cmd->add_option("--sigma-hdot", args->sif.sigma_climb_rate_mps,
                  "SIF: climb-rate error sigma_hdot [m/s]")
      ->capture_default_str();
  cmd->add_option("--sigma-s", args->sif.sigma_cross_track_m,
                  "SIF: cross-track position error sigma_s [m]")
      ->capture_default_str();
  cmd->add_option("--sigma-vs", args->sif.sigma_cross_speed_mps,
                  "SIF: cross-track speed error sigma_v [m/s]")
      ->capture_default_str();
  cmd->add_option("--samples", args->sif.samples, "SIF: Monte Carlo draws per state")
      ->capture_default_str();
  cmd->add_option("--tail", args->tail,
                  "SIF: the 1.1% outside 3 sigma: spread over the rings "
                  "or drop")
      ->check(CLI::IsMember({"spread", "drop"}))
      ->capture_default_str();
  cmd->add_option("--weighting", args->weighting,
                  "SIF: conserving (ring densities) or printed_000 (000's Gamma_j as printed)")
      ->check(CLI::IsMember({"conserving", "printed_000"}))
      ->capture_default_str();
  cmd->add_option("--cache-dir", args->cache_dir,
                  "SIF: folder for the cached tables (default $XDG_CACHE_HOME/riskplan or "
                  "~/.cache/riskplan)");
  cmd->add_flag("--no-cache", args->no_cache, "SIF: neither read nor write the table cache");
  cmd->add_option_function<double>(
         "--max-risk", [args](double v) { args->max_risk_per_h = v; },
         "Limit on fatalities per flight hour (e.g. 1e-6): exit code 1 when a trajectory is above")
      ->check(CLI::PositiveNumber);
  add_common_options(*cmd, args->common);
  cmd->footer(
      "Example:\n  mission-planner evaluate missions/examples/coastal_town.yaml "
      "--method sif --trajectory C --png c.png");
  cmd->callback([args, &exit_code] {
    exit_code = run_guarded(args->common, [&] { return run_evaluate(*args); });
  });
}

}  // namespace riskplan::cli
