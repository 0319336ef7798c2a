#include "riskplan/optimizer/lattice_heuristic.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <queue>
#include <utility>

#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"

namespace riskplan {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Shrinks every relaxed edge bound so that rounding never lifts a sum of them above the sum of
// the edge costs it bounds (see the file comment of the header).
constexpr double kRoundingShrink = 1.0 - 1e-9;

// The largest float not above v (v >= 0 or +infinity).
float float_below(double v) {
  float f = static_cast<float>(v);
  if (static_cast<double>(f) > v)
    f = std::nextafter(f, 0.0f);
  return f;
}

// Four floats in an SSE register (GCC/Clang vector extension), loaded and stored unaligned.
using Vec4 = float __attribute__((vector_size(16)));
Vec4 load4(const float* p) {
  Vec4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
void store4(float* p, Vec4 v) {
  std::memcpy(p, &v, sizeof v);
}

long floor_div(long a, long b) {
  long q = a / b;
  if ((a % b != 0) && ((a < 0) != (b < 0)))
    --q;
  return q;
}

}  // namespace

std::string_view to_string(LatticeHeuristicKind kind) {
  switch (kind) {
    case LatticeHeuristicKind::none:
      return "none";
    case LatticeHeuristicKind::distance:
      return "distance";
    case LatticeHeuristicKind::relaxed:
      return "relaxed";
  }
  return "unknown";
}

LatticeHeuristic::LatticeHeuristic(const Lattice& lattice, const TrackConstraints& constraints,
                                   const EdgeCostModel& cost, std::size_t max_entries)
    : lattice_(&lattice), cost_(&cost) {
  const auto form = cost.linear_form();
  if (!form || form->grid == nullptr || !form->grid->geometry().same_as(lattice.map())) {
    throw InputError("relaxed lattice heuristic: the edge cost model '" + cost.name() +
                     "' is not a stencil dot product on the lattice's map (no linear_form); use "
                     "the distance heuristic");
  }
  const PrimitiveLibrary& lib = lattice.library();
  const auto& moves = lib.moves();
  const long ni = lattice.north_max() - lattice.north_min() + 1;
  const long nj = lattice.east_max() - lattice.east_min() + 1;
  point_count_ = static_cast<std::size_t>(ni * nj);
  east_points_ = static_cast<std::size_t>(nj);

  // Groups of moves by displacement, in the order of the displacements (deterministic).
  std::map<std::pair<int, int>, std::vector<std::size_t>> by_delta;
  for (std::size_t m = 0; m < moves.size(); ++m) {
    if (moves[m].d_north == 0 && moves[m].d_east == 0)
      continue;  // a hover turn: a self-loop of cost >= 0 lowers no bound
    by_delta[{moves[m].d_north, moves[m].d_east}].push_back(m);
  }
  for (auto& [d, ms] : by_delta) {
    Group g;
    g.d_north = d.first;
    g.d_east = d.second;
    g.moves = std::move(ms);
    g.point_offset = static_cast<std::ptrdiff_t>(d.first) * nj + d.second;
    double t = kInf;
    for (std::size_t m : g.moves)
      t = std::min(t, moves[m].duration_s);
    min_duration_s_.push_back(t);
    groups_.push_back(std::move(g));
  }
  const std::size_t group_count = groups_.size();
  if (group_count > 0 && point_count_ > max_entries / group_count) {
    throw InputError("relaxed lattice heuristic: " + std::to_string(point_count_) +
                     " lattice points x " + std::to_string(group_count) +
                     " move displacements exceed the table limit of " +
                     std::to_string(max_entries) + " entries; use the distance heuristic");
  }

  // The grid in single precision, +infinity on marked cells (they forbid every edge whose
  // stencil touches them), padded with zeros (cells off the map add nothing) and split by
  // column phase modulo the lattice step k: phase[f] row r, column j holds the cell (r, f + j k),
  // so the cells of consecutive lattice points east of each other are consecutive floats.
  const Grid<double>& grid = *form->grid;
  const long rows = static_cast<long>(grid.rows());
  const long cols = static_cast<long>(grid.cols());
  const long k = lattice.cells_per_step();
  const auto [row0, col0] = lattice.cell_of(LatticeState{});
  int r_lo = 0, r_hi = 0, c_lo = 0, c_hi = 0;
  std::size_t most_cells = 0;
  auto reach = [&](int dr, int dc) {
    r_lo = std::min(r_lo, dr);
    r_hi = std::max(r_hi, dr);
    c_lo = std::min(c_lo, dc);
    c_hi = std::max(c_hi, dc);
  };
  for (std::size_t m = 0; m < moves.size(); ++m) {
    most_cells = std::max(most_cells, cost.stencil(m).size());
    for (const StencilCell& c : cost.stencil(m))
      reach(c.d_row, c.d_col);
    for (const TrackCell& t : constraints.track_cells(m))
      reach(t.d_row, t.d_col);
  }
  shrink_ = (1.0 - static_cast<double>(most_cells + 2) * std::ldexp(1.0, -22)) * (1.0 - 1e-9);
  // Rows and columns of cells the stencils and tracks of any lattice point reach.
  const long first_row = row0 - static_cast<long>(lattice.north_max()) * k + r_lo;
  const long last_row = row0 - static_cast<long>(lattice.north_min()) * k + r_hi;
  const long first_col = col0 + static_cast<long>(lattice.east_min()) * k + c_lo;
  const long last_col = col0 + static_cast<long>(lattice.east_max()) * k + c_hi;
  const long j_first = floor_div(first_col, k);
  const long j_count = floor_div(last_col, k) - j_first + 1;
  const long row_count = last_row - first_row + 1;
  std::vector<std::vector<float>> phase(static_cast<std::size_t>(k));
  // The same split of TrackConstraints::floor_m (-infinity off the map: the track box test
  // below keeps tracks on it), and the highest floor of each row, to skip rows that block
  // nothing.
  const std::vector<double>& floor = constraints.floor_m();
  std::vector<std::vector<double>> floor_phase(static_cast<std::size_t>(k));
  std::vector<double> row_top(static_cast<std::size_t>(row_count), -kInf);
  for (long f = 0; f < k; ++f) {
    auto& ph = phase[static_cast<std::size_t>(f)];
    auto& fl = floor_phase[static_cast<std::size_t>(f)];
    ph.assign(static_cast<std::size_t>(row_count * j_count), 0.0f);
    fl.assign(static_cast<std::size_t>(row_count * j_count), -kInf);
    for (long r = std::max(first_row, 0L); r <= std::min(last_row, rows - 1); ++r) {
      for (long j = 0; j < j_count; ++j) {
        const long c = f + (j_first + j) * k;
        if (c < 0 || c >= cols)
          continue;
        const std::size_t cell = static_cast<std::size_t>(r * cols + c);
        const std::size_t at = static_cast<std::size_t>((r - first_row) * j_count + j);
        const double v = grid.values()[cell];
        ph[at] = form->negative_forbids && v < 0.0 ? std::numeric_limits<float>::infinity()
                                                   : float_below(std::max(v, 0.0));
        fl[at] = floor[cell];
        double& top = row_top[static_cast<std::size_t>(r - first_row)];
        top = std::max(top, floor[cell]);
      }
    }
  }

  bound_in_.assign(point_count_ * group_count, std::numeric_limits<float>::infinity());
  std::vector<float> least(point_count_);  // min of R_m over the group's moves, per point
  std::vector<float> row_risk(static_cast<std::size_t>(nj));
  struct Term {
    float weight;
    const float* source;  // phase grid at the cell of north index 0 (minus n k rows per row)
  };
  struct Block {
    double altitude_m;
    long row;              // phase row of north index 0
    const double* source;  // floor phase grid at the cell of north index 0
  };
  std::vector<Term> terms;
  std::vector<Block> blocks;
  for (std::size_t gi = 0; gi < group_count; ++gi) {
    const Group& g = groups_[gi];
    std::fill(least.begin(), least.end(), std::numeric_limits<float>::infinity());
    for (std::size_t m : g.moves) {
      terms.clear();
      for (const StencilCell& c : cost.stencil(m)) {
        if (!(c.weight > 0.0))
          continue;  // a zero weight adds nothing (and must not meet an infinite cell)
        const long f = ((col0 + c.d_col) % k + k) % k;
        const long j0 = floor_div(col0 + c.d_col - f, k) + lattice.east_min() - j_first;
        const long r = row0 + c.d_row - first_row;
        terms.push_back(
            {float_below(c.weight), phase[static_cast<std::size_t>(f)].data() + r * j_count + j0});
      }
      blocks.clear();
      for (const TrackCell& t : constraints.track_cells(m)) {
        const long f = ((col0 + t.d_col) % k + k) % k;
        const long j0 = floor_div(col0 + t.d_col - f, k) + lattice.east_min() - j_first;
        const long r = row0 + t.d_row - first_row;
        blocks.push_back({t.min_altitude_m, r,
                          floor_phase[static_cast<std::size_t>(f)].data() + r * j_count + j0});
      }
      // Where the move is never allowed: its track leaves the map, or a stencil cell that alone
      // holds more than the allowed off-map share of its weight lies off the map. The points
      // whose box of those cells lies on the map form the rows n_lo..n_hi, columns e_lo..e_hi.
      long b_r_lo = 0, b_r_hi = 0, b_c_lo = 0, b_c_hi = 0;
      auto widen = [&](int dr, int dc) {
        b_r_lo = std::min<long>(b_r_lo, dr);
        b_r_hi = std::max<long>(b_r_hi, dr);
        b_c_lo = std::min<long>(b_c_lo, dc);
        b_c_hi = std::max<long>(b_c_hi, dc);
      };
      for (const TrackCell& t : constraints.track_cells(m))
        widen(t.d_row, t.d_col);
      const double share = form->max_off_map_share.at(m);
      if (share < 1.0) {
        double total = 0.0;
        for (const StencilCell& c : cost.stencil(m))
          total += c.weight;
        for (const StencilCell& c : cost.stencil(m)) {
          if (c.weight > share * total * (1.0 + 1e-9))
            widen(c.d_row, c.d_col);
        }
      }
      // row0 - n k + b_r_lo >= 0, row0 - n k + b_r_hi <= rows - 1; col0 + e k + b_c_lo >= 0,
      // col0 + e k + b_c_hi <= cols - 1.
      const long n_lo =
          std::max<long>(lattice.north_min(), -floor_div(rows - 1 - row0 - b_r_hi, k));
      const long n_hi = std::min<long>(lattice.north_max(), floor_div(row0 + b_r_lo, k));
      const long e_lo = std::max<long>(lattice.east_min(), -floor_div(col0 + b_c_lo, k));
      const long e_hi = std::min<long>(lattice.east_max(), floor_div(cols - 1 - col0 - b_c_hi, k));
      const float fixed = float_below(form->fixed_risk.at(m));
      const long count = e_hi - e_lo + 1;
      for (long n = n_lo; n <= n_hi && count > 0; ++n) {
        // R_m along the row (single precision: see the file comment), +infinity where a track
        // cell is below the floor (TrackConstraints::allowed), then the running minimum.
        float* dst = row_risk.data();
        const long shift = -(n * k) * j_count + (e_lo - lattice.east_min());
        // In blocks of 16 points whose sums stay in registers over all the stencil's cells
        // (GCC vector types: plain IEEE single-precision products and sums, as the scalar loop).
        long e0 = 0;
        const Vec4 start = {fixed, fixed, fixed, fixed};
        for (; e0 + 16 <= count; e0 += 16) {
          Vec4 a0 = start, a1 = start, a2 = start, a3 = start;
          for (const Term& t : terms) {
            const float* src = t.source + shift + e0;
            const Vec4 w = {t.weight, t.weight, t.weight, t.weight};
            a0 += w * load4(src);
            a1 += w * load4(src + 4);
            a2 += w * load4(src + 8);
            a3 += w * load4(src + 12);
          }
          store4(dst + e0, a0);
          store4(dst + e0 + 4, a1);
          store4(dst + e0 + 8, a2);
          store4(dst + e0 + 12, a3);
        }
        for (long e = e0; e < count; ++e)
          dst[e] = fixed;
        for (const Term& t : terms) {
          const float* src = t.source + shift;
          const float w = t.weight;
          for (long e = e0; e < count; ++e)
            dst[e] += w * src[e];
        }
        for (const Block& b : blocks) {
          if (!(b.altitude_m < row_top[static_cast<std::size_t>(b.row - n * k)]))
            continue;
          const double* fl = b.source + shift;
          for (long e = 0; e < count; ++e) {
            if (b.altitude_m < fl[e])
              dst[e] = std::numeric_limits<float>::infinity();
          }
        }
        float* low = least.data() + (n - lattice.north_min()) * nj + (e_lo - lattice.east_min());
        for (long e = 0; e < count; ++e)
          low[e] = dst[e] < low[e] ? dst[e] : low[e];
      }
    }
    // The edges into each target point q = p + delta.
    for (long n = lattice.north_min(); n <= lattice.north_max(); ++n) {
      const long tn = n + g.d_north;
      if (tn < lattice.north_min() || tn > lattice.north_max())
        continue;
      for (long e = lattice.east_min(); e <= lattice.east_max(); ++e) {
        const long te = e + g.d_east;
        if (te < lattice.east_min() || te > lattice.east_max())
          continue;
        const std::size_t p =
            static_cast<std::size_t>((n - lattice.north_min()) * nj + (e - lattice.east_min()));
        const std::size_t q =
            static_cast<std::size_t>((tn - lattice.north_min()) * nj + (te - lattice.east_min()));
        bound_in_[q * group_count + gi] = least[p];
      }
    }
  }
}

std::size_t LatticeHeuristic::table_entries(const Lattice& lattice) {
  std::map<std::pair<int, int>, bool> deltas;
  for (const LatticeMove& m : lattice.library().moves()) {
    if (m.d_north != 0 || m.d_east != 0)
      deltas[{m.d_north, m.d_east}] = true;
  }
  const std::size_t ni = static_cast<std::size_t>(lattice.north_max() - lattice.north_min() + 1);
  const std::size_t nj = static_cast<std::size_t>(lattice.east_max() - lattice.east_min() + 1);
  return ni * nj * deltas.size();
}

std::size_t LatticeHeuristic::point_index(const LatticeState& s) const {
  if (!lattice_->contains(s))
    throw InputError("lattice state " + to_string(s) + " is outside the lattice");
  return static_cast<std::size_t>(s.north - lattice_->north_min()) * east_points_ +
         static_cast<std::size_t>(s.east - lattice_->east_min());
}

double LatticeHeuristic::edge_bound(std::size_t point, int d_north, int d_east,
                                    double lambda_per_s) const {
  require_non_negative(lambda_per_s, "heuristic lambda_per_s");
  if (point >= point_count_)
    throw InputError("heuristic point " + std::to_string(point) + " out of range");
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    if (groups_[g].d_north != d_north || groups_[g].d_east != d_east)
      continue;
    const std::ptrdiff_t q = static_cast<std::ptrdiff_t>(point) + groups_[g].point_offset;
    if (q < 0 || q >= static_cast<std::ptrdiff_t>(point_count_))
      return kInf;
    const float risk = bound_in_[static_cast<std::size_t>(q) * groups_.size() + g];
    if (risk == std::numeric_limits<float>::infinity())
      return kInf;
    return shrink_ * (static_cast<double>(risk) + lambda_per_s * min_duration_s_[g]);
  }
  throw InputError("no lattice move has the displacement (north " + std::to_string(d_north) +
                   ", east " + std::to_string(d_east) + ")");
}

