#include "riskplan/risk/evaluators/sif_table.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <istream>
#include <iterator>
#include <memory>
#include <ostream>
#include <set>
#include <sstream>
#include <utility>

#include "riskplan/core/checksum.hpp"
#include "riskplan/core/error.hpp"

namespace riskplan {
namespace {

// Version 2: a checksum line after "end" (version 1 tables had none and are rebuilt).
constexpr const char* kHeader = "riskplan-sif-table 2";
constexpr const char* kChecksumPrefix = "checksum fnv1a64 ";

std::string full(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string hex(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

using Fields = std::vector<std::pair<std::string, std::string>>;

Fields fields_of(const SifTableSpec& s) {
  const bool drag = s.fall_model == FallModel::ballistic;
  auto d = [drag](double v) { return full(drag ? v : 0.0); };
  return {{"sigma_altitude_m", full(s.sigma_altitude_m)},
          {"sigma_airspeed_mps", full(s.sigma_airspeed_mps)},
          {"sigma_climb_rate_mps", full(s.sigma_climb_rate_mps)},
          {"sigma_cross_track_m", full(s.sigma_cross_track_m)},
          {"sigma_cross_speed_mps", full(s.sigma_cross_speed_mps)},
          {"person_height_m", full(s.person_height_m)},
          {"gravity_mps2", full(s.gravity_mps2)},
          {"fall_model", std::string(to_string(s.fall_model))},
          {"ballistic_method", drag ? std::string(to_string(s.ballistic_method)) : "-"},
          {"mass_kg", d(s.mass_kg)},
          {"frontal_area_m2", d(s.frontal_area_m2)},
          {"drag_coef", d(s.drag_coef)},
          {"air_density_kgpm3", d(s.air_density_kgpm3)},
          {"samples", std::to_string(s.samples)},
          {"seed", std::to_string(s.seed)},
          {"max_sqrt_pi", full(s.axes.max_sqrt_pi)},
          {"sqrt_pi_nodes", std::to_string(s.axes.sqrt_pi_nodes)},
          {"min_h_hat", full(s.axes.min_h_hat)},
          {"max_h_hat", full(s.axes.max_h_hat)},
          {"h_hat_nodes", std::to_string(s.axes.h_hat_nodes)},
          {"max_abs_climb_number", full(s.axes.max_abs_climb_number)},
          {"climb_nodes", std::to_string(s.axes.climb_nodes)}};
}

SifOptions options_of(const SifTableSpec& s) {
  SifOptions o;
  o.sigma_altitude_m = s.sigma_altitude_m;
  o.sigma_airspeed_mps = s.sigma_airspeed_mps;
  o.sigma_climb_rate_mps = s.sigma_climb_rate_mps;
  o.sigma_cross_track_m = s.sigma_cross_track_m;
  o.sigma_cross_speed_mps = s.sigma_cross_speed_mps;
  o.samples = s.samples;
  o.corridor.person.height_m = s.person_height_m;
  return o;
}

std::unique_ptr<DescentModel> fall_of(const SifTableSpec& s) {
  if (s.fall_model == FallModel::parabolic)
    return std::make_unique<ParabolicDescent>(ParabolicParams{1.0, s.gravity_mps2});
  BallisticParams p;
  p.mass_kg = s.mass_kg;
  p.frontal_area_m2 = s.frontal_area_m2;
  p.air_density_kgpm3 = s.air_density_kgpm3;
  p.gravity_mps2 = s.gravity_mps2;
  return std::make_unique<BallisticDescent>(p, s.ballistic_method);
}

double ratio(double value, double reference) {
  return reference > 0.0 ? value / reference : 1.0;
}

// Drag-free fall time from (h0, hdot0) in units of sqrt(h0 / g), for the climb number q:
// q + sqrt(q^2 + 2). The mean throw over h0 times this is sqrt(Pi) for the parabola.
double unit_fall_time(double q) {
  return q + std::sqrt(q * q + 2.0);
}

double node_value(std::size_t i, std::size_t n, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(n - 1);
}

// Cell index and fraction of x on n uniform nodes over [lo, hi]; x is inside.
std::pair<std::size_t, double> locate(double x, std::size_t n, double lo, double hi) {
  const double pos = (x - lo) / (hi - lo) * static_cast<double>(n - 1);
  const auto i = static_cast<std::size_t>(std::min(std::floor(pos), static_cast<double>(n - 2)));
  return {i, pos - static_cast<double>(i)};
}

[[noreturn]] void bad_line(std::size_t line, const std::string& what) {
  throw InputError("SIF table text, line " + std::to_string(line) + ": " + what);
}

std::size_t parse_size(const std::string& v, std::size_t line, const std::string& name) {
  char* end = nullptr;
  const unsigned long long x = std::strtoull(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || v[0] == '-')
    bad_line(line, name + " must be a whole number, got '" + v + "'");
  return static_cast<std::size_t>(x);
}

double parse_double(const std::string& v, std::size_t line, const std::string& name) {
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !std::isfinite(x))
    bad_line(line, name + " must be a finite number, got '" + v + "'");
  return x;
}

void set_field(SifTableSpec& s, const std::string& name, const std::string& v, std::size_t line) {
  auto dbl = [&](double& target) { target = parse_double(v, line, name); };
  auto size = [&](std::size_t& target) { target = parse_size(v, line, name); };
  if (name == "sigma_altitude_m")
    dbl(s.sigma_altitude_m);
  else if (name == "sigma_airspeed_mps")
    dbl(s.sigma_airspeed_mps);
  else if (name == "sigma_climb_rate_mps")
    dbl(s.sigma_climb_rate_mps);
  else if (name == "sigma_cross_track_m")
    dbl(s.sigma_cross_track_m);
  else if (name == "sigma_cross_speed_mps")
    dbl(s.sigma_cross_speed_mps);
  else if (name == "person_height_m")
    dbl(s.person_height_m);
  else if (name == "gravity_mps2")
    dbl(s.gravity_mps2);
  else if (name == "fall_model")
    s.fall_model = parse_fall_model(v);
  else if (name == "ballistic_method") {
    if (v != "-")
      s.ballistic_method = parse_ballistic_method(v);
  } else if (name == "mass_kg")
    dbl(s.mass_kg);
  else if (name == "frontal_area_m2")
    dbl(s.frontal_area_m2);
  else if (name == "drag_coef")
    dbl(s.drag_coef);
  else if (name == "air_density_kgpm3")
    dbl(s.air_density_kgpm3);
  else if (name == "samples")
    size(s.samples);
  else if (name == "seed") {
    char* end = nullptr;
    const unsigned long long x = std::strtoull(v.c_str(), &end, 10);
    if (v.empty() || *end != '\0' || v[0] == '-')
      bad_line(line, "seed must be a whole number, got '" + v + "'");
    s.seed = static_cast<std::uint64_t>(x);
  } else if (name == "max_sqrt_pi")
    dbl(s.axes.max_sqrt_pi);
  else if (name == "sqrt_pi_nodes")
    size(s.axes.sqrt_pi_nodes);
  else if (name == "min_h_hat")
    dbl(s.axes.min_h_hat);
  else if (name == "max_h_hat")
    dbl(s.axes.max_h_hat);
  else if (name == "h_hat_nodes")
    size(s.axes.h_hat_nodes);
  else if (name == "max_abs_climb_number")
    dbl(s.axes.max_abs_climb_number);
  else if (name == "climb_nodes")
    size(s.axes.climb_nodes);
  else
    bad_line(line, "unknown field '" + name + "'");
}

}  // namespace

void SifTableAxes::validate() const {
  require_positive(max_sqrt_pi, "SIF table max_sqrt_pi");
  require_positive(min_h_hat, "SIF table min_h_hat");
  require_finite(max_h_hat, "SIF table max_h_hat");
  if (!(max_h_hat > min_h_hat)) {
    throw InputError("SIF table max_h_hat (" + full(max_h_hat) + ") must be above min_h_hat (" +
                     full(min_h_hat) + ")");
  }
  require_positive(max_abs_climb_number, "SIF table max_abs_climb_number");
  for (auto [n, name] :
       {std::pair{sqrt_pi_nodes, "sqrt_pi_nodes"}, std::pair{h_hat_nodes, "h_hat_nodes"},
        std::pair{climb_nodes, "climb_nodes"}}) {
    if (n < 2 || n > 10000)
      throw InputError(std::string("SIF table ") + name + " must be in [2, 10000], got " +
                       std::to_string(n));
  }
  if (sqrt_pi_nodes * h_hat_nodes * climb_nodes > 10'000'000)
    throw InputError("SIF table has more than 10^7 nodes");
}

std::string SifTableSpec::key() const {
  std::string k = "riskplan-sif-table/1";
  for (const auto& [name, value] : fields_of(*this))
    k += " " + name + "=" + value;
  return k;
}

std::string SifTableSpec::key_hash() const {
  return hex16(fnv1a_64(key()));
}

void SifTableSpec::validate() const {
  SifOptions o = options_of(*this);
  o.validate();
  require_positive(person_height_m, "SIF table person_height_m");
  require_positive(gravity_mps2, "SIF table gravity_mps2");
  if (fall_model == FallModel::ballistic) {
    require_positive(mass_kg, "SIF table mass_kg");
    require_positive(frontal_area_m2, "SIF table frontal_area_m2");
    require_non_negative(drag_coef, "SIF table drag_coef");
    require_positive(air_density_kgpm3, "SIF table air_density_kgpm3");
  }
  axes.validate();
}

SifTableSpec sif_table_spec(const SifOptions& options, const RiskScene& scene,
                            const SifTableAxes& axes) {
  options.validate();
  SifTableSpec s;
  s.sigma_altitude_m = options.sigma_altitude_m;
  s.sigma_airspeed_mps = options.sigma_airspeed_mps;
  s.sigma_climb_rate_mps = options.sigma_climb_rate_mps;
  s.sigma_cross_track_m = options.sigma_cross_track_m;
  s.sigma_cross_speed_mps = options.sigma_cross_speed_mps;
  s.person_height_m = options.corridor.person.height_m;
  s.fall_model = options.corridor.fall_model;
  if (s.fall_model == FallModel::ballistic) {
    s.ballistic_method = options.corridor.ballistic_method;
    s.mass_kg = scene.vehicle.mass_kg;
    s.frontal_area_m2 = scene.vehicle.descent.frontal_area_m2;
    s.drag_coef = scene.vehicle.descent.ballistic_drag_coef.mean();
    s.air_density_kgpm3 = corridor_air_density_kgpm3(scene, options.corridor);
  }
  s.samples = options.samples;
  s.seed = scene.seed;
  s.axes = axes;
  s.validate();
  return s;
}

SifTable SifTable::build(const SifTableSpec& spec) {
  spec.validate();
  SifTable table;
  table.spec_ = spec;
  const SifTableAxes& a = spec.axes;
  const SifOptions options = options_of(spec);
  const auto fall = fall_of(spec);
  const auto draws = sif_standard_draws(spec.samples, spec.seed);
  const double ln_lo = std::log(a.min_h_hat), ln_hi = std::log(a.max_h_hat);
  table.nodes_.reserve(a.sqrt_pi_nodes * a.h_hat_nodes * a.climb_nodes);
  for (std::size_t i = 0; i < a.sqrt_pi_nodes; ++i) {
    const double s = node_value(i, a.sqrt_pi_nodes, 0.0, a.max_sqrt_pi);
    for (std::size_t j = 0; j < a.h_hat_nodes; ++j) {
      const double h0 = spec.person_height_m * std::exp(node_value(j, a.h_hat_nodes, ln_lo, ln_hi));
      const double scale = std::sqrt(spec.gravity_mps2 * h0);
      for (std::size_t l = 0; l < a.climb_nodes; ++l) {
        const double q =
            node_value(l, a.climb_nodes, -a.max_abs_climb_number, a.max_abs_climb_number);
        const SifState st{s * scale, h0, q * scale};
        const SifStats mc = sif_monte_carlo(st, options, *fall, spec.drag_coef, draws);
        const SifStats ref = sif_linearised_parabolic(st, options, spec.gravity_mps2);
        table.nodes_.push_back(
            {mc.mean_along_m / (h0 * unit_fall_time(q)), mc.mean_cross_m / h0,
             ratio(mc.sigma_along_m * mc.sigma_along_m, ref.sigma_along_m * ref.sigma_along_m),
             ratio(mc.sigma_cross_m * mc.sigma_cross_m, ref.sigma_cross_m * ref.sigma_cross_m),
             mc.correlation});
      }
    }
  }
  return table;
}

std::optional<SifStats> SifTable::lookup(const SifState& state) const {
  require_non_negative(state.ground_speed_mps, "SIF state ground_speed_mps");
  require_positive(state.altitude_m, "SIF state altitude_m");
  require_finite(state.climb_rate_mps, "SIF state climb_rate_mps");
  const SifTableAxes& a = spec_.axes;
  const double h0 = state.altitude_m;
  const double scale = std::sqrt(spec_.gravity_mps2 * h0);
  const double s = state.ground_speed_mps / scale;
  const double h_hat = h0 / spec_.person_height_m;
  const double q = state.climb_rate_mps / scale;
  if (!(s <= a.max_sqrt_pi) || !(h_hat >= a.min_h_hat && h_hat <= a.max_h_hat) ||
      !(std::abs(q) <= a.max_abs_climb_number))
    return std::nullopt;
  const auto [i, fi] = locate(s, a.sqrt_pi_nodes, 0.0, a.max_sqrt_pi);
  const auto [j, fj] =
      locate(std::log(h_hat), a.h_hat_nodes, std::log(a.min_h_hat), std::log(a.max_h_hat));
  const auto [l, fl] = locate(q, a.climb_nodes, -a.max_abs_climb_number, a.max_abs_climb_number);
  std::array<double, 5> v{};
  for (int di = 0; di < 2; ++di) {
    const double wi = di ? fi : 1.0 - fi;
    for (int dj = 0; dj < 2; ++dj) {
      const double wj = dj ? fj : 1.0 - fj;
      for (int dl = 0; dl < 2; ++dl) {
        const double w = wi * wj * (dl ? fl : 1.0 - fl);
        if (w == 0.0)
          continue;
        const std::size_t idx = ((i + di) * a.h_hat_nodes + (j + dj)) * a.climb_nodes + (l + dl);
        for (std::size_t c = 0; c < 5; ++c)
          v[c] += w * nodes_[idx][c];
      }
    }
  }
  const SifStats ref = sif_linearised_parabolic(state, options_of(spec_), spec_.gravity_mps2);
  SifStats out;
  out.mean_along_m = v[0] * h0 * unit_fall_time(q);
  out.mean_cross_m = v[1] * h0;
  out.sigma_along_m = ref.sigma_along_m * std::sqrt(std::max(0.0, v[2]));
  out.sigma_cross_m = ref.sigma_cross_m * std::sqrt(std::max(0.0, v[3]));
  out.correlation = v[4];
  return out;
}

void SifTable::serialize(std::ostream& out) const {
  std::ostringstream body;
  body << kHeader << "\n";
  for (const auto& [name, value] : fields_of(spec_))
    body << name << " " << value << "\n";
  body << "nodes " << nodes_.size() << "\n";
  for (const auto& n : nodes_) {
    body << hex(n[0]) << " " << hex(n[1]) << " " << hex(n[2]) << " " << hex(n[3]) << " "
         << hex(n[4]) << "\n";
  }
  body << "end\n";
  const std::string text = body.str();
  out << text << kChecksumPrefix << hex16(fnv1a_64(text)) << "\n";
}

SifTable SifTable::deserialize(std::istream& stream) {
  const std::string all{std::istreambuf_iterator<char>(stream), std::istreambuf_iterator<char>()};
  std::istringstream in(all);
  std::string text;
  std::size_t line_no = 0;
  auto next = [&](const char* expecting) {
    if (!std::getline(in, text))
      bad_line(line_no + 1, std::string("unexpected end of text, expected ") + expecting);
    ++line_no;
    return text;
  };
  if (next("the header") != kHeader)
    bad_line(line_no, "expected '" + std::string(kHeader) + "', got '" + text + "'");
  SifTable table;
  const std::size_t field_count = fields_of(table.spec_).size();
  std::set<std::string> seen;  // field_count distinct known names: every field is present
  for (std::size_t f = 0; f < field_count; ++f) {
    const std::string line = next("a spec field");
    const auto space = line.find(' ');
    if (space == std::string::npos)
      bad_line(line_no, "expected 'name value', got '" + line + "'");
    const std::string name = line.substr(0, space);
    if (!seen.insert(name).second)
      bad_line(line_no, "field '" + name + "' appears twice");
    try {
      set_field(table.spec_, name, line.substr(space + 1), line_no);
    } catch (const InputError& e) {
      const std::string what = e.what();
      if (what.rfind("SIF table text", 0) == 0)
        throw;
      bad_line(line_no, what);
    }
  }
  table.spec_.validate();
  const std::string count_line = next("'nodes N'");
  if (count_line.rfind("nodes ", 0) != 0)
    bad_line(line_no, "expected 'nodes N', got '" + count_line + "'");
  const std::size_t count = parse_size(count_line.substr(6), line_no, "nodes");
  const SifTableAxes& a = table.spec_.axes;
  if (count != a.sqrt_pi_nodes * a.h_hat_nodes * a.climb_nodes)
    bad_line(line_no, "node count " + std::to_string(count) + " does not match the axes");
  table.nodes_.resize(count);
  for (auto& node : table.nodes_) {
    std::istringstream row(next("a node line"));
    for (double& v : node) {
      std::string token;
      if (!(row >> token))
        bad_line(line_no, "expected 5 numbers");
      v = parse_double(token, line_no, "node value");
    }
  }
  if (next("'end'") != "end")
    bad_line(line_no, "expected 'end', got '" + text + "'");
  // The parse above finds malformed text; the checksum finds a damaged but well-formed one.
  const std::string body = all.substr(0, static_cast<std::size_t>(in.tellg()));
  const std::string expected = kChecksumPrefix + hex16(fnv1a_64(body));
  if (next("the checksum line") != expected) {
    bad_line(line_no, "checksum mismatch: expected '" + expected + "', got '" + text +
                          "' (the table is damaged)");
  }
  if (std::getline(in, text))
    bad_line(line_no + 1, "text after the checksum line");
  return table;
}

std::string SifTable::to_string() const {
  std::ostringstream out;
  serialize(out);
  return out.str();
}

SifTable SifTable::from_string(const std::string& text) {
  std::istringstream in(text);
  return deserialize(in);
}

}  // namespace riskplan
