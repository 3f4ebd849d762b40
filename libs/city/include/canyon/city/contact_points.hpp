#pragma once
// Contact points (the paper's Algorithm 1): for a cell at layer elevation z with positioning
// error radius r, the number of buildings standing at that elevation (base <= z < top) whose
// walls come within r of the cell. A drone flying there with a fix off by up to r could touch
// each of them. A building is a source feature: the parts of one (the polygons of a
// multi-polygon, the columns of a decomposed LoD2 solid) count once.
//
// Exact method: the distance from the cell to each building's footprint boundary (outer ring and
// holes), compared with r by CGAL's filtered exact predicate (no rounding in the comparison).
// Sampled-corner method (the paper's variant, kept for comparison): a building counts when one
// of its footprint corners is within r; it misses walls that pass close between two far corners.
//
// Immutable after construction: count() is thread-safe.

#include <memory>
#include <vector>

#include "canyon/city/city_model.hpp"
#include "canyon/core/choices.hpp"

namespace canyon::city {

enum class ContactMethod { ExactWalls, SampledCorners };
inline constexpr std::array<Choice<ContactMethod>, 2> kContactMethods{{
    {ContactMethod::ExactWalls, "exact"},
    {ContactMethod::SampledCorners, "corners"},  // the paper's sampled-corner variant
}};
const char* to_string(ContactMethod m);
// Throws std::invalid_argument listing the choices.
ContactMethod contact_method_from_string(const std::string& s);

class ContactPointIndex {
 public:
  // Walls of the buildings of `model` standing at elevation `z`, bucketed on a uniform grid.
  ContactPointIndex(const CityModel& model, double z, double bucket_m = 16.0);
  ~ContactPointIndex();
  ContactPointIndex(ContactPointIndex&&) noexcept;

  // Buildings within distance r (closed) of (x, y) by `method`. r < 0 gives 0.
  int count(double x, double y, double r, ContactMethod method) const;

  std::size_t buildings() const;  // building parts standing at z

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace canyon::city
