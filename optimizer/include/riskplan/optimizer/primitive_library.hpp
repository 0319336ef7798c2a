#pragma once
// A library of lattice moves: short sequences of Avanzini primitives (000 "Motion Primitives",
// each a constant (V, hdot, chidot) segment) that start and end exactly on a lattice of
// positions, headings and altitude layers, and that the vehicle can fly (000 "Performance
// Limitations": the limits n_z, C_L and P_n are constant along a primitive, so checking each
// primitive once makes every path built from the library feasible).
//
// Lattice (the choice made here):
//  - Positions are (i, j) * spacing north and east of the lattice origin.
//  - Headings are the directions of small integer offsets, not multiples of 360/N degrees, so
//    that a straight move along a heading ends on a lattice point: 4 headings use the offsets
//    (1,0), (0,1), ...; 8 add (1,1), ...; 16 add (2,1) and (1,2), ... (north, east) steps. The
//    16 headings are therefore 0, 26.57, 45, 63.43, 90, ... degrees.
//  - Altitude layers are given heights above the reference point.
//  - Airspeeds: several within the band of the FlightLimits (issue 11 part 5); a lattice state
//    carries the index of its airspeed.
// Flyability (FlightLimits, enforced by construction so that EVERY concatenation of moves is
// flyable): every primitive lasts at least min_primitive_s, keeps the power reserve, and (fixed
// wings) banks at most max_bank_deg; every move ENDS with a wings-level primitive of at least
// min_primitive_s, so the bank change at a move boundary is the bank of one arc, which is kept
// within max_roll_rate_deg_s * roll_transition_s(min_primitive_s, min_primitive_s); a move
// flies one airspeed except a speed change, whose primitives step by at most
// max_accel_mps2 * min_primitive_s (so every airspeed step meets the acceleration limit).
// Moves generated for every start heading, layer and airspeed:
//  - straight: n offset steps along the heading, for n = n_min .. 2 n_min - 1 where n_min is the
//    fewest steps of at least min_primitive_s (so that straights of any n >= n_min steps can be
//    flown as one merged primitive);
//  - turn: by 1..max_heading_steps heading steps left or right, as [straight] + arc + straight,
//    the arc flown at the turn rate below (slower when the turn is short, so the arc lasts
//    min_primitive_s), the first straight 0 or >= V min_primitive_s, the last >= V
//    min_primitive_s, solved so that the end lands on the lattice point that gives the
//    shortest move;
//  - climb / descent: a straight of n offset steps that changes to the adjacent layer, n the
//    smallest that keeps the flight-path angle within the limit and the primitive feasible;
//  - speed change: to the adjacent airspeed (up or down), straight, in steps of at most
//    max_accel_mps2 * min_primitive_s, ending on the lattice point n_min steps or more ahead;
//  - hover turn (rotorcraft only, from the lowest airspeed when it is within one acceleration
//    step of hover): V = 0, heading change of 1..max_heading_steps steps.
// The turn rate of an airspeed is the smallest of: turn_rate_fraction times the largest turn
// rate that keeps the power reserve and the vehicle limits (bisection on check_feasibility at
// the highest layer), max_turn_rate_radps, and (fixed wings) the rate of the bank limit
// g tan(bank) / V with bank = min(max_bank_deg, the roll-rate bound above). A move that breaks a
// limit is left out and named in notes().

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "riskplan/core/types.hpp"
#include "riskplan/core/vehicle.hpp"
#include "riskplan/optimizer/flight_limits.hpp"
#include "riskplan/primitives/primitive.hpp"