std::vector<double> LatticeHeuristic::cost_to_go(const std::vector<HeuristicSeed>& seeds,
                                                 double lambda_per_s) const {
  require_non_negative(lambda_per_s, "heuristic lambda_per_s");
  const std::size_t group_count = groups_.size();
  std::vector<double> time_cost(group_count);
  for (std::size_t g = 0; g < group_count; ++g)
    time_cost[g] = lambda_per_s * min_duration_s_[g];
  std::vector<double> h(point_count_, kInf);
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  for (const HeuristicSeed& s : seeds) {
    if (s.point >= point_count_)
      throw InputError("heuristic seed point " + std::to_string(s.point) + " out of range");
    if (!(s.cost >= 0.0))
      throw InputError("heuristic seed cost must be >= 0, got " + format_exact(s.cost));
    if (s.cost < h[s.point]) {
      h[s.point] = s.cost;
      open.push({s.cost, s.point});
    }
  }
  while (!open.empty()) {
    const auto [d, q] = open.top();
    open.pop();
    if (d > h[q])
      continue;
    const float* in = bound_in_.data() + q * group_count;
    for (std::size_t g = 0; g < group_count; ++g) {
      const float risk = in[g];
      if (risk == std::numeric_limits<float>::infinity())
        continue;
      const double candidate = d + shrink_ * (static_cast<double>(risk) + time_cost[g]);
      const std::size_t p =
          static_cast<std::size_t>(static_cast<std::ptrdiff_t>(q) - groups_[g].point_offset);
      if (candidate < h[p]) {
        h[p] = candidate;
        open.push({candidate, p});
      }
    }
  }
  return h;
}

}  // namespace riskplan
