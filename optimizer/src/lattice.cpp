#include "riskplan/optimizer/lattice.hpp"

#include <algorithm>
#include <cmath>

#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"

namespace riskplan {
namespace {

long floor_div(long a, long b) {
  long q = a / b;
  if ((a % b != 0) && ((a < 0) != (b < 0)))
    --q;
  return q;
}

long ceil_div(long a, long b) {
  return -floor_div(-a, b);
}

}  // namespace

std::string to_string(const LatticeState& s) {
  return "(north " + std::to_string(s.north) + ", east " + std::to_string(s.east) + ", heading " +
         std::to_string(s.heading) + ", layer " + std::to_string(s.layer) + ", airspeed " +
         std::to_string(s.speed) + ")";
}

Lattice::Lattice(const PrimitiveLibrary& library, const GridGeometry& map, const Vec2& origin_ne)
    : library_(&library), map_(map), origin_(origin_ne) {
  map_.validate();
  require_finite(origin_ne.x(), "lattice origin north_m");
  require_finite(origin_ne.y(), "lattice origin east_m");
  if (!map_.contains(origin_ne)) {
    throw InputError("lattice origin (north " + format_exact(origin_ne.x()) + " m, east " +
                     format_exact(origin_ne.y()) + " m) is outside the map (" + map_.describe() +
                     ")");
  }
  const double ratio = library.spacing_m() / map_.cell_m;
  const double k = std::round(ratio);
  if (k < 1.0 || std::abs(ratio - k) > 1e-9 * k) {
    throw InputError("lattice spacing " + format_exact(library.spacing_m()) +
                     " m must be a whole multiple of the map cell size " +
                     format_exact(map_.cell_m) + " m");
  }
  cells_per_step_ = static_cast<int>(k);
  const auto cell = map_.cell_of(origin_ne);
  if (cell) {
    origin_row_ = static_cast<long>(cell->row);
    origin_col_ = static_cast<long>(cell->col);
  } else {
    // An origin on the south or east outer edge belongs to no cell; give it the last one.
    const double row_f = (map_.north_m - origin_ne.x()) / map_.cell_m;
    const double col_f = (origin_ne.y() - map_.west_m) / map_.cell_m;
    origin_row_ = std::min<long>(static_cast<long>(row_f), static_cast<long>(map_.rows) - 1);
    origin_col_ = std::min<long>(static_cast<long>(col_f), static_cast<long>(map_.cols) - 1);
  }
  const long kk = cells_per_step_;
  const long rows = static_cast<long>(map_.rows);
  const long cols = static_cast<long>(map_.cols);
  // 0 <= origin_row - i k <= rows - 1 and 0 <= origin_col + j k <= cols - 1.
  north_min_ = static_cast<int>(ceil_div(origin_row_ - rows + 1, kk));
  north_max_ = static_cast<int>(floor_div(origin_row_, kk));
  east_min_ = static_cast<int>(ceil_div(-origin_col_, kk));
  east_max_ = static_cast<int>(floor_div(cols - 1 - origin_col_, kk));
}

std::uint64_t Lattice::state_count() const {
  const std::uint64_t ni = static_cast<std::uint64_t>(north_max_ - north_min_ + 1);
  const std::uint64_t nj = static_cast<std::uint64_t>(east_max_ - east_min_ + 1);
  return ni * nj * per_point();
}

std::uint64_t Lattice::per_point() const {
  return static_cast<std::uint64_t>(library_->heading_count()) * library_->layer_count() *
         library_->speed_count();
}

bool Lattice::contains(const LatticeState& s) const {
  return s.north >= north_min_ && s.north <= north_max_ && s.east >= east_min_ &&
         s.east <= east_max_ && s.heading < library_->heading_count() &&
         s.layer < library_->layer_count() && s.speed < library_->speed_count();
}

std::uint64_t Lattice::id(const LatticeState& s) const {
  if (!contains(s))
    throw InputError("lattice state " + to_string(s) + " is outside the lattice");
  const std::uint64_t ni = static_cast<std::uint64_t>(north_max_ - north_min_ + 1);
  const std::uint64_t nj = static_cast<std::uint64_t>(east_max_ - east_min_ + 1);
  (void)ni;
  // Heading and layer vary fastest, so that the states of one point (and of neighbouring
  // points) get nearby numbers: the search's hash table then keeps them close in memory.
  const std::uint64_t hl =
      (static_cast<std::uint64_t>(s.speed) * library_->layer_count() + s.layer) *
          library_->heading_count() +
      s.heading;
  const std::uint64_t point = static_cast<std::uint64_t>(s.north - north_min_) * nj +
                              static_cast<std::uint64_t>(s.east - east_min_);
  return point * per_point() + hl;
}

LatticeState Lattice::state(std::uint64_t id) const {
  if (id >= state_count())
    throw InputError("lattice state id " + std::to_string(id) + " out of range (" +
                     std::to_string(state_count()) + " states)");
  const std::uint64_t ni = static_cast<std::uint64_t>(north_max_ - north_min_ + 1);
  const std::uint64_t nj = static_cast<std::uint64_t>(east_max_ - east_min_ + 1);
  (void)ni;
  const std::uint64_t hl = id % per_point();
  const std::uint64_t point = id / per_point();
  LatticeState s;
  s.heading = static_cast<unsigned>(hl % library_->heading_count());
  s.layer = static_cast<unsigned>((hl / library_->heading_count()) % library_->layer_count());
  s.speed = static_cast<unsigned>(hl / library_->heading_count() / library_->layer_count());
  s.east = static_cast<int>(point % nj) + east_min_;
  s.north = static_cast<int>(point / nj) + north_min_;
  return s;
}

Vec2 Lattice::position_ne(const LatticeState& s) const {
  const double sp = library_->spacing_m();
  return origin_ + Vec2(s.north * sp, s.east * sp);
}

Pose Lattice::pose(const LatticeState& s) const {
  const Vec2 p = position_ne(s);
  return Pose{Vec3(p.x(), p.y(), -library_->layer_altitude_m(s.layer)),
              library_->heading_rad(s.heading)};
}

std::optional<LatticeState> Lattice::state_at(const Pose& pose, double tol, double heading_tol,
                                              unsigned speed) const {
  const double sp = library_->spacing_m();
  const Vec2 d = pose.position_ned_m.head<2>() - origin_;
  if (!std::isfinite(d.x()) || !std::isfinite(d.y()) || !std::isfinite(pose.position_ned_m.z()))
    return std::nullopt;
  const double fi = std::round(d.x() / sp);
  const double fj = std::round(d.y() / sp);
  if (std::abs(d.x() - fi * sp) > tol || std::abs(d.y() - fj * sp) > tol)
    return std::nullopt;
  if (std::abs(fi) > 1e9 || std::abs(fj) > 1e9)
    return std::nullopt;
  const auto k = library_->heading_index(pose.heading_rad, heading_tol);
  const auto l = library_->layer_index(-pose.position_ned_m.z(), tol);
  if (!k || !l)
    return std::nullopt;
  LatticeState s{static_cast<int>(fi), static_cast<int>(fj), *k, *l, speed};
  if (!contains(s))
    return std::nullopt;
  return s;
}

std::pair<long, long> Lattice::cell_of(const LatticeState& s) const {
  return {origin_row_ - static_cast<long>(s.north) * cells_per_step_,
          origin_col_ + static_cast<long>(s.east) * cells_per_step_};
}

LatticeState Lattice::apply(const LatticeState& s, std::size_t move) const {
  if (move >= library_->moves().size())
    throw InputError("move index " + std::to_string(move) + " out of range");
  const LatticeMove& m = library_->moves()[move];
  if (m.start_heading != s.heading || m.start_layer != s.layer || m.start_speed != s.speed) {
    throw InputError("move " + std::to_string(move) + " starts at heading " +
                     std::to_string(m.start_heading) + " layer " + std::to_string(m.start_layer) +
                     " airspeed " + std::to_string(m.start_speed) + ", not at state " +
                     to_string(s));
  }
  return {s.north + m.d_north, s.east + m.d_east, m.end_heading, m.end_layer, m.end_speed};
}

void Lattice::append_primitives(const LatticeState& start, const std::vector<std::size_t>& moves,
                                std::vector<Primitive>& out) const {
  LatticeState s = start;
  for (std::size_t m : moves) {
    s = apply(s, m);
    const auto& ps = library_->moves()[m].primitives;
    out.insert(out.end(), ps.begin(), ps.end());
  }
}

Trajectory Lattice::trajectory(const LatticeState& start,
                               const std::vector<std::size_t>& moves) const {
  std::vector<Primitive> prims;
  append_primitives(start, moves, prims);
  return Trajectory(pose(start), std::move(prims));
}

}  // namespace riskplan
