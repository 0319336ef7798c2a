#include "riskplan/optimizer/lattice_heuristic.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <tuple>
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

// The Dijkstra's queue: a radix heap (keys never fall below the last one taken, as in
// Dijkstra). Keys are costs >= 0 compared as their IEEE bits, which order non-negative doubles
// like the numbers; entries go to bucket i by the highest bit in which they differ from the
// last key taken, so each moves down a few buckets at most. Stale entries (a vertex queued
// again at a lower cost) are skipped by the caller.
class RadixHeap {
 public:
  bool empty() const { return size_ == 0; }
  void push(double key, std::size_t vertex) {
    const std::uint64_t bits = std::bit_cast<std::uint64_t>(key + 0.0);  // -0 -> +0
    put({bits, vertex});
    ++size_;
  }
  std::pair<double, std::size_t> pop() {
    if (buckets_[0].empty()) {
      // The lowest non-empty bucket (bit i - 1 of `filled_` stands for bucket i >= 1).
      const std::size_t i = static_cast<std::size_t>(std::countr_zero(filled_)) + 1;
      std::uint64_t least = std::numeric_limits<std::uint64_t>::max();
      for (const Entry& e : buckets_[i])
        least = std::min(least, e.key);
      last_ = least;
      spill_.swap(buckets_[i]);
      filled_ &= ~(std::uint64_t{1} << (i - 1));
      for (const Entry& e : spill_)
        put(e);
      spill_.clear();
    }
    const Entry e = buckets_[0].back();
    buckets_[0].pop_back();
    --size_;
    return {std::bit_cast<double>(e.key), e.vertex};
  }

