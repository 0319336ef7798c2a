#include "evaluator_setup.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <system_error>
#include <utility>

#include "riskplan/api/api.hpp"
#include "riskplan/api/evaluator_settings.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/file_io.hpp"
#include "riskplan/core/format.hpp"
#include "riskplan/risk/evaluators/map_evaluator.hpp"
#include "riskplan/risk/evaluators/path_pof.hpp"
#include "riskplan/risk/evaluators/risk_map.hpp"
#include "riskplan/risk/evaluators/sif_table.hpp"

namespace riskplan::cli {
namespace {

namespace fs = std::filesystem;

// Ranges of the SIF's navigation errors: one standard deviation of height or cross-track
// position [m] and of a speed [m/s]; far above any navigation system, far below overflow.
constexpr PhysicalRange kSigmaLengthM{0.0, 1e4, "m"};
constexpr PhysicalRange kSigmaSpeedMps{0.0, 100.0, "m/s"};
// The SIF draws all its samples at once (5 doubles each) and reuses them: 1e7 draws hold
// 400 MB, above which a Monte Carlo estimate gains nothing measurable anyway.
constexpr std::size_t kMaxSifSamples = 10'000'000;

void note(const CommonOptions& common, const std::string& text) {
  if (!common.quiet)
    std::cerr << "mission-planner: " << text << "\n";
}

// Where SIF tables are cached, or nothing when no folder can be named.
std::optional<fs::path> cache_folder(const EvaluatorArgs& args) {
  if (!args.cache_dir.empty())
    return fs::path(args.cache_dir);
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
    return fs::path(xdg) / "riskplan";
  if (const char* home = std::getenv("HOME"); home && *home)
    return fs::path(home) / ".cache" / "riskplan";
  return std::nullopt;
}

// A cached table larger than this is not a table this program wrote (10^7 nodes at most, about
// 120 bytes each).
constexpr std::uint64_t kMaxCacheBytes = 2'000'000'000ull;

// The cached table for `spec`, or nothing (then it is rebuilt). A table that fails its checksum
// or parse is rebuilt with a warning; the file read is recorded so no output replaces it.
std::optional<SifTable> read_cached(const fs::path& file, const SifTableSpec& spec,
                                    const CommonOptions& common) {
  std::error_code ec;
  if (!fs::exists(file, ec))
    return std::nullopt;
  common.run->add_input(file);
  try {
    SifTable table = SifTable::from_string(read_regular_file(file, kMaxCacheBytes));
    if (table.spec().key() == spec.key())
      return table;
    note(common, "cached SIF table " + file.string() + " is for other inputs; rebuilding it");
  } catch (const Error& e) {
    note(common, "warning: cached SIF table " + file.string() + " failed its check (" + e.what() +
                     "); rebuilding it");
  }
  return std::nullopt;
}

// Written atomically (concurrent runs never read half a table) and never onto another file the
// run read; a cache that cannot be written is only a note: the table is rebuilt next time.
void write_cached(const fs::path& file, const SifTable& table, const Mission& mission,
                  const CommonOptions& common) {
  std::error_code ec;
  fs::create_directories(file.parent_path(), ec);
  try {
    // A damaged table this run read is replaced by its rebuilt copy; no other input is.
    std::vector<fs::path> inputs = inputs_of(mission, common);
    std::erase(inputs, file);
    OutputSet outputs(std::move(inputs));
    outputs.stage_text(file, table.to_string());
    outputs.commit();
  } catch (const Error& e) {
    note(common, std::string("cannot write the SIF table cache (") + e.what() +
                     "); it will be rebuilt next time");
  }
}

std::shared_ptr<const SifTable> sif_table_for(const SifOptions& options, const RiskScene& scene,
                                              const EvaluatorArgs& args, const Mission& mission,
                                              const CommonOptions& common) {
  const SifTableSpec spec = sif_table_spec(options, scene);
  const auto folder = args.no_cache ? std::nullopt : cache_folder(args);
  const fs::path file = folder ? *folder / ("sif-table-" + spec.key_hash() + ".txt") : fs::path();
  if (folder) {
    if (auto cached = read_cached(file, spec, common))
      return std::make_shared<const SifTable>(std::move(*cached));
  }
  const SifTableAxes& a = spec.axes;
  note(common, "computing the SIF table once (" +
                   std::to_string(a.sqrt_pi_nodes * a.h_hat_nodes * a.climb_nodes) + " states x " +
                   std::to_string(spec.samples) + " draws)" +
                   (folder ? "; it is cached in " + file.string() : std::string()));
  common.stage("computing the SIF table");
  auto table = std::make_shared<const SifTable>(SifTable::build(spec));
  if (folder)
    write_cached(file, *table, mission, common);
  return table;
}

// "EVENT=VALUE" flags of the path POF as api::PofEventValue (a value that is no number is NaN,
// which api::pof_options refuses naming the flag and the words given).
std::vector<api::PofEventValue> event_values(const std::vector<std::string>& items,
                                             const std::string& flag) {
  std::vector<api::PofEventValue> out;
  for (const std::string& item : items) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) {
      throw InputError(flag + ": '" + item +
                       "' is not EVENT=VALUE (EVENT: ballistic, glide, parachute, flyaway)");
    }
    const auto value = parse_finite_number(item.substr(eq + 1));
    out.push_back({item.substr(0, eq), value.value_or(std::nan("")), item});
  }
  return out;
}

