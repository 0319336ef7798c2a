#include "riskplan/risk/evaluators/corridor_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "riskplan/core/enum_names.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"
#include "riskplan/risk/harm/fatality.hpp"

namespace riskplan {
namespace {

// A point in the grid's own frame: u east of the west edge, v south of the north edge [m], so
// column j covers u in [j c, (j+1) c] and row r covers v in [r c, (r+1) c].
struct Uv {
  double u = 0.0;
  double v = 0.0;
};

// A convex polygon grows by at most one vertex per half-plane clip; four clips follow the input.
constexpr std::size_t kCapacity = kMaxCorridorPolygonVertices + 8;

struct SmallPolygon {
  std::array<Uv, kCapacity> p{};
  std::size_t n = 0;
};

double signed_area(const SmallPolygon& poly) {
  double twice = 0.0;
  for (std::size_t i = 0, j = poly.n - 1; i < poly.n; j = i++) {
    twice += poly.p[j].u * poly.p[i].v - poly.p[i].u * poly.p[j].v;
  }
  return 0.5 * twice;
}

// Sutherland-Hodgman against one axis-aligned half-plane: keeps coord <= bound (keep_below) or
// coord >= bound. `on_u` selects the u or v coordinate.
void clip_half(const SmallPolygon& in, SmallPolygon& out, bool on_u, double bound,
               bool keep_below) {
  out.n = 0;
  if (in.n == 0)
    return;
  auto coord = [on_u](const Uv& q) { return on_u ? q.u : q.v; };
  auto inside = [&](const Uv& q) { return keep_below ? coord(q) <= bound : coord(q) >= bound; };
  const Uv* prev = &in.p[in.n - 1];
  bool prev_in = inside(*prev);
  for (std::size_t i = 0; i < in.n; ++i) {
    const Uv& cur = in.p[i];
    const bool cur_in = inside(cur);
    if (cur_in != prev_in) {
      const double t = (bound - coord(*prev)) / (coord(cur) - coord(*prev));
      Uv x{prev->u + t * (cur.u - prev->u), prev->v + t * (cur.v - prev->v)};
      if (on_u)
        x.u = bound;
      else
        x.v = bound;
      out.p[out.n++] = x;
    }
    if (cur_in)
      out.p[out.n++] = cur;
    prev = &cur;
    prev_in = cur_in;
  }
}

std::string point_text(const Vec2& p) {
  return "(" + format_exact(p.x()) + ", " + format_exact(p.y()) + ")";
}

double cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

void check_polygon(std::span<const Vec2> polygon) {
  if (polygon.size() > kMaxCorridorPolygonVertices) {
    throw InputError("corridor polygon has " + std::to_string(polygon.size()) +
                     " vertices, at most " + std::to_string(kMaxCorridorPolygonVertices) +
                     " are supported");
  }
  double scale = 0.0;
  for (const Vec2& q : polygon) {
    if (!std::isfinite(q.x()) || !std::isfinite(q.y()))
      throw InputError("corridor polygon vertex " + point_text(q) + " is not finite");
    scale = std::max(scale, (q - polygon[0]).norm());
  }
  // Convex: all turns the same way. Turns smaller than rounding of the coordinates count as 0.
  const double tolerance = 1e-9 * scale * scale;
  int sign = 0;
  const std::size_t n = polygon.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 e1 = polygon[(i + 1) % n] - polygon[i];
    const Vec2 e2 = polygon[(i + 2) % n] - polygon[(i + 1) % n];
    const double c = cross(e1, e2);
    if (std::abs(c) <= tolerance)
      continue;
    const int s = c > 0 ? 1 : -1;
    if (sign != 0 && s != sign)
      throw InputError("corridor polygon is not convex at vertex " +
                       point_text(polygon[(i + 1) % n]));
    sign = s;
  }
}

void require_ordered(double lo, double hi, const char* what) {
  require_finite(lo, std::string(what) + " lower bound");
  require_finite(hi, std::string(what) + " upper bound");
  if (lo > hi) {
    throw InputError(std::string(what) + " lower bound " + format_exact(lo) +
                     " is above the upper bound " + format_exact(hi));
  }
}

Vec2 along_unit(double heading_rad) {
  return {std::cos(heading_rad), std::sin(heading_rad)};
}
Vec2 right_unit(double heading_rad) {
  return {-std::sin(heading_rad), std::cos(heading_rad)};
}

// Closest point of segment [a, b] to p, as a distance.
double segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

}  // namespace

