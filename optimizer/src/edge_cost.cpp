#include "riskplan/optimizer/edge_cost.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"

namespace riskplan {
namespace {

constexpr double kSecondsPerHour = 3600.0;
// Track samples per cell side: the arc between two samples then bends by far less than a
// millimetre, so the cells of the samples and of diagonal steps cover the whole track.
constexpr double kSamplesPerCell = 20.0;
// Lost-mass fractions below this are the rounding of 1 - inside / total, not exposure off the
// probe map.
constexpr double kLostMassRounding = 1e-12;

std::string fmt(double v) {
  return format_exact(v);
}

// Where lattice points sit inside their cell: distance below the cell's north edge and east of
// its west edge [m], in [0, cell).
struct SubCell {
  double below_north_m = 0.0;
  double east_of_west_m = 0.0;
  double cell_m = 1.0;

  std::pair<int, int> offset(const Vec2& d_ne) const {
    return {static_cast<int>(std::floor((below_north_m - d_ne.x()) / cell_m)),
            static_cast<int>(std::floor((east_of_west_m + d_ne.y()) / cell_m))};
  }
};

SubCell sub_cell(const Lattice& lattice) {
  const GridGeometry& g = lattice.map();
  const auto [row, col] = lattice.cell_of(LatticeState{});
  SubCell s;
  s.cell_m = g.cell_m;
  const double top = g.north_m - static_cast<double>(row) * g.cell_m;
  const double west = g.west_m + static_cast<double>(col) * g.cell_m;
  const double inside = g.cell_m * (1.0 - 1e-12);
  s.below_north_m = std::clamp(top - lattice.origin_ne().x(), 0.0, inside);
  s.east_of_west_m = std::clamp(lattice.origin_ne().y() - west, 0.0, inside);
  return s;
}

// The move flown from (0, 0) at its start heading and layer altitude.
Trajectory move_trajectory(const PrimitiveLibrary& lib, std::size_t move) {
  const LatticeMove& m = lib.moves()[move];
  return Trajectory(
      Pose{Vec3(0.0, 0.0, -lib.layer_altitude_m(m.start_layer)), lib.heading_rad(m.start_heading)},
      m.primitives);
}

// Cells the ground track of `t` (starting at a lattice point) passes over, each with the
// lowest altitude there.
std::vector<TrackCell> track_cells_of(const Trajectory& t, const SubCell& sc) {
  const auto samples = t.sample_by_distance(sc.cell_m / kSamplesPerCell);
  // Lowest and highest altitude of the track in each cell it crosses.
  std::map<std::pair<int, int>, std::pair<double, double>> cells;
  auto put = [&](std::pair<int, int> c, double low, double high) {
    auto [it, fresh] = cells.emplace(c, std::pair{low, high});
    if (!fresh) {
      it->second.first = std::min(it->second.first, low);
      it->second.second = std::max(it->second.second, high);
    }
  };
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto a = sc.offset(samples[i].position_ne());
    if (i == 0) {
      put(a, samples[i].altitude_m(), samples[i].altitude_m());
      continue;
    }
    const auto b = sc.offset(samples[i - 1].position_ne());
    const double low = std::min(samples[i].altitude_m(), samples[i - 1].altitude_m());
    const double high = std::max(samples[i].altitude_m(), samples[i - 1].altitude_m());
    put(a, low, high);
    put(b, low, high);
    if (a.first != b.first && a.second != b.second) {
      put({a.first, b.second}, low, high);
      put({b.first, a.second}, low, high);
    }
  }
  std::vector<TrackCell> out;
  for (const auto& [c, band] : cells)
    out.push_back({c.first, c.second, band.first, band.second});
  return out;
}

std::vector<TrackCell> move_track_cells(const Lattice& lattice, const SubCell& sc,
                                        std::size_t move) {
  return track_cells_of(move_trajectory(lattice.library(), move), sc);
}

struct Box {
  int row_lo = 0, row_hi = 0, col_lo = 0, col_hi = 0;
  bool contains(int r, int c) const {
    return r >= row_lo && r <= row_hi && c >= col_lo && c <= col_hi;
  }
};

Box bounding_box(const std::vector<TrackCell>& cells) {
  Box b{cells.front().d_row, cells.front().d_row, cells.front().d_col, cells.front().d_col};
  for (const auto& c : cells) {
    b.row_lo = std::min(b.row_lo, c.d_row);
    b.row_hi = std::max(b.row_hi, c.d_row);
    b.col_lo = std::min(b.col_lo, c.d_col);
    b.col_hi = std::max(b.col_hi, c.d_col);
  }
  return b;
}

// Lower bound of risk per metre over all allowed edges: the smallest grid value times the
// smallest sum of weights per metre of ground track of any move (every weight of an allowed
// edge lies on the map: track cells by TrackConstraints, footprints by StencilCostModel).
double min_rate(const PrimitiveLibrary& library,
                const std::vector<std::vector<StencilCell>>& stencils, double min_value,
                double on_map_share = 1.0) {
  if (!(min_value > 0.0))
    return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t m = 0; m < library.moves().size(); ++m) {
    const double len = library.moves()[m].ground_length_m;
    if (!(len > 0.0))
      continue;
    double w = 0.0;
    for (const auto& c : stencils[m])
      w += c.weight;
    best = std::min(best, w / len);
  }
  return std::isfinite(best) ? best * min_value * on_map_share : 0.0;
}

