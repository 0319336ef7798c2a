#include "riskplan/risk/harm/impact_kernel.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "riskplan/core/enum_names.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"
#include "riskplan/risk/descent/quadrature.hpp"

namespace riskplan {

constexpr EnumName<DescentEvent> kDescentEventNames[] = {
    {DescentEvent::ballistic, "ballistic"},      {DescentEvent::glide, "glide"},
    {DescentEvent::parachute, "parachute"},      {DescentEvent::flyaway, "flyaway"},
    {DescentEvent::glide, "uncontrolled_glide"},
};

std::string_view to_string(DescentEvent event) {
  return enum_name(event, kDescentEventNames);
}

DescentEvent parse_descent_event(std::string_view text) {
  return parse_enum(text, kDescentEventNames, "descent event");
}

double failure_rate_per_h(const FailureRates& rates, DescentEvent event) {
  switch (event) {
    case DescentEvent::ballistic:
      return rates.ballistic_per_h;
    case DescentEvent::glide:
      return rates.glide_per_h;
    case DescentEvent::parachute:
      return rates.parachute_per_h;
    case DescentEvent::flyaway:
      return rates.flyaway_per_h;
  }
  return 0.0;
}

FailureRates only_event(const FailureRates& rates, DescentEvent event) {
  FailureRates one;
  const double rate = failure_rate_per_h(rates, event);
  switch (event) {
    case DescentEvent::ballistic:
      one.ballistic_per_h = rate;
      break;
    case DescentEvent::glide:
      one.glide_per_h = rate;
      break;
    case DescentEvent::parachute:
      one.parachute_per_h = rate;
      break;
    case DescentEvent::flyaway:
      one.flyaway_per_h = rate;
      break;
  }
  return one;
}

double table4_kernel_cell_m(DescentEvent event) {
  switch (event) {
    case DescentEvent::ballistic:
      return 5.0;
    case DescentEvent::glide:
      return 50.0;
    case DescentEvent::parachute:
      return 20.0;
    case DescentEvent::flyaway:
      return 1000.0;
  }
  return 5.0;
}

double table4_population_cell_m(DescentEvent event) {
  switch (event) {
    case DescentEvent::ballistic:
      return 25.0;
    case DescentEvent::glide:
      return 250.0;
    case DescentEvent::parachute:
      return 100.0;
    case DescentEvent::flyaway:
      return 1000.0;
  }
  return 25.0;
}

KernelOptions KernelOptions::for_event(DescentEvent event) {
  KernelOptions o;
  o.cell_m = table4_kernel_cell_m(event);
  return o;
}

void KernelOptions::validate() const {
  require_positive(cell_m, "kernel cell_m");
  require_non_negative(half_extent_m, "kernel half_extent_m");
  if (max_cells < 1)
    throw InputError("kernel max_cells must be >= 1");
  if (nodes_per_dimension < 1)
    throw InputError("kernel nodes_per_dimension must be >= 1");
  if (max_descent_evaluations < 1)
    throw InputError("kernel max_descent_evaluations must be >= 1");
  require_positive(node_spacing_cells, "kernel node_spacing_cells");
  if (max_nodes_per_axis < 1)
    throw InputError("kernel max_nodes_per_axis must be >= 1");
  if (flyaway_subsamples < 1)
    throw InputError("kernel flyaway_subsamples must be >= 1");
}

// ---------------------------------------------------------------------------------------------
// ImpactKernel

namespace {

void require_grid(const Grid<double>& grid, const GridGeometry& geometry, const char* what,
                  bool non_negative) {
  if (!grid.geometry().same_as(geometry)) {
    throw InputError(std::string("impact kernel ") + what + " grid " + grid.geometry().describe() +
                     " does not match the probability grid " + geometry.describe());
  }
  for (double v : grid.values()) {
    if (!std::isfinite(v) || (non_negative && v < 0.0)) {
      throw InputError(std::string("impact kernel ") + what + " has the invalid value " +
                       format_exact(v));
    }
  }
}

}  // namespace

ImpactKernel::ImpactKernel(Grid<double> probability, Grid<double> mean_energy_j,
                           Grid<double> mean_angle_rad, Grid<double> mean_horizontal_speed_mps,
                           Grid<double> mean_vertical_speed_mps, double lost_mass,
                           double rejected_fraction)
    : probability_(std::move(probability)),
      energy_(std::move(mean_energy_j)),
      angle_(std::move(mean_angle_rad)),
      horizontal_(std::move(mean_horizontal_speed_mps)),
      vertical_(std::move(mean_vertical_speed_mps)),
      lost_mass_(lost_mass),
      rejected_fraction_(rejected_fraction) {
  const GridGeometry& g = probability_.geometry();
  require_grid(probability_, g, "probability", true);
  require_grid(energy_, g, "energy", true);
  require_grid(angle_, g, "angle", false);
  require_grid(horizontal_, g, "horizontal speed", true);
  require_grid(vertical_, g, "vertical speed", false);
  if (!(lost_mass_ >= 0.0 && lost_mass_ <= 1.0)) {
    throw InputError("impact kernel lost mass must be in [0, 1], got " + format_exact(lost_mass_));
  }
  if (!(rejected_fraction_ >= 0.0 && rejected_fraction_ <= 1.0)) {
    throw InputError("impact kernel rejected fraction must be in [0, 1], got " +
                     format_exact(rejected_fraction_));
  }
}

double ImpactKernel::mass() const {
  double total = 0.0;
  for (double p : probability_.values())
    total += p;
  return total;
}

Vec2 ImpactKernel::mean_position_ne() const {
  Vec2 sum = Vec2::Zero();
  double total = 0.0;
  for (std::size_t r = 0; r < probability_.rows(); ++r) {
    for (std::size_t c = 0; c < probability_.cols(); ++c) {
      const double p = probability_(r, c);
      sum += p * geometry().cell_center({r, c});
      total += p;
    }
  }
  return total > 0.0 ? Vec2(sum / total) : Vec2::Zero();
}

Eigen::Matrix2d ImpactKernel::covariance_ne() const {
  const Vec2 mean = mean_position_ne();
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  double total = 0.0;
  for (std::size_t r = 0; r < probability_.rows(); ++r) {
    for (std::size_t c = 0; c < probability_.cols(); ++c) {
      const double p = probability_(r, c);
      const Vec2 d = geometry().cell_center({r, c}) - mean;
      cov += p * d * d.transpose();
      total += p;
    }
  }
  return total > 0.0 ? Eigen::Matrix2d(cov / total) : cov;
}

double ImpactKernel::expected_energy_j() const {
  double sum = 0.0, total = 0.0;
  for (std::size_t i = 0; i < probability_.size(); ++i) {
    sum += probability_.values()[i] * energy_.values()[i];
    total += probability_.values()[i];
  }
  return total > 0.0 ? sum / total : 0.0;
}

GridGeometry ImpactKernel::placed_at(const Vec2& event_ne) const {
  GridGeometry g = geometry();
  g.north_m += event_ne.x();
  g.west_m += event_ne.y();
  return g;
}

// ---------------------------------------------------------------------------------------------
// Accumulation on the kernel lattice: cell (x, y) is centred at (north, east) = (y, x) * cell.

namespace {

constexpr std::size_t kFields = 5;  // p, p E, p v_north, p v_east, p v_down
using Fields = std::array<double, kFields>;

struct Box {
  long x0 = std::numeric_limits<long>::max(), x1 = std::numeric_limits<long>::min();
  long y0 = std::numeric_limits<long>::max(), y1 = std::numeric_limits<long>::min();
  bool empty() const { return x1 < x0 || y1 < y0; }
  void add(long x, long y) {
    x0 = std::min(x0, x), x1 = std::max(x1, x);
    y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  void merge(const Box& b) {
    if (b.empty())
      return;
    add(b.x0, b.y0);
    add(b.x1, b.y1);
  }
  std::size_t width() const { return empty() ? 0 : static_cast<std::size_t>(x1 - x0 + 1); }
  std::size_t height() const { return empty() ? 0 : static_cast<std::size_t>(y1 - y0 + 1); }
  double cells() const { return static_cast<double>(width()) * static_cast<double>(height()); }
  bool contains(long x, long y) const { return x >= x0 && x <= x1 && y >= y0 && y <= y1; }
};

/// The cells of a box with F fields each, row 0 = northernmost (y1).
template <std::size_t F>
struct Patch {
  Box box;
  std::vector<std::array<double, F>> cells;
  explicit Patch(const Box& b) : box(b), cells(b.empty() ? 0 : b.width() * b.height()) {}
  std::array<double, F>& at(long x, long y) {
    return cells[static_cast<std::size_t>(box.y1 - y) * box.width() +
                 static_cast<std::size_t>(x - box.x0)];
  }
};

/// Bilinear weights of a point (north, east) [m] on the lattice: the four surrounding centres.
struct Bilinear {
  long x, y;      // south-west centre
  double fx, fy;  // fractions towards east / north
};

Bilinear bilinear(const Vec2& p_ne, double cell) {
  const double fx = p_ne.y() / cell, fy = p_ne.x() / cell;
  const double x = std::floor(fx), y = std::floor(fy);
  return {static_cast<long>(x), static_cast<long>(y), fx - x, fy - y};
}

void add_bilinear_box(Box& box, const Vec2& p_ne, double cell) {
  const Bilinear b = bilinear(p_ne, cell);
  box.add(b.x, b.y);
  box.add(b.x + 1, b.y + 1);
}

template <std::size_t F>
void deposit(Patch<F>& patch, const Vec2& p_ne, double cell, const std::array<double, F>& v) {
  const Bilinear b = bilinear(p_ne, cell);
  const double w[4] = {(1 - b.fx) * (1 - b.fy), b.fx * (1 - b.fy), (1 - b.fx) * b.fy, b.fx * b.fy};
  const long dx[4] = {0, 1, 0, 1}, dy[4] = {0, 0, 1, 1};
  for (int k = 0; k < 4; ++k) {
    if (w[k] == 0.0)
      continue;
    auto& cellv = patch.at(b.x + dx[k], b.y + dy[k]);
    for (std::size_t f = 0; f < F; ++f)
      cellv[f] += w[k] * v[f];
  }
}

Box extent_box(double half_extent_m, double cell) {
  const long n = std::max(0L, static_cast<long>(std::ceil(half_extent_m / cell - 0.5)));
  Box b;
  b.add(-n, -n);
  b.add(n, n);
  return b;
}

void check_size(const Box& box, const KernelOptions& options) {
  if (box.cells() > static_cast<double>(options.max_cells)) {
    throw InputError("impact kernel of " + std::to_string(box.width()) + " x " +
                     std::to_string(box.height()) + " cells of " + format_exact(options.cell_m) +
                     " m exceeds max_cells " + std::to_string(options.max_cells) +
                     "; use a larger cell or an explicit half_extent_m");
  }
}

GridGeometry geometry_of(const Box& box, double cell) {
  GridGeometry g;
  g.cell_m = cell;
  g.north_m = (static_cast<double>(box.y1) + 0.5) * cell;
  g.west_m = (static_cast<double>(box.x0) - 0.5) * cell;
  g.rows = box.height();
  g.cols = box.width();
  return g;
}

/// Turns accumulated sums into a kernel: means per cell from the probability-weighted sums.
ImpactKernel finish(Patch<kFields>& acc, double cell, double lost, double rejected) {
  const GridGeometry g = geometry_of(acc.box, cell);
  Grid<double> p(g), e(g), angle(g), horizontal(g), vertical(g);
  for (std::size_t i = 0; i < acc.cells.size(); ++i) {
    const Fields& f = acc.cells[i];
    if (!(f[0] > 0.0))
      continue;
    p.values()[i] = f[0];
    e.values()[i] = std::max(0.0, f[1] / f[0]);
    const double h = std::hypot(f[2], f[3]) / f[0];
    const double v = f[4] / f[0];
    horizontal.values()[i] = h;
    vertical.values()[i] = v;
    angle.values()[i] = std::atan2(v, h);
  }
  return ImpactKernel(std::move(p), std::move(e), std::move(angle), std::move(horizontal),
                      std::move(vertical), std::clamp(lost, 0.0, 1.0), rejected);
}

}  // namespace

ImpactKernel kernel_from_samples(const ImpactSampleSet& set, const KernelOptions& options) {
  options.validate();
  if (set.samples.empty()) {
    throw InputError("impact kernel from samples needs at least one accepted sample (" +
                     std::to_string(set.rejected) + " of " + std::to_string(set.drawn) +
                     " were rejected)");
  }
  const double cell = options.cell_m;
  Box box;
  if (options.half_extent_m > 0.0) {
    box = extent_box(options.half_extent_m, cell);
  } else {
    for (const ImpactSample& s : set.samples) {
      box.add(std::lround(s.position_ne.y() / cell), std::lround(s.position_ne.x() / cell));
    }
    box.add(box.x0 - 1, box.y0 - 1);  // one cell of margin against rounding at cell edges
    box.add(box.x1 + 1, box.y1 + 1);
  }
  check_size(box, options);
  Patch<kFields> acc(box);
  const GridGeometry g = geometry_of(box, cell);
  const double w = 1.0 / static_cast<double>(set.samples.size());
  double lost = 0.0;
  for (const ImpactSample& s : set.samples) {
    const auto c = g.cell_of(s.position_ne);
    if (!c) {
      lost += w;
      continue;
    }
    Fields& f = acc.cells[c->row * g.cols + c->col];
    f[0] += w;
    f[1] += w * s.energy_j;
    f[2] += w * s.velocity_ned.x();
    f[3] += w * s.velocity_ned.y();
    f[4] += w * s.velocity_ned.z();
  }
  const double rejected =
      set.drawn > 0 ? static_cast<double>(set.rejected) / static_cast<double>(set.drawn) : 0.0;
  return finish(acc, cell, lost, rejected);
}

// ---------------------------------------------------------------------------------------------
// build_kernel: quadrature over the descent inputs, then 004 eq 6 for the wind.

namespace {

/// A no-wind impact of one quadrature node: position, drop time, air-frame velocity, weight.
struct Atom {
  Vec2 offset_ne;
  double time_s;
  double weight;
  double energy_j;  // air frame
  Vec3 velocity_ned;
};

struct DescentAtoms {
  std::vector<Atom> atoms;
  double rejected = 0.0;
};

/// The model's uncertain inputs: which DescentInput field, which distribution, and the lower
/// end of its physical domain (is_physical).
struct Dimension {
  double DescentInput::*field;
  const Distribution* distribution;
  double lower;
};

std::vector<Dimension> uncertain_dimensions(const DescentModel& model,
                                            const DescentUncertainty& u) {
  const std::uint32_t used = model.uses();
  const double free = -std::numeric_limits<double>::infinity();
  const std::array<std::pair<std::uint32_t, Dimension>, 6> all{{
      {kUsesAltitude, {&DescentInput::altitude_m, &u.altitude_m, 0.0}},
      {kUsesAirspeed, {&DescentInput::airspeed_mps, &u.airspeed_mps, 0.0}},
      {kUsesVerticalSpeed, {&DescentInput::vertical_speed_mps, &u.vertical_speed_mps, free}},
      {kUsesDragCoef, {&DescentInput::drag_coef, &u.drag_coef, 0.0}},
      {kUsesGlideRatio, {&DescentInput::glide_ratio, &u.glide_ratio, 0.0}},
      {kUsesParachuteDragCoef, {&DescentInput::parachute_drag_coef, &u.parachute_drag_coef, 0.0}},
  }};
  std::vector<Dimension> dims;
  for (const auto& [flag, dim] : all) {
    if ((used & flag) && dim.distribution->stddev() > 0.0)
      dims.push_back(dim);
  }
  return dims;
}

/// Nodes per uncertain input so that the tensor product stays within the evaluation budget.
std::size_t nodes_per_input(std::size_t dims, const KernelOptions& o) {
  std::size_t n = o.nodes_per_dimension;
  while (n > 1 && std::pow(static_cast<double>(n), static_cast<double>(dims)) >
                      static_cast<double>(o.max_descent_evaluations)) {
    --n;
  }
  return n;
}

DescentAtoms descent_atoms(const DescentModel& model, const DescentUncertainty& u,
                           const KernelOptions& o) {
  const auto dims = uncertain_dimensions(model, u);
  const std::size_t n = nodes_per_input(dims.size(), o);
  // Each input conditioned on its physical range, as Monte Carlo rejection does.
  std::vector<std::vector<WeightedValue>> nodes;
  double kept_by_nodes = 1.0;
  for (const auto& d : dims) {
    ConditionedNodes c = quadrature_nodes_above(*d.distribution, n, d.lower);
    kept_by_nodes *= 1.0 - c.rejected;
    nodes.push_back(std::move(c.nodes));
  }
  // Evaluate the model over the tensor product (an odometer over the node indices).
  struct Evaluated {
    DescentResult result;
    double weight;
  };
  std::vector<Evaluated> evaluated;
  double unphysical = 0.0, accepted = 0.0;
  std::vector<std::size_t> index(dims.size(), 0);
  const DescentInput base = u.mean_input();
  const bool any_empty =
      std::any_of(nodes.begin(), nodes.end(), [](const auto& v) { return v.empty(); });
  while (!any_empty) {
    DescentInput in = base;
    double w = 1.0;
    for (std::size_t d = 0; d < dims.size(); ++d) {
      in.*(dims[d].field) = nodes[d][index[d]].value;
      w *= nodes[d][index[d]].weight;
    }
    if (is_physical(model, in)) {
      evaluated.push_back({model.descend(in), w});
      accepted += w;
    } else {
      unphysical += w;
    }
    std::size_t d = 0;
    while (d < dims.size() && ++index[d] == nodes[d].size())
      index[d++] = 0;
    if (d == dims.size())
      break;
  }
  if (evaluated.empty()) {
    throw InputError("impact kernel: the " + std::string(model.name()) +
                     " inputs have no physical values (e.g. a drag coefficient or speed that is "
                     "always negative)");
  }
  // Headings only turn the no-wind impact, so they multiply the atoms without new evaluations.
  double reach = 0.0;
  for (const auto& e : evaluated)
    reach = std::max(reach, std::hypot(e.result.distance_m, e.result.cross_m));
  std::vector<WeightedValue> headings{{u.heading_rad.mean(), 1.0}};
  if (u.heading_rad.stddev() > 0.0 && reach > 0.0) {
    const double span = std::min(2.0 * kPi, quadrature_span(u.heading_rad, o.nodes_per_dimension));
    const double needed = std::ceil(span * reach / (o.node_spacing_cells * o.cell_m)) + 1.0;
    const std::size_t count = std::clamp<std::size_t>(
        static_cast<std::size_t>(std::min(needed, 1e9)), o.nodes_per_dimension,
        std::max(o.max_nodes_per_axis, o.nodes_per_dimension));
    headings = quadrature_nodes(u.heading_rad, count);
  }
  DescentAtoms out;
  out.rejected = 1.0 - kept_by_nodes * accepted / (accepted + unphysical);
  out.atoms.reserve(evaluated.size() * headings.size());
  // track_offset_ne's rotation with each heading's cosine and sine computed once, not once per
  // (evaluation, heading) pair: the same arithmetic, so the same atoms.
  std::vector<std::pair<double, double>> turn;
  for (const auto& h : headings)
    turn.emplace_back(std::cos(h.value), std::sin(h.value));
  for (const auto& e : evaluated) {
    const DescentResult& r = e.result;
    for (std::size_t i = 0; i < headings.size(); ++i) {
      const auto [c, s] = turn[i];
      const Vec2 v_h(r.impact_vx_mps * c - 0.0 * s, r.impact_vx_mps * s + 0.0 * c);
      out.atoms.push_back({Vec2(r.distance_m * c - r.cross_m * s, r.distance_m * s + r.cross_m * c),
                           r.time_s, e.weight / accepted * headings[i].weight, r.impact_energy_j,
                           Vec3(v_h.x(), v_h.y(), r.impact_vy_mps)});
    }
  }
  return out;
}

/// Probability that a speed distribution draws a negative value (those winds are rejected).
double negative_probability(const Distribution& d) {
  switch (d.kind) {
    case Distribution::Kind::fixed:
      return d.a < 0.0 ? 1.0 : 0.0;
    case Distribution::Kind::normal:
      return d.b > 0.0 ? normal_cdf(-d.a / d.b) : (d.a < 0.0 ? 1.0 : 0.0);
    case Distribution::Kind::uniform:
      if (d.b <= d.a)
        return d.a < 0.0 ? 1.0 : 0.0;
      return std::clamp(-d.a / (d.b - d.a), 0.0, 1.0);
  }
  return 0.0;
}

/// Wind displacement PDF for one drop time (M_k of 004 eq 6), on the kernel lattice: fields q,
/// q w_north, q w_east, q |w|^2.
Patch<4> wind_patch(const WindModel& wind, double t, const KernelOptions& o) {
  std::size_t n_speed = 1, n_dir = 1;
  const double spacing = o.node_spacing_cells * o.cell_m;
  const auto count = [&](double extent) {
    const double needed = std::ceil(extent / spacing) + 1.0;
    return std::clamp<std::size_t>(static_cast<std::size_t>(std::min(needed, 1e9)),
                                   o.nodes_per_dimension,
                                   std::max(o.max_nodes_per_axis, o.nodes_per_dimension));
  };
  const double v_hi = wind.max_speed(o.nodes_per_dimension);
  if (wind.speed().stddev() > 0.0)
    n_speed = count(wind.speed_span(o.nodes_per_dimension) * t);
  if (wind.histogram() || wind.from_direction().stddev() > 0.0) {
    n_dir = count(wind.direction_span(o.nodes_per_dimension) * v_hi * t);
  }
  const WindNodes nodes = wind.nodes(n_speed, n_dir);
  Box box;
  for (const auto& node : nodes.nodes) {
    add_bilinear_box(box, wind_drift_ne(node.velocity_ne, t), o.cell_m);
  }
  check_size(box, o);  // the kernel holds this box, so it must fit too
  Patch<4> patch(box);
  for (const auto& node : nodes.nodes) {
    const Vec2& w = node.velocity_ne;
    deposit<4>(
        patch, wind_drift_ne(w, t), o.cell_m,
        {node.weight, node.weight * w.x(), node.weight * w.y(), node.weight * w.squaredNorm()});
  }
  return patch;
}

/// M_k of calm air: all mass at zero displacement.
Patch<4> calm_patch() {
  Box origin;
  origin.add(0, 0);
  Patch<4> p(origin);
  p.at(0, 0) = {1.0, 0.0, 0.0, 0.0};
  return p;
}

}  // namespace

ImpactKernel build_kernel(const DescentModel& model, const DescentUncertainty& uncertainty,
                          const WindModel& wind, const KernelOptions& o) {
  o.validate();
  uncertainty.validate();
  const DescentAtoms atoms = descent_atoms(model, uncertainty, o);
  const double cell = o.cell_m;
  // Drop-time bins t_k: each atom's weight is split linearly between its two neighbouring bins.
  double t_min = std::numeric_limits<double>::infinity(), t_max = 0.0;
  for (const Atom& a : atoms.atoms)
    t_min = std::min(t_min, a.time_s), t_max = std::max(t_max, a.time_s);
  std::size_t bins = 1;
  const double v_hi = wind.is_calm() ? 0.0 : wind.max_speed(o.nodes_per_dimension);
  if (t_max > t_min && v_hi > 0.0) {
    const double needed = std::ceil((t_max - t_min) * v_hi / (o.node_spacing_cells * cell)) + 1.0;
    bins = std::clamp<std::size_t>(static_cast<std::size_t>(std::min(needed, 1e9)), 2,
                                   std::max<std::size_t>(2, o.max_nodes_per_axis));
  }
  const double dt = bins > 1 ? (t_max - t_min) / static_cast<double>(bins - 1) : 0.0;
  const auto split = [&](double t, std::size_t& k, double& upper) {
    if (bins == 1) {
      k = 0, upper = 0.0;
      return;
    }
    const double f = (t - t_min) / dt;
    k = std::min(static_cast<std::size_t>(std::max(f, 0.0)), bins - 2);
    upper = std::clamp(f - static_cast<double>(k), 0.0, 1.0);
  };
  // No-wind atoms per bin (fields p, p E, p v) and the wind PDF per bin.
  std::vector<Box> atom_boxes(bins);
  for (const Atom& a : atoms.atoms) {
    std::size_t k;
    double upper;
    split(a.time_s, k, upper);
    add_bilinear_box(atom_boxes[k], a.offset_ne, cell);
    if (bins > 1)
      add_bilinear_box(atom_boxes[k + 1], a.offset_ne, cell);
  }
  std::vector<Patch<kFields>> atom_patches;
  for (const Box& b : atom_boxes) {
    check_size(b, o);
    atom_patches.emplace_back(b);
  }
  for (const Atom& a : atoms.atoms) {
    std::size_t k;
    double upper;
    split(a.time_s, k, upper);
    for (int side = 0; side < (bins > 1 ? 2 : 1); ++side) {
      const double w = a.weight * (side == 0 ? 1.0 - upper : upper);
      if (w == 0.0)
        continue;
      deposit<kFields>(atom_patches[k + side], a.offset_ne, cell,
                       {w, w * a.energy_j, w * a.velocity_ned.x(), w * a.velocity_ned.y(),
                        w * a.velocity_ned.z()});
    }
  }
  std::vector<Patch<4>> wind_patches;
  Box total;
  for (std::size_t k = 0; k < bins; ++k) {
    if (atom_patches[k].box.empty()) {
      wind_patches.emplace_back(Box{});
      continue;
    }
    wind_patches.push_back(wind.is_calm() ? calm_patch() : wind_patch(wind, t_min + dt * k, o));
    const Box& a = atom_patches[k].box;
    const Box& m = wind_patches.back().box;
    Box sum;
    sum.add(a.x0 + m.x0, a.y0 + m.y0);
    sum.add(a.x1 + m.x1, a.y1 + m.y1);
    total.merge(sum);
  }
  const Box box = o.half_extent_m > 0.0 ? extent_box(o.half_extent_m, cell) : total;
  check_size(box, o);
  Patch<kFields> acc(box);
  const bool ground = o.frame == ImpactFrame::ground;
  const double m = model.mass_kg();
  double lost = 0.0;
  // 004 eq 6, M = sum_k p_k M_k, as a direct convolution of each bin's atoms with its M_k. In the
  // ground frame E = E_air + m v_air . w + m |w|^2 / 2 and v = v_air + w, which the wind
  // patch's moments provide without visiting every (atom, wind node) pair.
  for (std::size_t k = 0; k < bins; ++k) {
    Patch<kFields>& a = atom_patches[k];
    const Patch<4>& wp = wind_patches[k];
    if (a.box.empty())
      continue;
    for (long ay = a.box.y1; ay >= a.box.y0; --ay) {
      for (long ax = a.box.x0; ax <= a.box.x1; ++ax) {
        const Fields& n = a.at(ax, ay);
        if (n[0] == 0.0)
          continue;
        // The wind cells of a row that land inside the box are one contiguous run [i0, i1)
        // of it; the others are lost mass (the same sums in the same order as testing every
        // cell).
        const long width = static_cast<long>(wp.box.width());
        const long x_first = ax + wp.box.x0;
        const std::size_t i0 = static_cast<std::size_t>(std::clamp(box.x0 - x_first, 0L, width));
        const std::size_t i1 = static_cast<std::size_t>(
            std::clamp(box.x1 - x_first + 1, static_cast<long>(i0), width));
        for (long wy = wp.box.y1; wy >= wp.box.y0; --wy) {
          const long y = ay + wy;
          const auto* q_row = &wp.cells[static_cast<std::size_t>(wp.box.y1 - wy) * wp.box.width()];
          if (y < box.y0 || y > box.y1) {
            for (std::size_t i = 0; i < wp.box.width(); ++i)
              lost += n[0] * q_row[i][0];
            continue;
          }
          for (std::size_t i = 0; i < i0; ++i)
            lost += n[0] * q_row[i][0];
          Fields* f_row = i1 > i0 ? &acc.at(x_first + static_cast<long>(i0), y) : nullptr;
          for (std::size_t i = i0; i < i1; ++i) {
            const auto& q = q_row[i];
            if (q[0] == 0.0)
              continue;
            Fields& f = f_row[i - i0];
            f[0] += n[0] * q[0];
            f[1] += n[1] * q[0];
            f[2] += n[2] * q[0];
            f[3] += n[3] * q[0];
            f[4] += n[4] * q[0];
            if (ground) {
              f[1] += m * (n[2] * q[1] + n[3] * q[2]) + 0.5 * m * n[0] * q[3];
              f[2] += n[0] * q[1];
              f[3] += n[0] * q[2];
            }
          }
          for (std::size_t i = i1; i < wp.box.width(); ++i)
            lost += n[0] * q_row[i][0];
        }
      }
    }
  }
  const double wind_rejected = wind.is_calm() ? 0.0 : negative_probability(wind.speed());
  const double rejected = 1.0 - (1.0 - atoms.rejected) * (1.0 - wind_rejected);
  return finish(acc, cell, lost, std::clamp(rejected, 0.0, 1.0));
}

// ---------------------------------------------------------------------------------------------
// Flyaway

ImpactKernel build_flyaway_kernel(const FlyawayDensity& density, const KernelOptions& o) {
  o.validate();
  const double cell = o.cell_m;
  const FlyawayParams& p = density.params();
  // The support of the linear part, r(phi) = R / (1 - u(phi) . w / v_c), and 6 sigma of g.
  Box support;
  for (int i = 0; i < 720; ++i) {
    const double phi = 2.0 * kPi * i / 720.0;
    const Vec2 u(std::cos(phi), std::sin(phi));
    const double r = p.max_range_m / (1.0 - u.dot(p.wind_ne) / p.cruise_speed_mps);
    support.add(std::lround(r * u.y() / cell), std::lround(r * u.x() / cell));
  }
  if (p.beta > 0.0) {
    const long n = std::lround(6.0 * p.sigma_va_m / cell);
    support.add(-n, -n);
    support.add(n, n);
  }
  support.add(support.x0 - 1, support.y0 - 1);
  support.add(support.x1 + 1, support.y1 + 1);
  const Box box = o.half_extent_m > 0.0 ? extent_box(o.half_extent_m, cell) : support;
  check_size(box, o);
  // Cell integrals by the midpoint rule on s x s sub-cells; each part is normalised by its sum
  // over the whole support on this same lattice ("normalise numerically on the grid",
  // DESIGN.md), so the grid's own quadrature error does not show up as mass.
  const std::size_t s = o.flyaway_subsamples;
  const double sub = cell / static_cast<double>(s);
  // Beyond 10 sigma the near part is below e^-50 of its peak: not evaluated (it would not change
  // a double-precision sum).
  const double near_reach2 = 100.0 * p.sigma_va_m * p.sigma_va_m;
  const auto cell_integrals = [&](long x, long y) {
    double f = 0.0, g = 0.0;
    for (std::size_t i = 0; i < s; ++i) {
      for (std::size_t j = 0; j < s; ++j) {
        const Vec2 q((y - 0.5) * cell + (i + 0.5) * sub, (x - 0.5) * cell + (j + 0.5) * sub);
        f += density.linear_part(q);
        if (p.beta > 0.0 && q.squaredNorm() < near_reach2)
          g += density.near_part(q);
      }
    }
    return std::pair<double, double>(f * sub * sub, g * sub * sub);
  };
  double f_total = 0.0, g_total = 0.0, f_in = 0.0, g_in = 0.0;
  const GridGeometry geo = geometry_of(box, cell);
  std::vector<std::pair<double, double>> values(geo.size());
  Box everything = support;
  everything.merge(box);
  for (long y = everything.y1; y >= everything.y0; --y) {
    for (long x = everything.x0; x <= everything.x1; ++x) {
      const bool in_support = support.contains(x, y), in_box = box.contains(x, y);
      if (!in_support && !in_box)
        continue;
      const auto [f, g] = cell_integrals(x, y);
      f_total += f, g_total += g;
      if (in_box) {
        values[static_cast<std::size_t>(box.y1 - y) * geo.cols +
               static_cast<std::size_t>(x - box.x0)] = {f, g};
        f_in += f, g_in += g;
      }
    }
  }
  Grid<double> prob(geo), energy(geo), angle(geo), horizontal(geo), vertical(geo);
  const double e = 0.5 * p.mass_kg * p.impact_speed_mps * p.impact_speed_mps;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double v = (1.0 - p.beta) * values[i].first / f_total +
                     (g_total > 0.0 ? p.beta * values[i].second / g_total : 0.0);
    if (!(v > 0.0))
      continue;
    prob.values()[i] = v;
    energy.values()[i] = e;
    angle.values()[i] = p.impact_angle_rad;
    horizontal.values()[i] = p.impact_speed_mps * std::cos(p.impact_angle_rad);
    vertical.values()[i] = p.impact_speed_mps * std::sin(p.impact_angle_rad);
  }
  const double lost = (1.0 - p.beta) * std::max(0.0, f_total - f_in) / f_total +
                      (g_total > 0.0 ? p.beta * std::max(0.0, g_total - g_in) / g_total : 0.0);
  return ImpactKernel(std::move(prob), std::move(energy), std::move(angle), std::move(horizontal),
                      std::move(vertical), std::clamp(lost, 0.0, 1.0), 0.0);
}

}  // namespace riskplan
