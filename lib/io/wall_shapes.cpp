#include "io/wall_shapes.h"

#include <cmath>

#include "core/error.h"
#include "geometry/analytic_shapes.h"

namespace screwdem {
namespace {

std::vector<std::shared_ptr<const Shape>> one(std::shared_ptr<const Shape> s,
                                              std::vector<std::string>& names, const char* name) {
  names.push_back(name);
  return {std::move(s)};
}

}  // namespace

std::vector<std::shared_ptr<const Shape>> read_wall_shape(TomlTable& w, const std::string& folder,
                                                          std::vector<std::string>& names) {
  (void)folder;
  const std::string shape =
      w.text("shape", {"plane", "box", "cylinder", "trough", "solid_cylinder"});
  try {
    if (shape == "plane") {
      const Vec3 point = w.vec3("point");
      const Vec3 normal = w.vec3("normal");
      return one(std::make_shared<HalfSpace>(point, normal), names, "plane");
    }
    if (shape == "box") {
      BoxContainerSpec b;
      b.lo = w.vec3("min");
      b.hi = w.vec3("max");
      b.open_top = w.boolean("open_top", true);
      if (w.has("floor_slot")) {
        TomlTable slot = w.table("floor_slot");
        const std::vector<double> x = slot.numbers("x"), y = slot.numbers("y");
        if (x.size() != 2 || y.size() != 2 || !(x[0] < x[1]) || !(y[0] < y[1]))
          slot.fail("x", "expected x = [x0, x1] and y = [y0, y1] with x0 < x1, y0 < y1 (m)");
        b.floor_hole = RectangleHole{x[0] - b.lo.x(), x[1] - b.lo.x(), y[0] - b.lo.y(), y[1] - b.lo.y()};
        slot.finish();
      }
      auto parts = make_box_container(b);
      const std::size_t first = names.size();
      for (const char* n : {"floor", "side_x_min", "side_x_max", "side_y_min", "side_y_max", "lid"})
        names.push_back(n);
      names.resize(first + parts.size());
      return parts;
    }
    const Vec3 start = w.vec3("start");
    const Vec3 end = w.vec3("end");
    const double radius = w.number("radius", Range::positive());
    if (shape == "cylinder")
      return one(std::make_shared<CylinderShell>(start, end, radius, Vec3::UnitZ(), M_PI), names,
                 "tube");
    if (shape == "trough") {
      // the shell is the half opposite the opening
      const Vec3 opening = w.vec3("opening", Vec3::UnitZ());
      const double half = w.number("half_angle", M_PI / 2, Range::between(1e-3, M_PI));
      return one(std::make_shared<CylinderShell>(start, end, radius, Vec3(-opening), half), names,
                 "trough");
    }
    return one(std::make_shared<SolidCylinder>(start, end, radius), names, "solid");
  } catch (const Error& e) {
    const std::string what = e.what();
    if (what.rfind(w.file(), 0) == 0) throw;  // already names the file
    w.fail("shape", what);
  }
}

}  // namespace screwdem