// The smallest risk per metre of ground track of any move from any lattice point (edges the
// track constraints forbid included, so this is a lower bound over the allowed ones).
double scan_min_rate(const Lattice& lattice, const EdgeCostModel& model) {
  double best = std::numeric_limits<double>::infinity();
  const auto& moves = lattice.library().moves();
  for (std::size_t m = 0; m < moves.size(); ++m) {
    const double len = moves[m].ground_length_m;
    if (!(len > 0.0))
      continue;
    for (int n = lattice.north_min(); n <= lattice.north_max(); ++n) {
      for (int e = lattice.east_min(); e <= lattice.east_max(); ++e) {
        const auto r = model.risk(
            {n, e, moves[m].start_heading, moves[m].start_layer, moves[m].start_speed}, m);
        if (r)
          best = std::min(best, *r / len);
      }
    }
  }
  return std::isfinite(best) ? best : 0.0;
}

void require_same_map(const Lattice& lattice, const GridGeometry& g, const std::string& what) {
  if (!g.same_as(lattice.map())) {
    throw InputError(what + " (" + g.describe() + ") is not on the lattice's map (" +
                     lattice.map().describe() + ")");
  }
}

}  // namespace

std::optional<double> stencil_dot(const std::vector<StencilCell>& stencil, const Grid<double>& grid,
                                  long start_row, long start_col, bool negative_forbids) {
  const long rows = static_cast<long>(grid.rows());
  const long cols = static_cast<long>(grid.cols());
  const double* data = grid.values().data();
  double sum = 0.0;
  for (const StencilCell& c : stencil) {
    const long r = start_row + c.d_row;
    const long col = start_col + c.d_col;
    if (r < 0 || r >= rows || col < 0 || col >= cols)
      continue;
    const double v = data[r * cols + col];
    if (negative_forbids && v < 0.0)
      return std::nullopt;
    sum += c.weight * v;
  }
  return sum;
}

// ---------------------------------------------------------------------------------------------
// TrackConstraints

void AglLimits::validate() const {
  require_non_negative(min_agl_m, "min_agl_m");
  if (!(max_agl_m > min_agl_m)) {
    throw InputError("max_agl_m (" + format_exact(max_agl_m) + ") must exceed min_agl_m (" +
                     format_exact(min_agl_m) + ")");
  }
}

TrackConstraints::TrackConstraints(const Lattice& lattice, const Layers& layers,
                                   double terrain_clearance_m, const AglLimits& agl)
    : lattice_(&lattice), layers_(&layers), clearance_m_(terrain_clearance_m), agl_(agl) {
  layers.validate();
  require_same_map(lattice, layers.geometry(), "layers");
  require_non_negative(terrain_clearance_m, "terrain_clearance_m");
  agl.validate();
  const GridGeometry& g = layers.geometry();
  floor_m_.assign(g.size(), terrain_clearance_m);
  ceiling_m_.assign(g.size(), agl.max_agl_m);
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double terrain = layers.terrain_height_m ? layers.terrain_height_m->values()[i] : 0.0;
    const double obstacle = layers.obstacle_height_m ? layers.obstacle_height_m->values()[i] : 0.0;
    floor_m_[i] = std::max(terrain + obstacle + terrain_clearance_m, terrain + agl.min_agl_m);
    ceiling_m_[i] = terrain + agl.max_agl_m;
    if (layers.no_fly && layers.no_fly->values()[i] != 0.0)
      floor_m_[i] = std::numeric_limits<double>::infinity();
  }
  const SubCell sc = sub_cell(lattice);
  const auto& moves = lattice.library().moves();
  tracks_.reserve(moves.size());
  for (std::size_t m = 0; m < moves.size(); ++m)
    tracks_.push_back(move_track_cells(lattice, sc, m));
}

