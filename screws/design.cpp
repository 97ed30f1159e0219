#include "screws/design.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/error.h"
#include "core/text_file.h"
#include "screws/blade_profile.h"

namespace screwdem {
namespace {

// the blade's end faces stay at least this far (m) inside the shaft's end caps
constexpr double kEndClearance = 1e-4;
// turns of one blade: far past any feeder (the study's screws have 8), and a
// bound on what a mesh or profile of the design allocates
constexpr double kMaxTurns = 1000;

// one thing wrong with a design, at the key of the design file that sets it
struct Problem {
  std::string key;  // full key path, e.g. "blade.pitches[1].segments[0].radius"
  std::string what;
};

std::string str(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string indexed(const std::string& base, std::size_t i) {
  return base + "[" + std::to_string(i) + "]";
}

void check_patterns(const ScrewDesign& d, std::vector<Problem>& out) {
  if (d.patterns.empty()) {
    out.push_back({"blade.pitches", "missing; give at least one [[blade.pitches]]"});
    return;
  }
  for (std::size_t i = 0; i < d.patterns.size(); ++i) {
    const auto& segs = d.patterns[i].segments;
    const std::string base = indexed("blade.pitches", i);
    if (segs.empty()) {
      out.push_back({base + ".segments", "empty; give at least one segment"});
      continue;
    }
    for (std::size_t j = 0; j < segs.size(); ++j) {
      const RadiusSegment& s = segs[j];
      const std::string key = indexed(base + ".segments", j);
      if (j == 0 && std::abs(s.from) > 1e-9)
        out.push_back({key + ".from",
                       "the first segment must start at 0 (turn fraction), got " + str(s.from)});
      if (j > 0 && std::abs(s.from - segs[j - 1].to) > 1e-9)
        out.push_back({key + ".from", "must equal the previous segment's 'to' (" +
                                          str(segs[j - 1].to) +
                                          "): segments cover the turn in order, without gaps"});
      if (!(s.to > s.from))
        out.push_back(
            {key + ".to", "must be greater than 'from' (" + str(s.from) + "), got " + str(s.to)});
      if (j + 1 == segs.size() && std::abs(s.to - 1) > 1e-9)
        out.push_back(
            {key + ".to", "the last segment must end at 1 (a whole turn), got " + str(s.to)});
      if (!(s.radius > d.shaft_radius()))
        out.push_back({key + ".radius",
                       str(s.radius) + " m is not above the shaft radius " + str(d.shaft_radius()) +
                           " m (shaft_diameter / 2): the blade tip must reach past the shaft"});
    }
  }
}

std::vector<Problem> design_problems(const ScrewDesign& d) {
  std::vector<Problem> out;
  // the frame
  if (std::abs(d.axis.norm() - 1) > 1e-9)
    out.push_back({"axis.direction", "must be a unit vector"});
  if (std::abs(d.zero_direction.norm() - 1) > 1e-9 || std::abs(d.zero_direction.dot(d.axis)) > 1e-9)
    out.push_back({"axis.zero_direction", "must be a unit vector normal to the axis"});
  // the shaft
  if (!(d.length > 0)) out.push_back({"length", "must be positive, got " + str(d.length)});
  if (!(d.shaft_diameter > 0))
    out.push_back({"shaft_diameter", "must be positive, got " + str(d.shaft_diameter)});
  if (d.flights < 1 || d.flights > 2)
    out.push_back({"flights", "must be 1 or 2, got " + std::to_string(d.flights)});
  // the pitch profile
  if (d.pitch.empty()) out.push_back({"pitch.value", "missing: give a pitch"});
  double min_pitch = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < d.pitch.size(); ++i) {
    const std::string key =
        d.pitch.size() == 1 ? "pitch.value" : indexed("pitch.profile", i) + ".pitch";
    if (!(d.pitch[i].pitch > 0))
      out.push_back({key, "must be positive, got " + str(d.pitch[i].pitch)});
    if (i > 0 && !(d.pitch[i].at > d.pitch[i - 1].at))
      out.push_back(
          {indexed("pitch.profile", i) + ".at",
           "must increase along the profile (previous point at " + str(d.pitch[i - 1].at) + ")"});
    min_pitch = std::min(min_pitch, d.pitch[i].pitch);
  }
  check_patterns(d, out);
  if (!out.empty()) return out;

  // the blade against the pitch and the shaft
  const double t = d.blade_thickness;
  if (!(t > 0))
    out.push_back({"blade.thickness", "must be positive, got " + str(t)});
  else if (!(t < min_pitch / d.flights))
    out.push_back({"blade.thickness", str(t) +
                                          " m is not less than the smallest pitch / flights (" +
                                          str(min_pitch / d.flights) +
                                          " m): neighbouring turns of the blade would overlap"});
  if (!(d.blade_turns > 0))
    out.push_back({"blade.turns", "must be positive, got " + str(d.blade_turns)});
  else if (d.blade_turns > kMaxTurns)
    out.push_back({"blade.turns", str(d.blade_turns) + " turns (the smallest pitch is " +
                                      str(min_pitch) + " m) is more than the " + str(kMaxTurns) +
                                      " a blade may have; check the pitch's units (m)"});
  if (d.blade_start < d.start + kEndClearance)
    out.push_back({"blade.start", str(d.blade_start) + " m: the blade must start at least " +
                                      str(kEndClearance) + " m inside the shaft, which starts at " +
                                      str(d.start) + " m"});
  if (!out.empty()) return out;
  const double end = axial_after_turns(d, d.blade_start + 0.5 * t, d.blade_turns) + 0.5 * t;
  if (end > d.end() - kEndClearance)
    out.push_back({"blade.turns", "the blade would end at " + str(end) + " m, past the shaft end " +
                                      str(d.end()) + " m less " + str(kEndClearance) +
                                      " m; shorten the blade or lengthen the shaft"});
  if (d.transition < 0 || d.transition > 0.5)
    out.push_back({"blade.transition", "must be in [0, 0.5] turn, got " + str(d.transition)});
  else if (const std::string p = transition_problem(d); !p.empty())
    out.push_back({"blade.transition", p});
  return out;
}

// the default zero direction: +y projected normal to the axis (+z for an axis along y)
Vec3 default_zero_direction(const Vec3& axis) {
  const Vec3 ref = std::abs(axis.y()) < 0.9 ? Vec3(0, 1, 0) : Vec3(0, 0, 1);
  return (ref - ref.dot(axis) * axis).normalized();
}

// report a problem at the line of its key, trying where the file could have set it
[[noreturn]] void fail_at(const std::vector<TomlTable>& tables, const Problem& p,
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
  const std::vector<Problem> problems = design_problems(d);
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

void validate_design(const ScrewDesign& design) {
  const std::vector<Problem> problems = design_problems(design);
  if (problems.empty()) return;
  std::string m = "design '" + design.name + "'";
  if (!design.source_file.empty()) m += " (" + design.source_file + ")";
  for (const Problem& p : problems) m += "\n  " + p.key + ": " + p.what;
  throw Error(m);
}

}  // namespace screwdem
