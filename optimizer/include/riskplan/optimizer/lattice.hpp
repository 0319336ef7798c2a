#pragma once
// The lattice over a map: states (position steps, heading, layer), their poses and grid cells,
// applying moves, and turning a sequence of moves into a Trajectory. The search graph is
// implicit: states are numbered on demand (id()), never listed up front.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "riskplan/core/grid.hpp"
#include "riskplan/core/types.hpp"
#include "riskplan/optimizer/primitive_library.hpp"
#include "riskplan/primitives/trajectory.hpp"

namespace riskplan {

/// A lattice state: the point (north, east) * spacing from the lattice origin, heading, layer
/// and airspeed indices of the library.
struct LatticeState {
  int north = 0;
  int east = 0;
  unsigned heading = 0;
  unsigned layer = 0;
  unsigned speed = 0;  ///< airspeed index (the airspeed the state is flown at)
  bool operator==(const LatticeState&) const = default;
};

/// "(north 3, east -2, heading 4, layer 1, airspeed 0)" for messages.
std::string to_string(const LatticeState& state);

/// A library laid over a map. Holds a reference to the library, which must outlive it.
/// Immutable; const methods are thread-safe.
class Lattice {
 public:
  /// `origin_ne` is the position of lattice point (0, 0) (usually the start). The lattice covers
  /// the points whose cell (cell_of) lies in the map. The spacing must be a whole multiple
  /// k >= 1 of the map's cell size (to 1e-9 relative) so that every lattice point sits at the
  /// same place inside its cell and a move's footprint, relative to its start cell, is the same
  /// everywhere. Throws InputError for an invalid map, a non-finite or off-map origin, or a
  /// spacing that is not such a multiple (naming both).
  Lattice(const PrimitiveLibrary& library, const GridGeometry& map, const Vec2& origin_ne);

  const PrimitiveLibrary& library() const { return *library_; }
  const GridGeometry& map() const { return map_; }
  const Vec2& origin_ne() const { return origin_; }
  /// Cells per lattice step (spacing / cell size).
  int cells_per_step() const { return cells_per_step_; }
  /// Range of lattice indices inside the map, inclusive.
  int north_min() const { return north_min_; }
  int north_max() const { return north_max_; }
  int east_min() const { return east_min_; }
  int east_max() const { return east_max_; }
  /// Number of states (points x headings x layers x airspeeds).
  std::uint64_t state_count() const;

  /// True when the state's cell (cell_of) lies in the map and its heading, layer and airspeed
  /// exist.
  bool contains(const LatticeState& state) const;
  /// A number unique to each contained state, < state_count() (the vertex of the implicit
  /// graph). Throws InputError for a state outside the lattice.
  std::uint64_t id(const LatticeState& state) const;
  /// Inverse of id(). Throws InputError for id >= state_count().
  LatticeState state(std::uint64_t id) const;

  /// Position (north, east) of a state's point [m].
  Vec2 position_ne(const LatticeState& state) const;
  /// Pose (NED position with h = layer altitude, heading) of a state.
  Pose pose(const LatticeState& state) const;
  /// The lattice state at a pose: std::nullopt when the pose is not within `tolerance_m` of a
  /// lattice point inside the map, its heading not within `heading_tolerance_rad` of a lattice
  /// heading or its altitude not within `tolerance_m` of a layer.
  std::optional<LatticeState> state_at(const Pose& pose, double tolerance_m = 1e-6,
                                       double heading_tolerance_rad = 1e-6,
                                       unsigned speed = 0) const;
  /// The cell that contains the state's point, by integer arithmetic from the origin's cell
  /// (so all points share one sub-cell offset) as (row, col); out of [0, rows) x [0, cols)
  /// exactly for points outside the lattice. The origin's cell follows GridGeometry::cell_of,
  /// except that an origin on the south or east map edge belongs to the last row / column.
  std::pair<long, long> cell_of(const LatticeState& state) const;

  /// The state after flying move `move` (an index into library().moves()) from `state`. The
  /// move must start at the state's heading and layer (InputError otherwise). The result may
  /// lie outside the lattice (check contains()).
  LatticeState apply(const LatticeState& state, std::size_t move) const;
  /// The trajectory that flies `moves` from `start` (the moves' primitives concatenated, from the
  /// start's pose). Throws InputError when a move does not start where the previous one ended.
  Trajectory trajectory(const LatticeState& start, const std::vector<std::size_t>& moves) const;
  /// The primitives of `moves` flown from `start`, appended to `out` (checked as trajectory()).
  void append_primitives(const LatticeState& start, const std::vector<std::size_t>& moves,
                         std::vector<Primitive>& out) const;

 private:
  std::uint64_t per_point() const;
  const PrimitiveLibrary* library_;
  GridGeometry map_;
  Vec2 origin_;
  int cells_per_step_ = 1;
  long origin_row_ = 0;
  long origin_col_ = 0;
  int north_min_ = 0, north_max_ = 0, east_min_ = 0, east_max_ = 0;
};

}  // namespace riskplan