bool TrackConstraints::allowed(const LatticeState& state, std::size_t move) const {
  const auto [r0, c0] = lattice_->cell_of(state);
  const long rows = static_cast<long>(lattice_->map().rows);
  const long cols = static_cast<long>(lattice_->map().cols);
  for (const TrackCell& c : tracks_[move]) {
    const long r = r0 + c.d_row;
    const long col = c0 + c.d_col;
    if (r < 0 || r >= rows || col < 0 || col >= cols)
      return false;
    const auto i = static_cast<std::size_t>(r * cols + col);
    if (c.min_altitude_m < floor_m_[i] || c.max_altitude_m > ceiling_m_[i])
      return false;
  }
  return true;
}

std::optional<std::string> TrackConstraints::cell_blocked(long row, long col,
                                                          const TrackCell& track) const {
  const GridGeometry& g = lattice_->map();
  if (row < 0 || col < 0 || row >= static_cast<long>(g.rows) || col >= static_cast<long>(g.cols))
    return "leaves the map (" + g.describe() + ")";
  const CellIndex cell{static_cast<std::size_t>(row), static_cast<std::size_t>(col)};
  const std::size_t i = static_cast<std::size_t>(row) * g.cols + static_cast<std::size_t>(col);
  const double altitude_m = track.min_altitude_m;
  if (!(altitude_m < floor_m_[i]) && !(track.max_altitude_m > ceiling_m_[i]))
    return std::nullopt;
  const Vec2 p = g.cell_center(cell);
  const std::string where = " in cell (row " + std::to_string(row) + ", col " +
                            std::to_string(col) + ") at (north " + fmt(p.x()) + " m, east " +
                            fmt(p.y()) + " m)";
  if (layers_->no_fly && (*layers_->no_fly)[cell] != 0.0)
    return "no-fly zone" + where;
  const double terrain = layers_->terrain_height_m ? (*layers_->terrain_height_m)[cell] : 0.0;
  const double obstacle = layers_->obstacle_height_m ? (*layers_->obstacle_height_m)[cell] : 0.0;
  if (track.max_altitude_m > ceiling_m_[i]) {
    return "altitude " + fmt(track.max_altitude_m) + " m is " +
           fmt(track.max_altitude_m - terrain) + " m above terrain " + fmt(terrain) +
           " m, above altitude_limits.max_agl_m " + fmt(agl_.max_agl_m) + " m" + where;
  }
  if (altitude_m < terrain + agl_.min_agl_m && terrain + agl_.min_agl_m >= floor_m_[i]) {
    return "altitude " + fmt(altitude_m) + " m is " + fmt(altitude_m - terrain) +
           " m above terrain " + fmt(terrain) + " m, below altitude_limits.min_agl_m " +
           fmt(agl_.min_agl_m) + " m" + where;
  }
  return "altitude " + fmt(altitude_m) + " m is below terrain " + fmt(terrain) + " m + obstacle " +
         fmt(obstacle) + " m + clearance " + fmt(clearance_m_) + " m" + where;
}

std::optional<std::string> TrackConstraints::blocked_reason(const LatticeState& state,
                                                            std::size_t move) const {
  const auto [r0, c0] = lattice_->cell_of(state);
  for (const TrackCell& c : track_cells(move)) {
    if (auto why = cell_blocked(r0 + c.d_row, c0 + c.d_col, c))
      return why;
  }
  return std::nullopt;
}

std::optional<std::string> TrackConstraints::path_blocked(const LatticeState& from,
                                                          const Trajectory& relative) const {
  const auto [r0, c0] = lattice_->cell_of(from);
  for (const TrackCell& c : track_cells_of(relative, sub_cell(*lattice_))) {
    if (auto why = cell_blocked(r0 + c.d_row, c0 + c.d_col, c))
      return why;
  }
  return std::nullopt;
}

