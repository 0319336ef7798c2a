#pragma once
// The SIF in 000's non-dimensional description (Pi = V0^2 / (g h0), h_hat = h0 / h_p), computed
// once by Monte Carlo over a grid of states and interpolated. A table is a value: it is built,
// serialised to and read from a stream or string; the library never touches files (the
// command line keeps tables in a cache directory, keyed by SifTableSpec::key()).
//
// Axes: sqrt(Pi) (uniform, so hover Pi = 0 is a node), ln(h_hat) (uniform) and the climb
// number q = hdot0 / sqrt(g h0) (uniform). Stored per node: mu_x / (h0 (q + sqrt(q^2 + 2)))
// (the drag-free throw over h0 is sqrt(Pi) times that factor), mu_y / h0, the correlation,
// and sigma_x^2, sigma_y^2 divided by their first-order parabolic estimate
// (sif_linearised_parabolic), ratios that stay near 1 and vary slowly, so trilinear
// interpolation is accurate (tests/risk/evaluators/sif_table_test.cpp measures it against fresh
// Monte Carlo). All nodes use the same draws (common random numbers), so the interpolated surface
// is smooth, and a node reproduces sif_monte_carlo with the same seed exactly.

#include <array>
#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "riskplan/risk/evaluators/sif_corridor.hpp"

namespace riskplan {

/// Axis ranges and node counts of a SifTable.
struct SifTableAxes {
  double max_sqrt_pi = 12.0;          ///< largest sqrt(Pi) = V0 / sqrt(g h0), > 0
  std::size_t sqrt_pi_nodes = 25;     ///< >= 2
  double min_h_hat = 1.0;             ///< smallest h0 / h_p, > 0
  double max_h_hat = 500.0;           ///< largest h0 / h_p, > min_h_hat
  std::size_t h_hat_nodes = 25;       ///< >= 2
  double max_abs_climb_number = 2.0;  ///< largest |hdot0| / sqrt(g h0), > 0
  std::size_t climb_nodes = 9;        ///< >= 2
  /// Throws InputError naming the field.
  void validate() const;
  bool operator==(const SifTableAxes&) const = default;
};

/// Everything a table depends on (its cache key).
struct SifTableSpec {
  double sigma_altitude_m = 0.0;
  double sigma_airspeed_mps = 0.0;
  double sigma_climb_rate_mps = 0.0;
  double sigma_cross_track_m = 0.0;
  double sigma_cross_speed_mps = 0.0;
  double person_height_m = 1.8;                 ///< h_p of h_hat
  double gravity_mps2 = kStandardGravity_mps2;  ///< g of Pi
  FallModel fall_model = FallModel::parabolic;
  /// The drag fall's inputs (ignored, and written as 0 in the key, for the parabola).
  BallisticMethod ballistic_method = BallisticMethod::accurate;
  double mass_kg = 0.0;
  double frontal_area_m2 = 0.0;
  double drag_coef = 0.0;
  double air_density_kgpm3 = 0.0;
  std::size_t samples = 2000;
  std::uint64_t seed = 1;
  SifTableAxes axes;

  /// One line "riskplan-sif-table/1 name=value ..." with every input at full precision; two
  /// specs that give the same table have the same key.
  std::string key() const;
  /// 64-bit FNV-1a of key(), as 16 hex digits (for cache file names).
  std::string key_hash() const;
  /// Throws InputError naming the field.
  void validate() const;
};

/// The spec the SIF evaluator needs for a scene and options (navigation errors, h_p, fall
/// model and vehicle drag data, samples, the scene's seed) with the given axes. Throws
/// InputError for invalid options or vehicle data.
SifTableSpec sif_table_spec(const SifOptions& options, const RiskScene& scene,
                            const SifTableAxes& axes = {});

/// The interpolated SIF. Immutable after construction; lookup() is thread-safe.
class SifTable {
 public:
  /// Runs the Monte Carlo at every node (samples x nodes falls). Throws InputError for an
  /// invalid spec.
  static SifTable build(const SifTableSpec& spec);

  /// Interpolated stats for a state, or std::nullopt outside the table (h_hat, sqrt(Pi) or the
  /// climb number out of range). Throws InputError for a non-finite state or h0 <= 0.
  std::optional<SifStats> lookup(const SifState& state) const;

  /// The inputs it was built from.
  const SifTableSpec& spec() const { return spec_; }
  /// Number of states tabulated (product of the axes' node counts).
  std::size_t node_count() const { return nodes_.size(); }

  /// Writes the table as text: a header line, the spec fields, the node values (hex floats, so
  /// reading gives the same bits), an end line and a checksum line (64-bit FNV-1a of everything
  /// before it, core/checksum.hpp).
  void serialize(std::ostream& out) const;
  /// Reads what serialize() wrote. Throws InputError naming the line for anything else
  /// (truncated text, unknown format version, wrong node count, non-finite values, a checksum
  /// that does not match the text, text after the checksum).
  static SifTable deserialize(std::istream& in);
  std::string to_string() const;
  static SifTable from_string(const std::string& text);

 private:
  SifTable() = default;
  SifTableSpec spec_;
  std::vector<std::array<double, 5>> nodes_;  // mu_x scaled, mu_y/h0, ratio_x, ratio_y, rho
};

}  // namespace riskplan