double polygon_area_m2(std::span<const Vec2> polygon) {
  const std::size_t n = polygon.size();
  if (n < 3)
    return 0.0;
  // Relative to the first vertex, so far-away frames do not lose digits.
  double twice = 0.0;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    twice += cross(polygon[i] - polygon[0], polygon[i + 1] - polygon[0]);
  }
  return 0.5 * std::abs(twice);
}

double clip_polygon_to_cells(const GridGeometry& geometry, std::span<const Vec2> polygon,
                             std::vector<CellArea>& out) {
  check_polygon(polygon);
  if (polygon.size() < 3)
    return 0.0;
  const double c = geometry.cell_m;
  const double width = c * static_cast<double>(geometry.cols);
  const double height = c * static_cast<double>(geometry.rows);
  SmallPolygon poly;
  double umin = INFINITY, umax = -INFINITY, vmin = INFINITY, vmax = -INFINITY;
  for (const Vec2& q : polygon) {
    const Uv p{q.y() - geometry.west_m, geometry.north_m - q.x()};
    poly.p[poly.n++] = p;
    umin = std::min(umin, p.u);
    umax = std::max(umax, p.u);
    vmin = std::min(vmin, p.v);
    vmax = std::max(vmax, p.v);
  }
  if (umax <= 0.0 || umin >= width || vmax <= 0.0 || vmin >= height)
    return 0.0;
  const auto last_row = static_cast<double>(geometry.rows - 1);
  const auto last_col = static_cast<double>(geometry.cols - 1);
  const auto r0 = static_cast<std::size_t>(std::clamp(std::floor(vmin / c), 0.0, last_row));
  const auto r1 = static_cast<std::size_t>(std::clamp(std::floor(vmax / c), 0.0, last_row));
  double inside = 0.0;
  SmallPolygon tmp, strip, west;
  for (std::size_t r = r0; r <= r1; ++r) {
    clip_half(poly, tmp, false, c * static_cast<double>(r), false);
    clip_half(tmp, strip, false, c * static_cast<double>(r + 1), true);
    if (strip.n < 3)
      continue;
    const double strip_area = signed_area(strip);
    if (strip_area == 0.0)
      continue;
    const double sign = strip_area > 0.0 ? 1.0 : -1.0;
    double su0 = INFINITY, su1 = -INFINITY;
    for (std::size_t i = 0; i < strip.n; ++i) {
      su0 = std::min(su0, strip.p[i].u);
      su1 = std::max(su1, strip.p[i].u);
    }
    if (su1 <= 0.0 || su0 >= width)
      continue;
    const auto j0 = static_cast<std::size_t>(std::clamp(std::floor(su0 / c), 0.0, last_col));
    const auto j1 = static_cast<std::size_t>(std::clamp(std::floor(su1 / c), 0.0, last_col));
    // Signed area of the strip west of the current column boundary.
    double prev = 0.0;
    if (su0 < 0.0) {
      clip_half(strip, west, true, 0.0, true);
      prev = west.n >= 3 ? signed_area(west) : 0.0;
    }
    for (std::size_t j = j0; j <= j1; ++j) {
      const double bound = c * static_cast<double>(j + 1);
      double next = strip_area;
      if (su1 > bound) {
        clip_half(strip, west, true, bound, true);
        next = west.n >= 3 ? signed_area(west) : 0.0;
      }
      const double a = sign * (next - prev);
      prev = next;
      if (a > 0.0) {
        out.push_back({CellIndex{r, j}, a});
        inside += a;
      }
      if (su1 <= bound)
        break;
    }
  }
  return inside;
}

Quad band_quad(const Vec2& start, const Vec2& end, double heading_rad, double cross_lo_m,
               double cross_hi_m) {
  require_ordered(cross_lo_m, cross_hi_m, "band cross-track offset");
  require_finite(heading_rad, "band heading_rad");
  if (!start.allFinite() || !end.allFinite())
    throw InputError("band end points must be finite, got " + point_text(start) + " and " +
                     point_text(end));
  const Vec2 r = right_unit(heading_rad);
  return {start + cross_lo_m * r, end + cross_lo_m * r, end + cross_hi_m * r,
          start + cross_hi_m * r};
}