std::optional<std::string> TrackConstraints::point_blocked(const LatticeState& state) const {
  const auto [r0, c0] = lattice_->cell_of(state);
  const double altitude_m = lattice_->library().layer_altitude_m(state.layer);
  return cell_blocked(r0, c0, TrackCell{0, 0, altitude_m, altitude_m});
}

std::optional<std::string> TrackConstraints::point_blocked(const Vec2& point_ne,
                                                           double altitude_m) const {
  const auto cell = layers_->geometry().cell_of(point_ne);
  if (!cell)
    return "off the map (" + layers_->geometry().describe() + ")";
  return cell_blocked(static_cast<long>(cell->row), static_cast<long>(cell->col),
                      TrackCell{0, 0, altitude_m, altitude_m});
}

const std::vector<TrackCell>& TrackConstraints::track_cells(std::size_t move) const {
  if (move >= tracks_.size())
    throw InputError("move index " + std::to_string(move) + " out of range");
  return tracks_[move];
}

// ---------------------------------------------------------------------------------------------
// StencilCostModel

void StencilCostOptions::validate() const {
  require_positive(probe_margin_m, "stencil cost probe_margin_m");
  if (!(max_lost_mass_fraction >= 0.0 && max_lost_mass_fraction <= 1.0)) {
    throw InputError("planning max_lost_mass_fraction must be in [0, 1], got " +
                     fmt(max_lost_mass_fraction));
  }
}

namespace {

// The evaluator's per-cell risk of one move at density 1 on a flat probe map that puts the
// start at the lattice's sub-cell offset, as weights relative to the start cell.
std::vector<StencilCell> probe_trajectory(const Trajectory& traj, const SubCell& sc,
                                          const RiskEvaluator& evaluator, const ProbeScene& scene,
                                          double margin_m, const std::string& what) {
  const Box box = bounding_box(track_cells_of(traj, sc));
  for (int attempt = 0; attempt < 7; ++attempt, margin_m *= 2.0) {
    const int m = static_cast<int>(std::ceil(margin_m / sc.cell_m));
    GridGeometry g;
    g.cell_m = sc.cell_m;
    g.rows = static_cast<std::size_t>(box.row_hi - box.row_lo + 1 + 2 * m);
    g.cols = static_cast<std::size_t>(box.col_hi - box.col_lo + 1 + 2 * m);
    const int start_row = m - box.row_lo;
    const int start_col = m - box.col_lo;
    g.north_m = sc.below_north_m + start_row * sc.cell_m;
    g.west_m = -sc.east_of_west_m - start_col * sc.cell_m;
    Layers probe{Grid<double>(g, 1.0), std::nullopt, std::nullopt, std::nullopt, std::nullopt};
    if (scene.zero_sheltering)
      probe.sheltering = Grid<double>(g, 0.0);
    const RiskScene ps{
        probe,     *scene.vehicle, scene.wind, scene.failure_rates, scene.reference_alt_msl_m,
        scene.seed};
    RiskResult r;
    try {
      r = evaluator.evaluate(traj, ps);
    } catch (const Error& e) {
      throw InputError("stencil cost: evaluator '" + evaluator.name() + "' failed on " + what +
                       ": " + e.what());
    }
    // lost_mass is 1 - inside / total: rounding leaves ~1e-16 when nothing is lost.
    if (r.lost_mass > kLostMassRounding)
      continue;
    std::map<std::pair<int, int>, double> cells;
    for (const auto& p : r.primitives) {
      for (const auto& c : p.cells) {
        cells[{static_cast<int>(c.cell.row) - start_row,
               static_cast<int>(c.cell.col) - start_col}] += c.fatalities_per_mission;
      }
    }
    if (cells.empty() && r.fatalities_per_mission > 0.0) {
      throw InputError("stencil cost: evaluator '" + evaluator.name() +
                       "' reports no per-cell contributions (enable them, e.g. keep_cells)");
    }
    std::vector<StencilCell> out;
    for (const auto& [c, w] : cells) {
      if (w != 0.0)
        out.push_back({c.first, c.second, w});
    }
    return out;
  }
  throw InputError("stencil cost: the footprint of " + what + " does not fit a probe map with " +
                   fmt(margin_m) + " m margin");
}

}  // namespace

