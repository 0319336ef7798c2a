#pragma once
// Geometry shared by the DLA and SIF corridor evaluators (000 "Risk evaluation for motion
// primitives"): exact area of a polygon inside each grid cell, the band and annulus-sector pieces
// a corridor is made of, the inner and outer radii of a turning corridor, and the accumulator
// that turns weighted corridor pieces into per-cell and per-primitive risk.
//
// All points are (north_m, east_m) in the local frame, like GridGeometry.

#include <array>
#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

#include "riskplan/core/grid.hpp"
#include "riskplan/core/layers.hpp"
#include "riskplan/core/types.hpp"
#include "riskplan/risk/evaluators/evaluator.hpp"

namespace riskplan {

/// Area of a polygon inside one grid cell [m^2].
struct CellArea {
  CellIndex cell;
  double area_m2 = 0.0;
};

/// Largest number of vertices clip_polygon_to_cells accepts.
inline constexpr std::size_t kMaxCorridorPolygonVertices = 24;

/// Area of a simple polygon (shoelace), positive for either orientation [m^2].
double polygon_area_m2(std::span<const Vec2> polygon);

/// Appends to `out` the exact area of a convex polygon inside each grid cell it overlaps (cells
/// with zero overlap are not listed) and returns the area inside the grid [m^2]; the rest of the
/// polygon lies outside the map. Row by row the polygon is clipped to the row's strip, then its
/// area west of each column boundary is taken by one more half-plane clip, so the cost is
/// proportional to the cells touched, not to the polygon's bounding box. Coordinates are taken
/// relative to the grid's north-west corner first, so far-away frames keep full precision. Either
/// orientation; repeated or collinear vertices are fine. Throws InputError for a non-finite
/// vertex, more than kMaxCorridorPolygonVertices vertices or a polygon that is not convex.
double clip_polygon_to_cells(const GridGeometry& geometry, std::span<const Vec2> polygon,
                             std::vector<CellArea>& out);

/// A convex quadrilateral piece of a corridor (a degenerate one, with two equal vertices, is a
/// triangle).
using Quad = std::array<Vec2, 4>;

/// The rectangle swept along a straight ground track: from `start` to `end` (the positions of
/// the reference point of the moving shape, which move along `heading_rad`), between the
/// cross-track offsets `cross_lo_m` < `cross_hi_m` (positive to the right of the heading). The
/// along-track extent is exactly |end - start|. Throws InputError for non-finite input or
/// cross_lo_m > cross_hi_m.
Quad band_quad(const Vec2& start, const Vec2& end, double heading_rad, double cross_lo_m,
               double cross_hi_m);

/// A rectangle of the vehicle's body frame placed in the world: along-track extent [along_lo,
/// along_hi] and cross-track extent [cross_lo, cross_hi] (positive right) about `origin`, the
/// along axis pointing at `heading_rad`. Throws InputError for non-finite input or lo > hi.
Quad body_rectangle(const Vec2& origin, double heading_rad, double along_lo_m, double along_hi_m,
                    double cross_lo_m, double cross_hi_m);

/// An annulus sector about `center` between radii r_in <= r_out, from the polar angle phi0
/// (clockwise from north, like a heading) through `dphi` (either sign), as convex quads whose
/// corners lie on the two arcs. The arcs are split so that no outer chord is longer than
/// `max_chord_m` and no quad spans more than pi/16 (so that tight turns stay round); the quads'
/// areas sum to (n/2) (r_out^2 - r_in^2) sin(|dphi| / n), slightly less than the exact sector
/// (000: arcs as polygons sampled at the trajectory's spatial step). r_in = 0 gives triangles.
/// Throws InputError for non-finite input, r_in < 0, r_out < r_in, max_chord_m <= 0, or more
/// than 100000 quads.
std::vector<Quad> annulus_sector_quads(const Vec2& center, double r_in_m, double r_out_m,
                                       double phi0_rad, double dphi_rad, double max_chord_m);

/// Inner and outer radius of the ring swept by a shape turning about a centre [m].
struct AnnulusRadii {
  double inner_m = 0.0;
  double outer_m = 0.0;
};

/// The radii of the annulus swept by an axis-aligned body-frame rectangle (along [along_lo,
/// along_hi], cross [cross_lo, cross_hi]) turning about the centre at body coordinates (0,
/// center_cross_m): the smallest distance from the centre to the rectangle (0 when it contains
/// the centre) and the largest distance to a corner. This generalises 000 eq 8, which takes the
/// inner radius at the rear inner corner and so holds only when the whole rectangle lies ahead
/// of the vehicle (see eq8_radii). Throws InputError for non-finite input or lo > hi.
AnnulusRadii rectangle_turn_radii(double along_lo_m, double along_hi_m, double cross_lo_m,
                                  double cross_hi_m, double center_cross_m);

/// The radii of the annulus swept by a convex polygon (e.g. an ellipse sampled with 100 points,
/// 000 "Turning maneuvers") turning about `center`: the smallest distance from the centre to the
/// polygon (0 when the centre is inside) and the largest distance to a vertex. Throws InputError
/// for fewer than 3 vertices or a non-finite coordinate.
AnnulusRadii polygon_turn_radii(std::span<const Vec2> polygon, const Vec2& center);

/// 000 eq 8 as printed: R_i = sqrt((R - L_s)^2 + (D - L_r)^2), R_e = sqrt((R + L_s)^2 + (D +
/// L_b)^2) with L_s = sqrt(k)(r_p + b/2), L_r = d + L_s, L_b = (sqrt(k) - 1) d + L_s, for turn
/// radius R > 0, fall distance D, final-segment length d and skid factor k (7 in 000). Kept for
/// the tests that compare rectangle_turn_radii with it. Throws InputError for negative or
/// non-finite input.
AnnulusRadii eq8_radii(double turn_radius_m, double fall_distance_m, double final_segment_m,
                       double half_width_m, double skid_area_factor);

// ShelteringModel (how the sheltering layer reduces the risk) is declared in evaluator.hpp.

/// One convex piece of a risk corridor, kept for plots (000 Fig. 16): where it is and how much
/// risk one unit of density inside it causes.
struct CorridorPiece {
  std::size_t primitive = 0;  ///< index of the primitive it belongs to
  int level = 0;              ///< 0 for the DLA; m = 1, 2, 3 for the net SIF corridor m sigma
  Quad polygon{};
  /// Expected fatalities per mission per m^2 of the piece per person/m^2 of (sheltered) density
  /// [m^2 / (people/m^2) -> fatalities]: p_F t_e for the DLA, p_F A_l t_e,c_m for the SIF.
  double fatalities_per_density_area = 0.0;
};

/// Collects weighted corridor pieces over the population (and sheltering) layer: per-cell
/// contributions of the current primitive, per-primitive totals, and how much of the exposure
/// fell outside the map. Not thread-safe (one per evaluation).
class CorridorAccumulator {
 public:
  /// `keep_cells` fills PrimitiveRisk::cells; `keep_pieces` keeps the pieces for pieces().
  CorridorAccumulator(const Layers& layers, ShelteringModel sheltering, bool keep_cells,
                      bool keep_pieces);