namespace riskplan {

/// What to build the library from (mirrors the mission's PlanningSpec, which the optimizer does
/// not depend on, plus the generation limits).
struct PrimitiveLibraryOptions {
  /// Airspeeds of the moves [m/s], each > 0 and inside the airspeed band, increasing; empty:
  /// airspeed_count speeds spread evenly over the band.
  std::vector<double> airspeeds_mps;
  /// Number of airspeeds when airspeeds_mps is empty, >= 1 (1: the cruise speed, or the middle
  /// of the band when the cruise speed lies outside it).
  unsigned airspeed_count = 3;
  /// Flyability limits every move keeps (see the file comment).
  FlightLimits limits;
  /// Altitude layers above the reference point [m], strictly increasing, at least one.
  std::vector<double> altitude_layers_m;
  unsigned headings = 16;           ///< lattice headings: 4, 8 or 16
  double lattice_spacing_m = 25.0;  ///< lattice position step [m], > 0
  /// Turns by 1..this many heading steps, < headings / 2; 0: min(2, headings / 2 - 1).
  unsigned max_heading_steps = 0;
  double turn_rate_fraction = 0.8;         ///< of the largest feasible turn rate, in (0, 1]
  double max_turn_rate_radps = 0.6;        ///< cap on the turn rate used [rad/s], > 0
  double max_flight_path_angle_rad = 0.2;  ///< steepest climb/descent, in (0, pi/2)
  unsigned max_climb_steps = 64;           ///< longest climb/descent in offset steps, >= 1
  /// Bound on |climb rate| [m/s], >= 0; 0: a quarter of cruise (climb_rate_bound_mps, the NLP's).
  double max_climb_rate_mps = 0.0;
  bool hover_turns = true;             ///< rotorcraft: also turn on the spot (V = 0)
  double hover_turn_rate_radps = 0.5;  ///< turn rate of hover turns [rad/s], > 0
  double reference_alt_msl_m = 0.0;    ///< altitude of the reference point above sea level [m]
  double gravity_mps2 = 9.80665;       ///< > 0

  /// Throws InputError naming the field and value.
  void validate() const;
};

/// What a move does.
enum class MoveKind { straight, turn, climb, descent, hover_turn, speed_change };

/// "straight", "turn", "climb", "descent", "hover_turn", "speed_change".
std::string_view to_string(MoveKind kind);

/// One lattice move: from (start_heading, start_layer) at any lattice point to the lattice point
/// (d_north, d_east) steps away with end_heading and end_layer. The primitives are flown in
/// order starting at the start heading; their end lands on the lattice point to rounding
/// (< 1e-9 m).
struct LatticeMove {
  MoveKind kind = MoveKind::straight;
  unsigned start_heading = 0;  ///< heading index
  unsigned end_heading = 0;
  unsigned start_layer = 0;  ///< altitude layer index
  unsigned end_layer = 0;
  unsigned start_speed = 0;  ///< airspeed index (into airspeeds_mps())
  unsigned end_speed = 0;
  int d_north = 0;                    ///< lattice steps north
  int d_east = 0;                     ///< lattice steps east
  double airspeed_mps = 0.0;          ///< the airspeed of the start state
  std::vector<Primitive> primitives;  ///< constant-(V, hdot, chidot) segments
  double duration_s = 0.0;
  double ground_length_m = 0.0;  ///< length of the ground track [m]
  /// Smallest power margin P_max - P_n over the primitives [W] (> 0: all feasible).
  double min_power_margin_w = 0.0;
};

/// A connection between an exact pose and the lattice (or the goal): its primitives, flown from
/// `from`, and where it ends.
struct LatticeConnector {
  std::vector<Primitive> primitives;
  int d_north = 0;           ///< lattice steps from the start point (start connectors)
  int d_east = 0;            ///< lattice steps from the start point (start connectors)
  unsigned end_heading = 0;  ///< lattice heading at the end (start connectors)
  double duration_s = 0.0;
  double length_m = 0.0;
};

/// The generated library. Immutable after construction; const methods are thread-safe.
class PrimitiveLibrary {
 public:
  /// Generates the moves. Throws InputError for invalid options or vehicle, naming the field,
  /// or when no move at all is feasible from some heading and layer (e.g. every airspeed is
  /// below the stall speed), naming the heading, layer and the reasons.
  PrimitiveLibrary(const Vehicle& vehicle, const PrimitiveLibraryOptions& options);