// The POF evaluator's flyaway reaches beyond any probe map (004 eqs 3-5: R_max of kilometres),
// so its rate is taken out and costed per second of flight instead
// (StencilCostModel::flyaway_risk_per_s).
FailureRates off_map_tolerance_rates(const RiskEvaluator& evaluator, const FailureRates& rates) {
  FailureRates out = rates;
  if (evaluator.name() == "pof")
    out.flyaway_per_h = 0.0;
  return out;
}

namespace {

// Sum of the stencil over the grid, and the share of its weight that falls off the grid.
std::pair<double, double> dot_and_off_share(const std::vector<StencilCell>& stencil,
                                            const Grid<double>& grid, long r0, long c0,
                                            double total) {
  const long rows = static_cast<long>(grid.rows());
  const long cols = static_cast<long>(grid.cols());
  const double* data = grid.values().data();
  double sum = 0.0;
  double off = 0.0;
  for (const StencilCell& c : stencil) {
    const long r = r0 + c.d_row;
    const long col = c0 + c.d_col;
    if (r < 0 || r >= rows || col < 0 || col >= cols) {
      off += c.weight;
      continue;
    }
    sum += c.weight * data[r * cols + col];
  }
  return {sum, total > 0.0 ? off / total : 0.0};
}

}  // namespace

StencilCostModel::StencilCostModel(const Lattice& lattice, const RiskEvaluator& evaluator,
                                   const RiskScene& scene, const StencilCostOptions& options)
    : lattice_(&lattice),
      name_("stencil:" + evaluator.name()),
      evaluator_(&evaluator),
      probe_scene_{
          &scene.vehicle,
          scene.wind,
          off_map_tolerance_rates(evaluator, scene.failure_rates),
          scene.reference_alt_msl_m,
          scene.seed,
          evaluator.sheltering_model() == ShelteringModel::linear && scene.layers.sheltering},
      options_(options) {
  options.validate();
  const ShelteringModel sheltering = evaluator.sheltering_model();
  if (sheltering == ShelteringModel::fatality_001) {
    throw InputError(
        "stencil cost: evaluator '" + evaluator.name() +
        "' applies sheltering fatality_001, which depends on the impact energy of each move, not a "
        "per-cell factor; plan with --sheltering none or linear");
  }
  scene.layers.validate();
  require_same_map(lattice, scene.layers.geometry(), "risk scene layers");
  density_ = scene.layers.population_ppm2;
  if (sheltering == ShelteringModel::linear && scene.layers.sheltering) {
    for (std::size_t i = 0; i < density_.size(); ++i)
      density_.values()[i] *= 1.0 - scene.layers.sheltering->values()[i] / 10.0;
  }
  const PrimitiveLibrary& lib = lattice.library();
  const auto& moves = lib.moves();
  stencils_.reserve(moves.size());
  for (std::size_t m = 0; m < moves.size(); ++m) {
    stencils_.push_back(probe(move_trajectory(lib, m), "move " + std::to_string(m)));
    double sum = 0.0;
    for (const auto& c : stencils_.back())
      sum += c.weight;
    unit_risk_.push_back(sum);
  }
  if (probe_scene_.failure_rates.flyaway_per_h != scene.failure_rates.flyaway_per_h) {
    // One level straight of up to 10 s per airspeed from the lattice origin on the real map:
    // the flyaway's impact spreads over kilometres, so where on the map the vehicle flies
    // changes its risk little; the lattice charges it per second. The straight flies towards
    // the map's centre, so it stays on the map from any origin (a start near the border, flown
    // north, would leave it): from p towards the centre c the segment reaches c and then at
    // least the half of the map's smaller side that a disc around c holds, |c - p| + s/2.
    FailureRates only = {};
    only.flyaway_per_h = scene.failure_rates.flyaway_per_h;
    const RiskScene fs{scene.layers, scene.vehicle, scene.wind, only, scene.reference_alt_msl_m,
                       scene.seed};
    const GridGeometry& map = scene.layers.geometry();
    const Vec2 centre(0.5 * (map.north_m + map.south_m()), 0.5 * (map.west_m + map.east_m()));
    const Vec2 to_centre = centre - lattice.origin_ne();
    const double heading = to_centre.norm() > 0.0 ? std::atan2(to_centre.y(), to_centre.x()) : 0.0;
    // 0.99: a margin for the rounding of the track's end point on the map's outer edge.
    const double room_m = 0.99 * (to_centre.norm() + 0.5 * std::min(map.north_m - map.south_m(),
                                                                    map.east_m() - map.west_m));
    for (unsigned v = 0; v < lib.speed_count(); ++v) {
      const double speed = lib.airspeeds_mps()[v];
      const double duration_s = std::min(10.0, room_m / std::max(speed, 1e-9));
      const Trajectory t(
          Pose{Vec3(lattice.origin_ne().x(), lattice.origin_ne().y(), -lib.layer_altitude_m(0)),
               heading},
          {Primitive{speed, 0.0, 0.0, duration_s}});
      flyaway_per_s_.push_back(evaluator.evaluate(t, fs).fatalities_per_mission / duration_s);
    }
  }
  const double dmin = *std::min_element(density_.values().begin(), density_.values().end());
  min_risk_per_m_ =
      min_rate(lattice.library(), stencils_, dmin, 1.0 - options.max_lost_mass_fraction);
  for (const auto& st : stencils_) {
    Box b{0, 0, 0, 0};
    for (const auto& c : st) {
      b.row_lo = std::min(b.row_lo, c.d_row);
      b.row_hi = std::max(b.row_hi, c.d_row);
      b.col_lo = std::min(b.col_lo, c.d_col);
      b.col_hi = std::max(b.col_hi, c.d_col);
    }
    reach_.push_back({b.row_lo, b.row_hi, b.col_lo, b.col_hi});
  }
  if (options.scan_min_risk)
    min_risk_per_m_ = std::max(min_risk_per_m_, scan_min_rate(lattice, *this));
}