// The flags as the api's settings by name.
api::EvaluatorSettings settings_of(const EvaluatorArgs& args, const CommonOptions& common) {
  api::EvaluatorSettings s;
  s.method = args.method;
  s.fall = args.fall;
  s.failure_rate = args.failure_rate;
  s.sheltering = args.sheltering;
  s.sif = args.sif;
  s.tail = args.tail;
  s.weighting = args.weighting;
  s.pof_spacing = event_values(args.pof_spacing, "--pof-spacing");
  s.pof_kernel_cell = event_values(args.pof_kernel_cell, "--pof-cell");
  s.pof_population_cell = event_values(args.pof_population_cell, "--pof-population-cell");
  s.keep_cells = args.keep_cells;
  s.threads = common.thread_count();
  return s;
}

std::unique_ptr<RiskEvaluator> make_sif(const EvaluatorArgs& args, const Mission& mission,
                                        const RiskScene& scene, const CommonOptions& common) {
  const SifOptions o = api::sif_options(settings_of(args, common));
  return std::make_unique<SifCorridorEvaluator>(o, sif_table_for(o, scene, args, mission, common));
}

}  // namespace

PathPofOptions pof_options(const EvaluatorArgs& args, const CommonOptions& common) {
  return api::pof_options(settings_of(args, common));
}

RiskMapOptions risk_map_options(const Mission& m, const CommonOptions& common,
                                std::optional<double> cell_m) {
  return api::risk_map_options(m, cell_m, "--cell-m", common.thread_count(), common.budget(&m));
}

std::vector<std::string> evaluator_methods() {
  return api::methods();
}

