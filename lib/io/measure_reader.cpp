#include "io/measure_reader.h"

#include <cstdio>

#include "core/error.h"

namespace screwdem {

MeasureSpec read_measure_spec(TomlTable& t, const ScrewExtent& screw) {
  MeasureSpec m;
  m.flowrate_window = t.number("flowrate_window", m.flowrate_window, Range::positive());
  m.steady_after = t.number("steady_after", m.steady_after, Range::non_negative());
  m.arch_time = t.number("arch_time", m.arch_time, Range::positive());
  m.arch_fraction = t.number("arch_fraction", m.arch_fraction, Range::between(0, 1));
  m.drive_torque = t.boolean("drive_torque", false);
  if (t.has("boxes")) {
    for (const std::string& name : t.strings("boxes")) {
      try {
        m.boxes.push_back(study_box(name));
      } catch (const Error& e) {
        t.fail("boxes", e.what());
      }
    }
  }
  for (TomlTable& b : t.tables("box")) {
    MeasureBox box;
    box.name = b.text("name");
    // each box is a series column, force_NAME
    if (box.name.empty() || box.name.find_first_of("/\\ .") != std::string::npos)
      b.fail("name", "expected a name of letters, digits, '_' and '-' (the series force_" +
                         box.name + "), got \"" + box.name + "\"");
    for (const MeasureBox& other : m.boxes)
      if (other.name == box.name)
        b.fail("name", "a second box named \"" + box.name + "\" (each is the series force_" +
                           box.name + ")");
    const Vec3 lo = b.vec3("min"), hi = b.vec3("max");
    if (!((hi - lo).array() > 0).all()) b.fail("max", "expected max > min on every axis (m)");
    box.box = Aabb::from(lo, hi);
    b.finish();
    m.boxes.push_back(box);
  }
  if (t.has("blade_tips")) m.blade_tips = t.numbers("blade_tips");
  for (std::size_t k = 0; screw.present && k < m.blade_tips.size(); ++k) {
    const double x = m.blade_tips[k];
    if (x >= screw.lo && x <= screw.hi) continue;
    // past an end the nearest crossing is the end's, which would be
    // reported as the tip there
    char why[256];
    std::snprintf(why, sizeof why,
                  "entry %zu, x = %g m, lies past the screw, which spans x = %g to %g m",
                  k + 1, x, screw.lo, screw.hi);
    t.fail("blade_tips", why);
  }
  if (t.has("force_network")) {
    TomlTable f = t.table("force_network");
    m.force_network.enabled = true;
    const std::string axis = f.text("normal", "y", {"x", "y", "z"});
    m.force_network.axis = axis == "x" ? 0 : (axis == "y" ? 1 : 2);
    m.force_network.lo = f.number("min", m.force_network.lo);
    m.force_network.hi = f.number("max", m.force_network.hi);
    if (!(m.force_network.lo < m.force_network.hi)) f.fail("max", "expected max > min (m)");
    m.force_network.interval = f.number("interval", m.force_network.interval, Range::positive());
    f.finish();
  }
  if (t.has("velocity_field")) {
    TomlTable v = t.table("velocity_field");
    m.velocity_field.enabled = true;
    m.velocity_field.cell = v.number("cell", m.velocity_field.cell, Range::positive());
    v.finish();
  }
  t.finish();
  return m;
}

}  // namespace screwdem