std::vector<StencilCell> StencilCostModel::probe(const Trajectory& relative,
                                                 const std::string& what) const {
  return probe_trajectory(relative, sub_cell(*lattice_), *evaluator_, probe_scene_,
                          options_.probe_margin_m, what);
}

double StencilCostModel::flyaway_risk(unsigned speed, double duration_s) const {
  return flyaway_per_s_.empty() ? 0.0 : flyaway_per_s_[speed] * duration_s;
}

std::optional<double> StencilCostModel::risk(const LatticeState& state, std::size_t move) const {
  const auto [r0, c0] = lattice_->cell_of(state);
  const auto& b = reach_[move];
  const double fly = flyaway_risk(state.speed, lattice_->library().moves()[move].duration_s);
  if (r0 + b[0] >= 0 && c0 + b[2] >= 0 && r0 + b[1] < static_cast<long>(density_.rows()) &&
      c0 + b[3] < static_cast<long>(density_.cols()))
    return *stencil_dot(stencils_[move], density_, r0, c0, false) + fly;
  const auto [sum, off] = dot_and_off_share(stencils_[move], density_, r0, c0, unit_risk_[move]);
  // Only a footprint that fits the map somewhere is held to the tolerance (issue 11 part 3);
  // a wider one (a glide or parachute drift beyond a small map) is costed on the map part.
  const bool fits = b[1] - b[0] < static_cast<long>(density_.rows()) &&
                    b[3] - b[2] < static_cast<long>(density_.cols());
  if (fits && off > options_.max_lost_mass_fraction)
    return std::nullopt;
  return sum + fly;
}

std::optional<double> StencilCostModel::path_risk(const LatticeState& from,
                                                  const Trajectory& relative) const {
  const auto st = probe(relative, "a connector from " + to_string(from));
  double total = 0.0;
  for (const auto& c : st)
    total += c.weight;
  const auto [r0, c0] = lattice_->cell_of(from);
  const auto [sum, off] = dot_and_off_share(st, density_, r0, c0, total);
  if (off > options_.max_lost_mass_fraction)
    return std::nullopt;
  double fly = 0.0;
  for (const Primitive& p : relative.primitives())
    fly += flyaway_per_s_.empty()
               ? 0.0
               : flyaway_per_s_[lattice_->library().nearest_speed(p.airspeed_mps)] * p.duration_s;
  return sum + fly;
}

const std::vector<StencilCell>& StencilCostModel::stencil(std::size_t move) const {
  if (move >= stencils_.size())
    throw InputError("move index " + std::to_string(move) + " out of range");
  return stencils_[move];
}

