#include "screws/design.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/error.h"
#include "screws/blade_profile.h"

namespace screwdem {
namespace {

// the blade's end faces stay at least this far (m) inside the shaft's end caps
constexpr double kEndClearance = 1e-4;
// turns of one blade: far past any feeder (the study's screws have 8), and a
// bound on what a mesh or profile of the design allocates
constexpr double kMaxTurns = 1000;

std::string str(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string indexed(const std::string& base, std::size_t i) {
  return base + "[" + std::to_string(i) + "]";
}

void check_patterns(const ScrewDesign& d, std::vector<DesignProblem>& out) {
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

}  // namespace

std::vector<DesignProblem> design_problems(const ScrewDesign& d) {
  std::vector<DesignProblem> out;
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

Vec3 default_zero_direction(const Vec3& axis) {
  const Vec3 ref = std::abs(axis.y()) < 0.9 ? Vec3(0, 1, 0) : Vec3(0, 0, 1);
  return (ref - ref.dot(axis) * axis).normalized();
}

void validate_design(const ScrewDesign& design) {
  const std::vector<DesignProblem> problems = design_problems(design);
  if (problems.empty()) return;
  std::string m = "design '" + design.name + "'";
  if (!design.source_file.empty()) m += " (" + design.source_file + ")";
  for (const DesignProblem& p : problems) m += "\n  " + p.key + ": " + p.what;
  throw Error(m);
}

}  // namespace screwdem