 private:
  struct Entry {
    std::uint64_t key;
    std::size_t vertex;
  };
  void put(const Entry& e) {
    const std::size_t b =
        e.key == last_ ? 0 : static_cast<std::size_t>(64 - std::countl_zero(e.key ^ last_));
    buckets_[b].push_back(e);
    if (b > 0)
      filled_ |= std::uint64_t{1} << (b - 1);
  }
  std::array<std::vector<Entry>, 65> buckets_;
  std::vector<Entry> spill_;
  std::uint64_t last_ = 0;
  std::uint64_t filled_ = 0;  // bit b - 1: bucket b >= 1 holds entries
  std::size_t size_ = 0;
};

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

  // Groups of moves by (end heading, start heading, displacement): the relaxation's edges from
  // (p, start heading) to (p + delta, end heading); ordered by end heading (deterministic), so
  // that the edges into one vertex are consecutive.
  heading_count_ = lib.heading_count();
  std::map<std::tuple<unsigned, unsigned, int, int>, std::vector<std::size_t>> by_key;
  for (std::size_t m = 0; m < moves.size(); ++m) {
    if (moves[m].d_north == 0 && moves[m].d_east == 0)
      continue;  // a hover turn: no ground covered, a bound of 0 between headings (below)
    by_key[{moves[m].end_heading, moves[m].start_heading, moves[m].d_north, moves[m].d_east}]
        .push_back(m);
  }
  group_begin_.assign(heading_count_ + 1, 0);
  for (auto& [key, ms] : by_key) {
    Group g;
    g.end_heading = std::get<0>(key);
    g.start_heading = std::get<1>(key);
    g.d_north = std::get<2>(key);
    g.d_east = std::get<3>(key);
    g.moves = std::move(ms);
    g.point_offset = static_cast<std::ptrdiff_t>(g.d_north) * nj + g.d_east;
    double t = kInf;
    for (std::size_t m : g.moves)
      t = std::min(t, moves[m].duration_s);
    min_duration_s_.push_back(t);
    ++group_begin_[g.end_heading + 1];
    groups_.push_back(std::move(g));
  }
  for (unsigned k = 0; k < heading_count_; ++k)
    group_begin_[k + 1] += group_begin_[k];
  // Hover turns (rotorcraft) change heading on the spot at a cost >= 0: the relaxation joins
  // the headings of a point they connect at cost 0.
  hover_.assign(static_cast<std::size_t>(heading_count_) * heading_count_, 0);
  for (const LatticeMove& m : moves) {
    if (m.d_north == 0 && m.d_east == 0 && m.start_heading != m.end_heading)
      hover_[static_cast<std::size_t>(m.end_heading) * heading_count_ + m.start_heading] = 1;
  }
  const std::size_t group_count = groups_.size();
  if (group_count > 0 && point_count_ > max_entries / group_count) {
    throw InputError("relaxed lattice heuristic: " + std::to_string(point_count_) +
                     " lattice points x " + std::to_string(group_count) +
                     " (heading, displacement, heading) move groups exceed the table limit of " +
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
        for (; e0 + 4 <= count; e0 += 4) {
          Vec4 a = start;
          for (const Term& t : terms) {
            const Vec4 w = {t.weight, t.weight, t.weight, t.weight};
            a += w * load4(t.source + shift + e0);
          }
          store4(dst + e0, a);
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
    // The edges into each target point q = p + delta (slot(q, gi) = base + q * width).
    const std::size_t width = group_begin_[g.end_heading + 1] - group_begin_[g.end_heading];
    float* base = bound_in_.data() + slot(0, gi);
    const long n0 = std::max<long>(lattice.north_min(), lattice.north_min() - g.d_north);
    const long n1 = std::min<long>(lattice.north_max(), lattice.north_max() - g.d_north);
    const long e0 = std::max<long>(lattice.east_min(), lattice.east_min() - g.d_east);
    const long e1 = std::min<long>(lattice.east_max(), lattice.east_max() - g.d_east);
    for (long n = n0; n <= n1; ++n) {
      const float* from = least.data() + (n - lattice.north_min()) * nj;
      float* to = base + static_cast<std::size_t>(n + g.d_north - lattice.north_min()) *
                             static_cast<std::size_t>(nj) * width;
      for (long e = e0; e <= e1; ++e) {
        to[static_cast<std::size_t>(e + g.d_east - lattice.east_min()) * width] =
            from[e - lattice.east_min()];
      }
    }
  }
}

std::size_t LatticeHeuristic::table_entries(const Lattice& lattice) {
  std::map<std::tuple<unsigned, unsigned, int, int>, bool> keys;
  for (const LatticeMove& m : lattice.library().moves()) {
    if (m.d_north != 0 || m.d_east != 0)
      keys[{m.end_heading, m.start_heading, m.d_north, m.d_east}] = true;
  }
  const std::size_t ni = static_cast<std::size_t>(lattice.north_max() - lattice.north_min() + 1);
  const std::size_t nj = static_cast<std::size_t>(lattice.east_max() - lattice.east_min() + 1);
  return ni * nj * keys.size();
}

std::size_t LatticeHeuristic::point_index(const LatticeState& s) const {
  if (!lattice_->contains(s))
    throw InputError("lattice state " + to_string(s) + " is outside the lattice");
  return static_cast<std::size_t>(s.north - lattice_->north_min()) * east_points_ +
         static_cast<std::size_t>(s.east - lattice_->east_min());
}

std::size_t LatticeHeuristic::vertex_index(const LatticeState& s) const {
  return point_index(s) * heading_count_ + s.heading;
}

double LatticeHeuristic::edge_bound(std::size_t point, unsigned start_heading, int d_north,
                                    int d_east, unsigned end_heading, double lambda_per_s) const {
  require_non_negative(lambda_per_s, "heuristic lambda_per_s");
  if (point >= point_count_)
    throw InputError("heuristic point " + std::to_string(point) + " out of range");
  if (end_heading < heading_count_) {
    for (std::size_t g = group_begin_[end_heading]; g < group_begin_[end_heading + 1]; ++g) {
      const Group& gr = groups_[g];
      if (gr.start_heading != start_heading || gr.d_north != d_north || gr.d_east != d_east)
        continue;
      const std::ptrdiff_t q = static_cast<std::ptrdiff_t>(point) + gr.point_offset;
      if (q < 0 || q >= static_cast<std::ptrdiff_t>(point_count_))
        return kInf;
      const float risk = bound_in_[slot(static_cast<std::size_t>(q), g)];
      if (risk == std::numeric_limits<float>::infinity())
        return kInf;
      return shrink_ * (static_cast<double>(risk) + lambda_per_s * min_duration_s_[g]);
    }
  }
  throw InputError("no lattice move flies from heading " + std::to_string(start_heading) +
                   " by (north " + std::to_string(d_north) + ", east " + std::to_string(d_east) +
                   ") to heading " + std::to_string(end_heading));
}

std::vector<double> LatticeHeuristic::cost_to_go(const std::vector<HeuristicSeed>& seeds,
                                                 double lambda_per_s,
                                                 std::optional<std::size_t> start,
                                                 double settle_factor) const {
  require_non_negative(lambda_per_s, "heuristic lambda_per_s");
  if (!(settle_factor >= 1.0))
    throw InputError("heuristic settle_factor must be >= 1, got " + format_exact(settle_factor));
  if (start && *start >= point_count_ * heading_count_)
    throw InputError("heuristic start vertex " + std::to_string(*start) + " out of range");
  const std::size_t group_count = groups_.size();
  const std::size_t vertex_count = point_count_ * heading_count_;
  // Per group: how far back the source vertex lies, and the shrunk time cost.
  struct Edge {
    std::ptrdiff_t back;  // vertex(q, end heading) - vertex(q - delta, start heading)
    double time_cost;
  };
  std::vector<Edge> edges(group_count);
  for (std::size_t g = 0; g < group_count; ++g) {
    edges[g].back = groups_[g].point_offset * static_cast<std::ptrdiff_t>(heading_count_) +
                    static_cast<std::ptrdiff_t>(groups_[g].end_heading) -
                    static_cast<std::ptrdiff_t>(groups_[g].start_heading);
    edges[g].time_cost = shrink_ * (lambda_per_s * min_duration_s_[g]);
  }
  std::vector<double> h(vertex_count, kInf);
  RadixHeap open;
  for (const HeuristicSeed& s : seeds) {
    if (s.vertex >= vertex_count)
      throw InputError("heuristic seed vertex " + std::to_string(s.vertex) + " out of range");
    if (!(s.cost >= 0.0))
      throw InputError("heuristic seed cost must be >= 0, got " + format_exact(s.cost));
    if (s.cost < h[s.vertex]) {
      h[s.vertex] = s.cost;
      open.push(s.cost, s.vertex);
    }
  }
  const bool hover = std::find(hover_.begin(), hover_.end(), 1) != hover_.end();
  double stop_at = kInf;  // settle vertices up to this cost, then stop
  while (!open.empty()) {
    const auto [d, v] = open.pop();
    if (d > h[v])
      continue;  // a stale entry
    if (d > stop_at) {
      // Every vertex not settled yet costs at least d (the Dijkstra's invariant): d bounds them
      // all, and a consistent one (see the header).
      for (double& x : h)
        x = std::min(x, d);
      break;
    }
    if (start && v == *start)
      stop_at = settle_factor * d;
    const std::size_t q = v / heading_count_;
    const unsigned k = static_cast<unsigned>(v % heading_count_);
    const std::size_t begin = group_begin_[k];
    const std::size_t width = group_begin_[k + 1] - begin;
    const float* in = bound_in_.data() + begin * point_count_ + q * width;
    const Edge* edge = edges.data() + begin;
    for (std::size_t j = 0; j < width; ++j) {
      const float risk = in[j];
      if (risk == std::numeric_limits<float>::infinity())
        continue;  // no such edge (its source may lie off the lattice)
      const double candidate = d + (shrink_ * static_cast<double>(risk) + edge[j].time_cost);
      const std::size_t u = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(v) - edge[j].back);
      if (candidate < h[u]) {
        h[u] = candidate;
        open.push(candidate, u);
      }
    }
    if (hover) {
      for (unsigned from = 0; from < heading_count_; ++from) {
        const std::size_t u = q * heading_count_ + from;
        if (hover_[static_cast<std::size_t>(k) * heading_count_ + from] && d < h[u]) {
          h[u] = d;
          open.push(d, u);
        }
      }
    }
  }
  return h;
}

}  // namespace riskplan