Quad body_rectangle(const Vec2& origin, double heading_rad, double along_lo_m, double along_hi_m,
                    double cross_lo_m, double cross_hi_m) {
  require_ordered(along_lo_m, along_hi_m, "rectangle along-track extent");
  require_ordered(cross_lo_m, cross_hi_m, "rectangle cross-track extent");
  require_finite(heading_rad, "rectangle heading_rad");
  if (!origin.allFinite())
    throw InputError("rectangle origin " + point_text(origin) + " is not finite");
  const Vec2 u = along_unit(heading_rad), r = right_unit(heading_rad);
  return {origin + along_lo_m * u + cross_lo_m * r, origin + along_hi_m * u + cross_lo_m * r,
          origin + along_hi_m * u + cross_hi_m * r, origin + along_lo_m * u + cross_hi_m * r};
}

std::vector<Quad> annulus_sector_quads(const Vec2& center, double r_in_m, double r_out_m,
                                       double phi0_rad, double dphi_rad, double max_chord_m) {
  require_non_negative(r_in_m, "annulus inner radius");
  require_finite(r_out_m, "annulus outer radius");
  if (r_out_m < r_in_m) {
    throw InputError("annulus outer radius " + format_exact(r_out_m) +
                     " is below the inner radius " + format_exact(r_in_m));
  }
  require_finite(phi0_rad, "annulus start angle");
  require_finite(dphi_rad, "annulus sweep angle");
  require_positive(max_chord_m, "annulus max chord");
  if (!center.allFinite())
    throw InputError("annulus centre " + point_text(center) + " is not finite");
  const double sweep = std::abs(dphi_rad);
  if (sweep == 0.0)
    return {};
  const double by_chord = std::ceil(sweep * r_out_m / max_chord_m);
  const double by_angle = std::ceil(sweep / (kPi / 16.0));
  const double count = std::max({by_chord, by_angle, 1.0});
  if (count > 100000.0) {
    throw InputError("annulus sector needs " + std::to_string(count) +
                     " pieces (more than 100000): radius " + format_exact(r_out_m) + " m, sweep " +
                     format_exact(dphi_rad) + " rad, chord " + format_exact(max_chord_m) + " m");
  }
  const auto n = static_cast<std::size_t>(count);
  std::vector<Quad> quads;
  quads.reserve(n);
  auto at = [&](double r, double phi) {
    return Vec2(center.x() + r * std::cos(phi), center.y() + r * std::sin(phi));
  };
  double phi_a = phi0_rad;
  Vec2 in_a = at(r_in_m, phi_a), out_a = at(r_out_m, phi_a);
  for (std::size_t j = 1; j <= n; ++j) {
    const double phi_b = phi0_rad + dphi_rad * static_cast<double>(j) / count;
    const Vec2 in_b = at(r_in_m, phi_b), out_b = at(r_out_m, phi_b);
    quads.push_back({in_a, out_a, out_b, in_b});
    in_a = in_b;
    out_a = out_b;
  }
  return quads;
}

AnnulusRadii rectangle_turn_radii(double along_lo_m, double along_hi_m, double cross_lo_m,
                                  double cross_hi_m, double center_cross_m) {
  require_ordered(along_lo_m, along_hi_m, "rectangle along-track extent");
  require_ordered(cross_lo_m, cross_hi_m, "rectangle cross-track extent");
  require_finite(center_cross_m, "turn centre cross-track offset");
  const double na = std::clamp(0.0, along_lo_m, along_hi_m);
  const double nc = std::clamp(center_cross_m, cross_lo_m, cross_hi_m);
  const double fa = std::max(std::abs(along_lo_m), std::abs(along_hi_m));
  const double fc =
      std::max(std::abs(cross_lo_m - center_cross_m), std::abs(cross_hi_m - center_cross_m));
  return {std::hypot(na, nc - center_cross_m), std::hypot(fa, fc)};
}

AnnulusRadii polygon_turn_radii(std::span<const Vec2> polygon, const Vec2& center) {
  if (polygon.size() < 3)
    throw InputError("turning shape needs at least 3 vertices, got " +
                     std::to_string(polygon.size()));
  if (!center.allFinite())
    throw InputError("turn centre " + point_text(center) + " is not finite");
  AnnulusRadii radii{INFINITY, 0.0};
  int sign = 0;
  bool inside = true;
  const std::size_t n = polygon.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = polygon[i];
    const Vec2& b = polygon[(i + 1) % n];
    if (!a.allFinite())
      throw InputError("turning shape vertex " + point_text(a) + " is not finite");
    radii.outer_m = std::max(radii.outer_m, (a - center).norm());
    radii.inner_m = std::min(radii.inner_m, segment_distance(center, a, b));
    const double c = cross(b - a, center - a);
    const int s = c > 0 ? 1 : (c < 0 ? -1 : 0);
    if (s != 0) {
      if (sign != 0 && s != sign)
        inside = false;
      sign = s;
    }
  }
  if (inside)
    radii.inner_m = 0.0;
  return radii;
}

