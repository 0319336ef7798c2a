#pragma once
// Exposed (lethal) area of a crash: the ground area in which a person is hit, as a function of
// the impact angle. Three models, selectable per event: the deterministic lethal area of 000
// (stadium scaled by sqrt 7, or its enveloping rectangle), 001 eq 6 and 002 eq 2.26.

#include <string_view>

namespace riskplan {

/// The standing person of 000 Fig. 3 / 001 eq 6: a cylinder.
struct PersonSize {
  double radius_m = 0.3;  ///< r_p, > 0
  double height_m = 1.8;  ///< h_p, > 0
  /// Throws InputError naming the field.
  void validate() const;
};

/// Ground length h_p / tan(angle) over which a falling body at `impact_angle_rad` (below the
/// horizontal, in (0, pi/2]) passes through a person's height [m]. Throws InputError outside
/// (0, pi/2] (a zero angle would give an infinite area).
double glide_path_length_m(double person_height_m, double impact_angle_rad);

/// Length, width and area of a rectangle [m, m, m^2].
struct RectangleArea {
  double length_m = 0.0;
  double width_m = 0.0;
  double area_m2 = 0.0;
};

/// 000 "Deterministic Approach": a rectangle d x (b + 2 r_p), d = h_p / tan(gamma), closed by
/// two half discs of diameter b + 2 r_p, every dimension scaled by sqrt 7 for skidding (area x 7).
/// The printed width b + r_p is b + 2 r_p (DESIGN.md). b = span_m > 0.
double dla_stadium_area_m2(double span_m, double impact_angle_rad, const PersonSize& person);

/// 000's enveloping rectangle of the DLA: length sqrt7 (b + 2 r_p + d), width sqrt7 (b + 2 r_p).
RectangleArea dla_rectangle(double span_m, double impact_angle_rad, const PersonSize& person);

/// 001 eq 6: A = 2 (r_p + r_uav) h_p / tan(theta) + pi (r_uav + r_p)^2 (the printed "r" is the
/// vehicle radius r_uav > 0).
double exposed_area_001_m2(double uav_radius_m, double impact_angle_rad, const PersonSize& person);

/// 002 eq 2.26: A = (W + 2 R_p)(L + H_p / tan(gamma) + 2 R_p), W wing span > 0, L length >= 0.
double exposed_area_002_m2(double wingspan_m, double length_m, double impact_angle_rad,
                           const PersonSize& person);

/// An exposed-area model: area as a function of the impact angle. Immutable, thread-safe.
class ExposedAreaModel {
 public:
  virtual ~ExposedAreaModel() = default;
  /// Area [m^2] for an impact angle in (0, pi/2]; throws InputError otherwise.
  virtual double area_m2(double impact_angle_rad) const = 0;
  virtual std::string_view name() const = 0;
};

/// 000's stadium DLA.
class DlaStadiumArea final : public ExposedAreaModel {
 public:
  /// Throws InputError for a non-positive span or invalid person.
  DlaStadiumArea(double span_m, const PersonSize& person = {});
  double area_m2(double impact_angle_rad) const override;
  std::string_view name() const override { return "dla_stadium"; }

 private:
  double span_m_;
  PersonSize person_;
};

/// 000's rectangle envelope of the DLA (used for its risk corridors).
class DlaRectangleArea final : public ExposedAreaModel {
 public:
  DlaRectangleArea(double span_m, const PersonSize& person = {});
  double area_m2(double impact_angle_rad) const override;
  std::string_view name() const override { return "dla_rectangle"; }

 private:
  double span_m_;
  PersonSize person_;
};

/// 001 eq 6.
class ExposedArea001 final : public ExposedAreaModel {
 public:
  ExposedArea001(double uav_radius_m, const PersonSize& person = {});
  double area_m2(double impact_angle_rad) const override;
  std::string_view name() const override { return "001"; }

 private:
  double radius_m_;
  PersonSize person_;
};

/// 002 eq 2.26.
class ExposedArea002 final : public ExposedAreaModel {
 public:
  ExposedArea002(double wingspan_m, double length_m, const PersonSize& person = {});
  double area_m2(double impact_angle_rad) const override;
  std::string_view name() const override { return "002"; }

 private:
  double wingspan_m_, length_m_;
  PersonSize person_;
};

}  // namespace riskplan
