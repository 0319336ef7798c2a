#include "riskplan/exchange/geofence.hpp"

#include <map>
#include <utility>

#include "riskplan/core/enum_names.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"

namespace riskplan::exchange {
namespace {

// Lattice vertex (x = column line, y = -row line), so that x points east and y north.
using Vertex = std::pair<long, long>;

bool is_set(const Grid<double>& mask, long row, long col) {
  if (row < 0 || col < 0 || row >= static_cast<long>(mask.rows()) ||
      col >= static_cast<long>(mask.cols()))
    return false;
  return mask(static_cast<std::size_t>(row), static_cast<std::size_t>(col)) == 1.0;
}

void check_mask(const Grid<double>& mask) {
  for (std::size_t r = 0; r < mask.rows(); ++r) {
    for (std::size_t c = 0; c < mask.cols(); ++c) {
      const double v = mask(r, c);
      if (v != 0.0 && v != 1.0) {
        throw InputError("no-fly mask: cell (row " + std::to_string(r) + ", col " +
                         std::to_string(c) + ") must be 0 or 1, got " + format_exact(v));
      }
    }
  }
}

Vec2 to_local(const GridGeometry& g, const Vertex& v) {
  return {g.north_m + static_cast<double>(v.second) * g.cell_m,
          g.west_m + static_cast<double>(v.first) * g.cell_m};
}

// Directed edges with the no-fly side on the left (counter-clockwise around filled cells).
std::multimap<Vertex, Vertex> boundary_edges(const Grid<double>& mask) {
  std::multimap<Vertex, Vertex> edges;
  for (long r = 0; r < static_cast<long>(mask.rows()); ++r) {
    for (long c = 0; c < static_cast<long>(mask.cols()); ++c) {
      if (!is_set(mask, r, c))
        continue;
      const long top = -r;
      const long bottom = -r - 1;
      if (!is_set(mask, r + 1, c))
        edges.emplace(Vertex{c, bottom}, Vertex{c + 1, bottom});
      if (!is_set(mask, r, c + 1))
        edges.emplace(Vertex{c + 1, bottom}, Vertex{c + 1, top});
      if (!is_set(mask, r - 1, c))
        edges.emplace(Vertex{c + 1, top}, Vertex{c, top});
      if (!is_set(mask, r, c - 1))
        edges.emplace(Vertex{c, top}, Vertex{c, bottom});
    }
  }
  return edges;
}

// Where a pinch vertex offers two ways on, the left turn keeps regions that touch only at a
// corner apart.
std::multimap<Vertex, Vertex>::iterator next_edge(std::multimap<Vertex, Vertex>& edges,
                                                  const Vertex& from, const Vertex& at) {
  auto [lo, hi] = edges.equal_range(at);
  if (lo == hi)
    return edges.end();
  const long dx = at.first - from.first;
  const long dy = at.second - from.second;
  auto best = lo;
  int best_rank = 3;
  for (auto it = lo; it != hi; ++it) {
    const long ex = it->second.first - at.first;
    const long ey = it->second.second - at.second;
    const long cross = dx * ey - dy * ex;
    const int rank = cross > 0 ? 0 : (cross == 0 ? 1 : 2);
    if (rank < best_rank) {
      best_rank = rank;
      best = it;
    }
  }
  return best;
}

std::vector<Vertex> drop_collinear(const std::vector<Vertex>& ring) {
  std::vector<Vertex> out;
  const std::size_t n = ring.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vertex& a = ring[(i + n - 1) % n];
    const Vertex& b = ring[i];
    const Vertex& c = ring[(i + 1) % n];
    const long cross =
        (b.first - a.first) * (c.second - b.second) - (b.second - a.second) * (c.first - b.first);
    if (cross != 0)
      out.push_back(b);
  }
  return out;
}

long twice_area(const std::vector<Vertex>& ring) {
  long sum = 0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Vertex& a = ring[i];
    const Vertex& b = ring[(i + 1) % ring.size()];
    sum += a.first * b.second - b.first * a.second;
  }
  return sum;
}

NoFlyOutlines merged_outlines(const Grid<double>& mask) {
  auto edges = boundary_edges(mask);
  NoFlyOutlines out;
  while (!edges.empty()) {
    auto it = edges.begin();
    const Vertex first = it->first;
    std::vector<Vertex> ring{first};
    Vertex from = first;
    Vertex at = it->second;
    edges.erase(it);
    while (at != first) {
      ring.push_back(at);
      auto next = next_edge(edges, from, at);
      if (next == edges.end())
        throw InputError("no-fly mask: internal error, open outline");  // cannot happen
      from = at;
      at = next->second;
      edges.erase(next);
    }
    const std::vector<Vertex> simple = drop_collinear(ring);
    if (twice_area(simple) < 0) {
      ++out.holes_covered;
      continue;
    }
    std::vector<Vec2> polygon;
    for (const Vertex& v : simple)
      polygon.push_back(to_local(mask.geometry(), v));
    out.polygons.push_back(std::move(polygon));
  }
  return out;
}

}  // namespace

constexpr EnumName<GeofenceMode> kGeofenceModes[] = {{GeofenceMode::merged, "merged"},
                                                     {GeofenceMode::per_cell, "per_cell"}};

std::string_view to_string(GeofenceMode mode) {
  return enum_name(mode, kGeofenceModes);
}

GeofenceMode parse_geofence_mode(std::string_view text) {
  return parse_enum(text, kGeofenceModes, "geofence mode");
}

NoFlyOutlines no_fly_outlines(const Grid<double>& no_fly, GeofenceMode mode) {
  check_mask(no_fly);
  if (mode == GeofenceMode::merged)
    return merged_outlines(no_fly);
  NoFlyOutlines out;
  const GridGeometry& g = no_fly.geometry();
  for (long r = 0; r < static_cast<long>(no_fly.rows()); ++r) {
    for (long c = 0; c < static_cast<long>(no_fly.cols()); ++c) {
      if (!is_set(no_fly, r, c))
        continue;
      out.polygons.push_back({to_local(g, {c, -r - 1}), to_local(g, {c + 1, -r - 1}),
                              to_local(g, {c + 1, -r}), to_local(g, {c, -r})});
    }
  }
  return out;
}

}  // namespace riskplan::exchange
