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
// Moves generated for every start heading, layer and airspeed:
//  - straight: one offset step along the heading (length 1, sqrt2 or sqrt5 spacings);
//  - turn: by 1..max_heading_steps heading steps left or right, as straight + arc + straight,
//    the arc flown at the turn rate below and the two straight lengths (>= 0) solved so that the
//    end lands on the lattice point that gives the shortest move;
//  - climb / descent: a straight of n offset steps that changes to the adjacent layer, n the
//    smallest that keeps the flight-path angle within the limit and the primitive feasible;
//  - hover turn (rotorcraft only): V = 0, heading change of 1..max_heading_steps steps.
// The turn rate of an airspeed is turn_rate_fraction times the largest feasible level turn rate
// at that airspeed (bisection on check_feasibility at the highest layer), capped at
// max_turn_rate_radps. Every primitive of every move passes check_feasibility at the air density
// of the highest altitude it reaches; a move that does not is left out and named in notes().

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "riskplan/core/types.hpp"
#include "riskplan/core/vehicle.hpp"
#include "riskplan/primitives/primitive.hpp"

namespace riskplan {

/// What to build the library from (mirrors the mission's PlanningSpec, which the optimizer does
/// not depend on, plus the generation limits).
struct PrimitiveLibraryOptions {
  /// Airspeeds of the moves [m/s], each > 0; empty: the vehicle's cruise speed.
  std::vector<double> airspeeds_mps;
  /// Altitude layers above the reference point [m], strictly increasing, at least one.
  std::vector<double> altitude_layers_m;
  unsigned headings = 16;            ///< lattice headings: 4, 8 or 16
  double lattice_spacing_m = 25.0;   ///< lattice position step [m], > 0
  unsigned max_heading_steps = 2;    ///< turns by 1..this many heading steps, >= 1, < headings/2
  double turn_rate_fraction = 0.8;   ///< of the largest feasible turn rate, in (0, 1]
  double max_turn_rate_radps = 0.6;  ///< cap on the turn rate used [rad/s], > 0
  double max_flight_path_angle_rad = 0.2;  ///< steepest climb/descent, in (0, pi/2)
  unsigned max_climb_steps = 64;           ///< longest climb/descent in offset steps, >= 1
  bool hover_turns = true;                 ///< rotorcraft: also turn on the spot (V = 0)
  double hover_turn_rate_radps = 0.5;      ///< turn rate of hover turns [rad/s], > 0
  double reference_alt_msl_m = 0.0;        ///< altitude of the reference point above sea level [m]
  double gravity_mps2 = 9.80665;           ///< > 0

  /// Throws InputError naming the field and value.
  void validate() const;
};

/// What a move does.
enum class MoveKind { straight, turn, climb, descent, hover_turn };

/// "straight", "turn", "climb", "descent", "hover_turn".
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
  int d_north = 0;  ///< lattice steps north
  int d_east = 0;   ///< lattice steps east
  double airspeed_mps = 0.0;
  std::vector<Primitive> primitives;  ///< 1 to 3 constant-(V, hdot, chidot) segments
  double duration_s = 0.0;
  double ground_length_m = 0.0;  ///< length of the ground track [m]
  /// Smallest power margin P_max - P_n over the primitives [W] (> 0: all feasible).
  double min_power_margin_w = 0.0;
};

/// The generated library. Immutable after construction; const methods are thread-safe.
class PrimitiveLibrary {
 public:
  /// Generates the moves. Throws InputError for invalid options or vehicle, naming the field,
  /// or when no move at all is feasible from some heading and layer (e.g. every airspeed is
  /// below the stall speed), naming the heading, layer and the reasons.
  PrimitiveLibrary(const Vehicle& vehicle, const PrimitiveLibraryOptions& options);

  const PrimitiveLibraryOptions& options() const { return options_; }
  /// The airspeeds used [m/s] (the options', or the cruise speed).
  const std::vector<double>& airspeeds_mps() const { return airspeeds_; }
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
  /// Indices (into moves()) of the moves that start at heading k in layer l. Throws InputError
  /// out of range.
  std::span<const std::size_t> moves_from(unsigned heading, unsigned layer) const;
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
  std::vector<double> airspeeds_;
  std::vector<double> headings_rad_;
  std::vector<std::pair<int, int>> offsets_;
  std::vector<LatticeMove> moves_;
  std::vector<std::vector<std::size_t>> by_start_;  // [layer * headings + heading]
  double top_ground_speed_ = 0.0;
  std::vector<std::string> notes_;
};

}  // namespace riskplan
