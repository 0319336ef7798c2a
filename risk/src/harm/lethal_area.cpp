#include "riskplan/risk/harm/lethal_area.hpp"

#include <cmath>
#include <string>

#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"
#include "riskplan/core/types.hpp"

namespace riskplan {

namespace {
const double kSqrt7 = std::sqrt(7.0);
}  // namespace

void PersonSize::validate() const {
  require_positive(radius_m, "person radius_m");
  require_positive(height_m, "person height_m");
}

double glide_path_length_m(double person_height_m, double impact_angle_rad) {
  require_positive(person_height_m, "person height_m");
  if (!(impact_angle_rad > 0.0 && impact_angle_rad <= 0.5 * kPi)) {
    throw InputError("impact angle must be in (0, pi/2] rad, got " +
                     format_exact(impact_angle_rad));
  }
  // h / tan(angle) written with cos/sin so that pi/2 gives 0 rather than h / 1.6e16.
  return person_height_m * std::cos(impact_angle_rad) / std::sin(impact_angle_rad);
}

double dla_stadium_area_m2(double span_m, double angle, const PersonSize& person) {
  require_positive(span_m, "DLA span_m");
  person.validate();
  const double d = glide_path_length_m(person.height_m, angle);
  const double w = span_m + 2.0 * person.radius_m;
  return 7.0 * (d * w + 0.25 * kPi * w * w);
}

RectangleArea dla_rectangle(double span_m, double angle, const PersonSize& person) {
  require_positive(span_m, "DLA span_m");
  person.validate();
  const double d = glide_path_length_m(person.height_m, angle);
  const double w = span_m + 2.0 * person.radius_m;
  RectangleArea r;
  r.length_m = kSqrt7 * (w + d);
  r.width_m = kSqrt7 * w;
  r.area_m2 = r.length_m * r.width_m;
  return r;
}

double exposed_area_001_m2(double uav_radius_m, double angle, const PersonSize& person) {
  require_positive(uav_radius_m, "001 exposed area uav_radius_m");
  person.validate();
  const double r = person.radius_m + uav_radius_m;
  return 2.0 * r * glide_path_length_m(person.height_m, angle) + kPi * r * r;
}

double exposed_area_002_m2(double wingspan_m, double length_m, double angle,
                           const PersonSize& person) {
  require_positive(wingspan_m, "002 exposed area wingspan_m");
  require_non_negative(length_m, "002 exposed area length_m");
  person.validate();
  return (wingspan_m + 2.0 * person.radius_m) *
         (length_m + glide_path_length_m(person.height_m, angle) + 2.0 * person.radius_m);
}

DlaStadiumArea::DlaStadiumArea(double span_m, const PersonSize& person)
    : span_m_(span_m), person_(person) {
  require_positive(span_m_, "DLA span_m");
  person_.validate();
}
double DlaStadiumArea::area_m2(double a) const {
  return dla_stadium_area_m2(span_m_, a, person_);
}

DlaRectangleArea::DlaRectangleArea(double span_m, const PersonSize& person)
    : span_m_(span_m), person_(person) {
  require_positive(span_m_, "DLA span_m");
  person_.validate();
}
double DlaRectangleArea::area_m2(double a) const {
  return dla_rectangle(span_m_, a, person_).area_m2;
}

ExposedArea001::ExposedArea001(double uav_radius_m, const PersonSize& person)
    : radius_m_(uav_radius_m), person_(person) {
  require_positive(radius_m_, "001 exposed area uav_radius_m");
  person_.validate();
}
double ExposedArea001::area_m2(double a) const {
  return exposed_area_001_m2(radius_m_, a, person_);
}

ExposedArea002::ExposedArea002(double wingspan_m, double length_m, const PersonSize& person)
    : wingspan_m_(wingspan_m), length_m_(length_m), person_(person) {
  require_positive(wingspan_m_, "002 exposed area wingspan_m");
  require_non_negative(length_m_, "002 exposed area length_m");
  person_.validate();
}
double ExposedArea002::area_m2(double a) const {
  return exposed_area_002_m2(wingspan_m_, length_m_, a, person_);
}

}  // namespace riskplan