  const PrimitiveLibraryOptions& options() const { return options_; }
  const Vehicle& vehicle() const { return vehicle_; }
  /// The airspeeds used [m/s], increasing (the options', or spread over the band).
  const std::vector<double>& airspeeds_mps() const { return airspeeds_; }
  unsigned speed_count() const { return static_cast<unsigned>(airspeeds_.size()); }
  /// The airspeed band [m/s] the limits resolve to for this vehicle (see missions/README.md).
  double min_airspeed_mps() const { return band_lo_; }
  double max_airspeed_mps() const { return band_hi_; }
  /// Index of the airspeed closest to `airspeed_mps` (the start state's airspeed).
  unsigned nearest_speed(double airspeed_mps) const;
  /// Turn rate of the turns at airspeed index `speed` [rad/s] (0 when no turn is flyable).
  double turn_rate_radps(unsigned speed) const;
  /// The largest bank an arc may have so that rolling into it from wings level meets the roll
  /// rate and the bank limit [rad].
  double max_entry_bank_rad() const { return entry_bank_rad_; }
  /// Whether one primitive keeps every limit of the options (vehicle feasibility at the air
  /// density of `alt_msl_m`, power reserve, bank, duration, airspeed band); why not otherwise.
  std::optional<std::string> primitive_violation(const Primitive& primitive,
                                                 double alt_msl_m) const;
  /// Connects a start pose at the lattice origin (0, 0) in layer `layer` with any heading to a
  /// lattice state: an arc to a lattice heading (left or right, the nearest two headings tried)
  /// then a straight of at least min_primitive_s to a lattice point, at airspeed index `speed`.
  /// The shortest flyable one; std::nullopt when none is.
  std::optional<LatticeConnector> start_connector(double heading_rad, unsigned layer,
                                                  unsigned speed) const;
  /// Connects the lattice state (heading `heading`, layer, airspeed `speed`) at relative
  /// position 0 to the exact relative position `target_ne` [m] with an end heading within
  /// `heading_tolerance_rad` of `target_heading_rad` (absent: any): [straight] + arc +
  /// [straight], each piece 0 or at least min_primitive_s, level, at the state's airspeed.
  /// The shortest flyable one; std::nullopt when none is.
  std::optional<LatticeConnector> goal_connector(unsigned heading, unsigned layer, unsigned speed,
                                                 const Vec2& target_ne, double target_heading_rad,
                                                 std::optional<double> heading_tolerance_rad) const;
  double spacing_m() const { return options_.lattice_spacing_m; }

  unsigned heading_count() const { return options_.headings; }
  /// Heading k [rad], clockwise from north, in (-pi, pi]. Throws InputError for k out of range.
  double heading_rad(unsigned k) const;
  /// The integer offset (north, east) steps that heading k points along.
  std::pair<int, int> heading_offset(unsigned k) const;
  /// Index of the lattice heading closest to `heading_rad` (any finite angle). Throws
  /// InputError for NaN/inf.
  unsigned nearest_heading(double heading_rad) const;
  /// Index of the heading within `tolerance_rad` of `heading_rad`, if any.
  std::optional<unsigned> heading_index(double heading_rad, double tolerance_rad = 1e-6) const;

  unsigned layer_count() const { return static_cast<unsigned>(options_.altitude_layers_m.size()); }
  /// Altitude of layer l above the reference point [m]. Throws InputError out of range.
  double layer_altitude_m(unsigned l) const;
  /// Index of the layer within `tolerance_m` of `altitude_m`, if any.
  std::optional<unsigned> layer_index(double altitude_m, double tolerance_m = 1e-6) const;

  /// Every move.
  const std::vector<LatticeMove>& moves() const { return moves_; }
  /// Indices (into moves()) of the moves that start at heading k in layer l at airspeed index
  /// `speed`. Throws InputError out of range.
  std::span<const std::size_t> moves_from(unsigned heading, unsigned layer,
                                          unsigned speed = 0) const;
  /// Largest horizontal speed of any move [m/s] (for the heuristic: no move covers ground
  /// faster).
  double top_ground_speed_mps() const { return top_ground_speed_; }
  /// Moves left out and why (infeasible at some airspeed, no lattice solution), one line each.
  const std::vector<std::string>& notes() const { return notes_; }

  /// A short human-readable table: one row per move type and airspeed from heading 0 in layer 0
  /// (the others are rotations/reflections), plus counts.
  std::string table() const;
  /// The whole library as YAML text (options, headings, layers, every move with its
  /// primitives); the caller saves it.
  std::string to_yaml() const;

 private:
  PrimitiveLibraryOptions options_;
  Vehicle vehicle_;
  std::vector<double> airspeeds_;
  std::vector<double> turn_rates_;
  double band_lo_ = 0.0;
  double band_hi_ = 0.0;
  double entry_bank_rad_ = 0.0;
  std::vector<double> headings_rad_;
  std::vector<std::pair<int, int>> offsets_;
  std::vector<LatticeMove> moves_;
  std::vector<std::vector<std::size_t>> by_start_;  // [(speed * layers + layer) * headings + k]
  double top_ground_speed_ = 0.0;
  std::vector<std::string> notes_;
};

}  // namespace riskplan
