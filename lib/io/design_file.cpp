#include "io/design_file.h"

#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/text_file.h"
#include "screws/blade_profile.h"

namespace screwdem {
namespace {

std::string str(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// report a problem at the line of its key, trying where the file could have set it
[[noreturn]] void fail_at(const std::vector<TomlTable>& tables, const DesignProblem& p,
                          const std::string& file) {
  std::vector<std::string> candidates{p.key};
  const std::string seg0 = ".segments[0].radius";
  if (p.key.size() > seg0.size() && p.key.ends_with(seg0))
    candidates.push_back(p.key.substr(0, p.key.size() - seg0.size()) + ".radius");
  if (p.key == "blade.turns") candidates.push_back("blade.end");
  if (p.key == "pitch.profile[0].pitch") candidates.push_back("pitch.value");
  for (const std::string& key : candidates) {
    const std::string leaf = key.substr(key.rfind('.') + 1);
    for (const TomlTable& t : tables)
      if (t.key_path(leaf) == key && t.has(leaf)) t.fail(leaf, p.what);
  }
  throw Error(file + ": " + p.key + ": " + p.what);
}

void read_pitch(TomlTable& pt, ScrewDesign& d, std::vector<TomlTable>& seen) {
  if (pt.has("value") && pt.has("profile"))
    pt.fail("profile", "give either pitch.value (constant) or pitch.profile (variable), not both");
  if (pt.has("profile")) {
    d.pitch.clear();
    for (TomlTable& p : pt.tables("profile")) {
      d.pitch.push_back({p.number("at"), p.number("pitch", Range::positive())});
      p.finish();
      seen.push_back(p);
    }
    if (d.pitch.empty()) pt.fail("profile", "needs at least one point {at = ..., pitch = ...}");
  } else {
    d.pitch = {{0.0, pt.number("value", 0.036, Range::positive())}};
  }
  pt.finish();
}

void read_blade(TomlTable& bl, ScrewDesign& d, std::vector<TomlTable>& seen) {
  d.blade_thickness = bl.number("thickness", 0.002, Range::positive());
  d.blade_start = bl.number("start", d.start + 0.001);
  d.transition = bl.number("transition", 0.0, Range::between(0, 0.5));
  const double t = d.blade_thickness;
  if (bl.has("turns") && bl.has("end"))
    bl.fail("end", "give either blade.turns or blade.end, not both");
  if (bl.has("turns")) {
    d.blade_turns = bl.number("turns", Range::positive());
  } else {
    const double end = bl.number("end", d.end() - 0.001);
    if (!(end - d.blade_start > t))
      bl.fail("end", "must lie more than the blade thickness (" + str(t) +
                         " m) past blade.start (" + str(d.blade_start) + " m)");
    d.blade_turns = turns_between(d, d.blade_start + 0.5 * t, end - 0.5 * t);
  }

  // the radius patterns, one per pitch
  d.patterns.clear();
  std::vector<TomlTable> pitches = bl.tables("pitches");
  if (pitches.empty())
    bl.fail("pitches",
            "missing; give at least one [[blade.pitches]] with radius = R or segments = [...]");
  for (TomlTable& p : pitches) {
    PitchPattern pat;
    if (p.has("radius") && p.has("segments"))
      p.fail("segments", "give either radius (all round) or segments, not both");
    if (p.has("radius") || !p.has("segments")) {
      pat.segments = {{0.0, 1.0, p.number("radius", Range::positive())}};
    } else {
      for (TomlTable& s : p.tables("segments")) {
        pat.segments.push_back({s.number("from", Range::between(0, 1)),
                                s.number("to", Range::between(0, 1)),
                                s.number("radius", Range::positive())});
        s.finish();
        seen.push_back(s);
      }
    }
    p.finish();
    seen.push_back(p);
    d.patterns.push_back(pat);
  }
  bl.finish();
}

}  // namespace

ScrewDesign read_design(TomlTable& t) {
  ScrewDesign d;
  std::vector<TomlTable> seen{t};
  d.source_file = t.file();
  d.name = t.text("name");
  d.description = t.text("description", "");
  d.start = t.number("start", -0.150);
  d.length = t.number("length", 0.300, Range::positive());
  d.shaft_diameter = t.number("shaft_diameter", 0.012, Range::positive());
  d.flights = static_cast<int>(t.integer("flights", 1, 1, 2));
  d.handedness = t.text("handedness", "right", {"right", "left"}) == "right" ? Handedness::right
                                                                             : Handedness::left;

  // the axis frame
  TomlTable ax = t.table("axis");
  d.origin = ax.vec3("origin", Vec3(0, 0, 0));
  const Vec3 dir = ax.vec3("direction", Vec3(1, 0, 0));
  if (!(dir.norm() > 1e-12)) ax.fail("direction", "must not be zero");
  d.axis = dir.normalized();
  const Vec3 z = ax.vec3("zero_direction", default_zero_direction(d.axis));
  const Vec3 zn = z - z.dot(d.axis) * d.axis;
  if (!(zn.norm() > 1e-6 * z.norm()))
    ax.fail("zero_direction",
            "is parallel to the axis; give a direction normal to it (body angle 0)");
  d.zero_direction = zn.normalized();
  ax.finish();
  seen.push_back(ax);

  TomlTable pt = t.table("pitch");
  read_pitch(pt, d, seen);
  seen.push_back(pt);
  TomlTable bl = t.table("blade");
  read_blade(bl, d, seen);
  seen.push_back(bl);
  t.finish();

  // cross-checks, reported at the key that sets the value
  const std::vector<DesignProblem> problems = design_problems(d);
  if (!problems.empty()) fail_at(seen, problems.front(), d.source_file);
  return d;
}

ScrewDesign read_design_text(std::string_view text, const std::string& file) {
  toml::table table = parse_toml(text, file);
  TomlTable t(table, file, "");
  return read_design(t);
}

ScrewDesign read_design_file(const std::string& path) {
  return read_design_text(read_text_file(path, "a design file"), path);
}

}  // namespace screwdem