void add_evaluator_options(CLI::App& cmd, EvaluatorArgs& args) {
  cmd.add_option("--method", args.method,
                 "dla (deterministic lethal area, 000), sif (statistical impact footprint, "
                 "000), pof (probability of fatality along the path, 004) or map (the track "
                 "integrated over the risk map of 001)")
      ->check(CLI::IsMember(evaluator_methods()))
      ->capture_default_str();
  cmd.add_option("--fall", args.fall,
                 "Corridors: fall after the failure, parabolic (000) or ballistic "
                 "(quadratic drag, 003)")
      ->check(CLI::IsMember({"parabolic", "ballistic"}))
      ->capture_default_str();
  cmd.add_option("--failure-rate", args.failure_rate,
                 "Corridors: p_F is the ballistic event's rate, or the total of all four events")
      ->check(CLI::IsMember({"ballistic", "total"}))
      ->capture_default_str();
  cmd.add_option("--sheltering", args.sheltering,
                 "Sheltering layer: none, linear (p_S = S/10) or fatality_001 (001 eq 8)")
      ->check(CLI::IsMember({"none", "linear", "fatality_001"}))
      ->capture_default_str();
  add_number_option(cmd, "--sigma-h", args.sif.sigma_altitude_m, "SIF: height error sigma_h [m]",
                    Domain::non_negative)
      ->check(in_range(kSigmaLengthM))
      ->capture_default_str();
  add_number_option(cmd, "--sigma-v", args.sif.sigma_airspeed_mps, "SIF: speed error sigma_V [m/s]",
                    Domain::non_negative)
      ->check(in_range(kSigmaSpeedMps))
      ->capture_default_str();
  add_number_option(cmd, "--sigma-hdot", args.sif.sigma_climb_rate_mps,
                    "SIF: climb-rate error sigma_hdot [m/s]", Domain::non_negative)
      ->check(in_range(kSigmaSpeedMps))
      ->capture_default_str();
  add_number_option(cmd, "--sigma-s", args.sif.sigma_cross_track_m,
                    "SIF: cross-track position error sigma_s [m]", Domain::non_negative)
      ->check(in_range(kSigmaLengthM))
      ->capture_default_str();
  add_number_option(cmd, "--sigma-vs", args.sif.sigma_cross_speed_mps,
                    "SIF: cross-track speed error sigma_v [m/s]", Domain::non_negative)
      ->check(in_range(kSigmaSpeedMps))
      ->capture_default_str();
  add_whole_option(cmd, "--samples", args.sif.samples, "SIF: Monte Carlo draws per state", 2,
                   kMaxSifSamples)
      ->capture_default_str();
  cmd.add_option("--tail", args.tail,
                 "SIF: the 1.1% outside 3 sigma: spread over the rings or drop")
      ->check(CLI::IsMember({"spread", "drop"}))
      ->capture_default_str();
  cmd.add_option("--weighting", args.weighting,
                 "SIF: conserving (ring densities) or printed_000 (000's Gamma_j as printed)")
      ->check(CLI::IsMember({"conserving", "printed_000"}))
      ->capture_default_str();
  cmd.add_option("--cache-dir", args.cache_dir,
                 "SIF: folder for the cached tables (default $XDG_CACHE_HOME/riskplan or "
                 "~/.cache/riskplan)");
  cmd.add_flag("--no-cache", args.no_cache, "SIF: neither read nor write the table cache");
  cmd.add_option("--pof-spacing", args.pof_spacing,
                 "POF: path sample spacing of an event, EVENT=M (repeatable; 004 Table 4: "
                 "ballistic=25 glide=100 parachute=50 flyaway=1000)");
  cmd.add_option("--pof-cell", args.pof_kernel_cell,
                 "POF: impact kernel cell of an event, EVENT=M (repeatable; 004 Table 4: 5, 50, "
                 "20, 1000)");
  cmd.add_option("--pof-population-cell", args.pof_population_cell,
                 "POF: population resolution of an event, EVENT=M (repeatable; 004 Table 4: 25, "
                 "250, 100, 1000)");
}

RiskScene scene_for(const Mission& mission, const CommonOptions& common) {
  return api::scene_of(mission, common.seed);
}

CorridorOptions corridor_options(const EvaluatorArgs& args) {
  api::EvaluatorSettings s;
  s.fall = args.fall;
  s.failure_rate = args.failure_rate;
  s.sheltering = args.sheltering;
  return api::corridor_options(s);
}

std::unique_ptr<RiskEvaluator> make_evaluator(const EvaluatorArgs& args, const Mission& mission,
                                              const RiskScene& scene, const CommonOptions& common) {
  if (args.method == "dla")
    return std::make_unique<DlaCorridorEvaluator>(corridor_options(args));
  if (args.method == "sif")
    return make_sif(args, mission, scene, common);
  if (args.method == "pof")
    return std::make_unique<PathPofEvaluator>(pof_options(args, common));
  if (args.method == "map") {
    note(common, "computing the risk map of 001 for the mission");
    common.stage("computing the risk map of 001 (--method map)");
    const RiskMap map = compute_risk_map(scene.layers, scene.vehicle, scene.wind,
                                         scene.failure_rates, risk_map_options(mission, common));
    return std::make_unique<RiskMapEvaluator>(map);
  }
  std::string names;
  for (const std::string& n : evaluator_methods())
    names += (names.empty() ? "" : ", ") + n;
  throw InputError("--method: unknown evaluator '" + args.method + "' (known: " + names + ")");
}

}  // namespace riskplan::cli