AnnulusRadii eq8_radii(double turn_radius_m, double fall_distance_m, double final_segment_m,
                       double half_width_m, double skid_area_factor) {
  require_non_negative(turn_radius_m, "eq 8 turn radius R");
  require_non_negative(fall_distance_m, "eq 8 fall distance D");
  require_non_negative(final_segment_m, "eq 8 final segment d");
  require_non_negative(half_width_m, "eq 8 half width L_s");
  require_positive(skid_area_factor, "eq 8 skid area factor");
  const double root = std::sqrt(skid_area_factor);
  const double ls = half_width_m;
  const double lr = final_segment_m + ls;
  const double lb = final_segment_m * (root - 1.0) + ls;
  return {std::hypot(turn_radius_m - ls, fall_distance_m - lr),
          std::hypot(turn_radius_m + ls, fall_distance_m + lb)};
}

CorridorAccumulator::CorridorAccumulator(const Layers& layers, ShelteringModel sheltering,
                                         bool keep_cells, bool keep_pieces)
    : layers_(layers),
      sheltering_(sheltering),
      keep_cells_(keep_cells),
      keep_pieces_(keep_pieces) {}

double CorridorAccumulator::cell_factor(const CellIndex& cell, double impact_energy_j) const {
  const double rho = layers_.population_ppm2[cell];
  if (!(rho >= 0.0) || !std::isfinite(rho)) {
    throw InputError("population density at row " + std::to_string(cell.row) + ", column " +
                     std::to_string(cell.col) + " must be finite and >= 0, got " +
                     format_exact(rho));
  }
  if (sheltering_ == ShelteringModel::none || !layers_.sheltering)
    return rho;
  const double s = (*layers_.sheltering)[cell];
  if (!(s >= 0.0 && s <= 10.0)) {
    throw InputError("sheltering factor at row " + std::to_string(cell.row) + ", column " +
                     std::to_string(cell.col) + " must be in [0, 10], got " + std::to_string(s));
  }
  if (sheltering_ == ShelteringModel::fatality_001)
    return rho * fatality_001(impact_energy_j, s);
  return rho * (1.0 - s / 10.0);
}

void CorridorAccumulator::add(std::size_t primitive, int level, const Quad& polygon, double weight,
                              double exposure_weight, double impact_energy_j) {
  require_non_negative(weight, "corridor piece weight");
  require_non_negative(exposure_weight, "corridor piece exposure weight");
  scratch_.clear();
  const double inside = clip_polygon_to_cells(layers_.geometry(), polygon, scratch_);
  exposure_total_ += exposure_weight * polygon_area_m2(polygon);
  exposure_inside_ += exposure_weight * inside;
  for (const CellArea& ca : scratch_) {
    const double f = weight * ca.area_m2 * cell_factor(ca.cell, impact_energy_j);
    primitive_total_ += f;
    if (keep_cells_ && f > 0.0)
      cells_.push_back({ca.cell, f});
  }
  if (keep_pieces_)
    pieces_.push_back({primitive, level, polygon, weight});
}

void CorridorAccumulator::finish_primitive(PrimitiveRisk& out) {
  out.fatalities_per_mission = primitive_total_;
  primitive_total_ = 0.0;
  const double exposure = exposure_total_ - primitive_total_start_;
  const double inside = exposure_inside_ - primitive_inside_start_;
  out.lost_mass = exposure > 0.0 ? std::clamp(1.0 - inside / exposure, 0.0, 1.0) : 0.0;
  primitive_total_start_ = exposure_total_;
  primitive_inside_start_ = exposure_inside_;
  out.cells.clear();
  if (!keep_cells_)
    return;
  std::sort(cells_.begin(), cells_.end(), [](const CellContribution& a, const CellContribution& b) {
    return a.cell.row != b.cell.row ? a.cell.row < b.cell.row : a.cell.col < b.cell.col;
  });
  for (const CellContribution& c : cells_) {
    if (!out.cells.empty() && out.cells.back().cell == c.cell)
      out.cells.back().fatalities_per_mission += c.fatalities_per_mission;
    else
      out.cells.push_back(c);
  }
  cells_.clear();
}

double CorridorAccumulator::lost_fraction() const {
  if (exposure_total_ <= 0.0)
    return 0.0;
  return std::clamp(1.0 - exposure_inside_ / exposure_total_, 0.0, 1.0);
}

}  // namespace riskplan