  /// Adds a convex piece: every m^2 of it inside cell i adds weight * rho_i * (1 - p_S,i)
  /// fatalities to the current primitive. `exposure_weight` (>= 0, any unit) is the piece's
  /// weight for the lost-mass bookkeeping per m^2; `impact_energy_j` is used by
  /// ShelteringModel::fatality_001 only. Throws InputError for a negative or non-finite weight,
  /// or a cell whose density or sheltering value is invalid (naming the cell).
  void add(std::size_t primitive, int level, const Quad& polygon, double weight,
           double exposure_weight, double impact_energy_j = 0.0);

  /// Ends the current primitive: writes its fatalities_per_mission, its lost_mass (the share of
  /// its exposure outside the map) and the merged, row-major sorted cells when kept into `out`,
  /// and starts a new one.
  void finish_primitive(PrimitiveRisk& out);

  /// Fraction of the exposure (sum of exposure_weight x area) that lay outside the map.
  double lost_fraction() const;
  /// The pieces added so far (empty unless keep_pieces).
  const std::vector<CorridorPiece>& pieces() const { return pieces_; }
  /// Moves the pieces out (the accumulator keeps none afterwards).
  std::vector<CorridorPiece> take_pieces() { return std::move(pieces_); }

 private:
  double cell_factor(const CellIndex& cell, double impact_energy_j) const;

  const Layers& layers_;
  ShelteringModel sheltering_;
  bool keep_cells_;
  bool keep_pieces_;
  std::vector<CellArea> scratch_;
  std::vector<CellContribution> cells_;
  std::vector<CorridorPiece> pieces_;
  double primitive_total_ = 0.0;
  double exposure_inside_ = 0.0;
  double exposure_total_ = 0.0;
  // The exposure sums when the current primitive began (for its own lost share).
  double primitive_inside_start_ = 0.0;
  double primitive_total_start_ = 0.0;
};

}  // namespace riskplan