std::optional<LinearStencilForm> StencilCostModel::linear_form() const {
  LinearStencilForm f;
  f.grid = &density_;
  f.negative_forbids = false;
  const auto& moves = lattice_->library().moves();
  for (std::size_t m = 0; m < moves.size(); ++m) {
    // As risk(): the flyaway per second at the move's airspeed; a footprint that fits the map
    // is held to the lost-mass tolerance, a wider one is costed on its part on the map.
    f.fixed_risk.push_back(flyaway_risk(moves[m].start_speed, moves[m].duration_s));
    const auto& b = reach_[m];
    const bool fits = b[1] - b[0] < static_cast<long>(density_.rows()) &&
                      b[3] - b[2] < static_cast<long>(density_.cols());
    f.max_off_map_share.push_back(fits ? options_.max_lost_mass_fraction : 1.0);
  }
  return f;
}

double StencilCostModel::unit_risk(std::size_t move) const {
  if (move >= unit_risk_.size())
    throw InputError("move index " + std::to_string(move) + " out of range");
  return unit_risk_[move];
}

// ---------------------------------------------------------------------------------------------
// MapCostModel

namespace {

// Hours the trajectory spends over each cell, relative to its start cell (midpoint rule).
std::vector<StencilCell> time_stencil(const Trajectory& t, const SubCell& sc) {
  std::map<std::pair<int, int>, double> cells;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const Primitive& p = t.primitives()[k];
    const double len = p.ground_length_m();
    const std::size_t n = std::max<std::size_t>(
        1, static_cast<std::size_t>(std::ceil(len * kSamplesPerCell / sc.cell_m)));
    const double dt = p.duration_s / static_cast<double>(n);
    for (std::size_t i = 0; i < n; ++i) {
      const State s = t.state_in_primitive(k, (static_cast<double>(i) + 0.5) * dt);
      cells[sc.offset(s.position_ne())] += dt / kSecondsPerHour;
    }
  }
  std::vector<StencilCell> st;
  for (const auto& [c, w] : cells)
    st.push_back({c.first, c.second, w});
  return st;
}

}  // namespace

MapCostModel::MapCostModel(const Lattice& lattice, const Grid<double>& risk_map_per_h,
                           bool scan_min_risk)
    : lattice_(&lattice), map_(risk_map_per_h) {
  require_same_map(lattice, risk_map_per_h.geometry(), "risk map");
  double vmin = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < map_.size(); ++i) {
    const double v = map_.values()[i];
    if (!std::isfinite(v)) {
      throw InputError("risk map cell (row " + std::to_string(i / map_.cols()) + ", col " +
                       std::to_string(i % map_.cols()) + ") is not finite: " + fmt(v));
    }
    if (v >= 0.0)
      vmin = std::min(vmin, v);
  }
  const SubCell sc = sub_cell(lattice);
  const PrimitiveLibrary& lib = lattice.library();
  for (std::size_t m = 0; m < lib.moves().size(); ++m)
    stencils_.push_back(time_stencil(move_trajectory(lib, m), sc));
  min_risk_per_m_ = std::isfinite(vmin) ? min_rate(lib, stencils_, vmin) : 0.0;
  if (scan_min_risk)
    min_risk_per_m_ = std::max(min_risk_per_m_, scan_min_rate(lattice, *this));
}

std::optional<double> MapCostModel::risk(const LatticeState& state, std::size_t move) const {
  const auto [r0, c0] = lattice_->cell_of(state);
  return stencil_dot(stencils_[move], map_, r0, c0, true);
}

std::optional<double> MapCostModel::path_risk(const LatticeState& from,
                                              const Trajectory& relative) const {
  const auto [r0, c0] = lattice_->cell_of(from);
  return stencil_dot(time_stencil(relative, sub_cell(*lattice_)), map_, r0, c0, true);
}

std::optional<LinearStencilForm> MapCostModel::linear_form() const {
  LinearStencilForm f;
  f.grid = &map_;
  f.negative_forbids = true;
  f.fixed_risk.assign(stencils_.size(), 0.0);
  f.max_off_map_share.assign(stencils_.size(), 1.0);  // risk() skips cells off the map
  return f;
}

const std::vector<StencilCell>& MapCostModel::stencil(std::size_t move) const {
  if (move >= stencils_.size())
    throw InputError("move index " + std::to_string(move) + " out of range");
  return stencils_[move];
}

}  // namespace riskplan
