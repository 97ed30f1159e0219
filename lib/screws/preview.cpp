#include "screws/preview.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/gnuplot.h"
#include "screws/blade_profile.h"
#include "screws/screw_metrics.h"

namespace screwdem {
namespace {

namespace fs = std::filesystem;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kMm = 1e3;

using Curve = std::vector<std::pair<double, double>>;

// "x", "-z", ... for a world axis direction, or "" for any other
std::string axis_name(const Vec3& v) {
  static const char* names[] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    if (std::abs(v[i] - 1) < 1e-9) return names[i];
    if (std::abs(v[i] + 1) < 1e-9) return std::string("-") + names[i];
  }
  return "";
}

std::string label(const std::string& what, const Vec3& v) {
  const std::string n = axis_name(v);
  return n.empty() ? what + " (mm)" : what + ", " + n + " (mm)";
}

// blade sections (axial x radial rectangles, mm) where the blades pass body angle theta
std::vector<Curve> sections_at(const std::vector<BladeProfile>& blades, double theta, double sign) {
  std::vector<Curve> out;
  for (const BladeProfile& b : blades) {
    const double t = b.design.blade_thickness, rs = b.design.shaft_radius();
    double base = b.design.hand() * (theta - b.theta0);
    base -= kTwoPi * std::floor(base / kTwoPi);
    for (double phi = base; phi <= b.total_angle; phi += kTwoPi) {
      const double s = b.axial(phi), r = b.radius(phi);
      const double s0 = (s - 0.5 * t) * kMm, s1 = (s + 0.5 * t) * kMm;
      out.push_back({{s0, sign * rs * kMm},
                     {s1, sign * rs * kMm},
                     {s1, sign * r * kMm},
                     {s0, sign * r * kMm},
                     {s0, sign * rs * kMm}});
    }
  }
  return out;
}

bool same_pattern(const PitchPattern& a, const PitchPattern& b) {
  if (a.segments.size() != b.segments.size()) return false;
  for (std::size_t i = 0; i < a.segments.size(); ++i)
    if (a.segments[i].from != b.segments[i].from || a.segments[i].to != b.segments[i].to ||
        a.segments[i].radius != b.segments[i].radius)
      return false;
  return true;
}

// the tip round the axis (mm, in the zero / quarter directions) over turn n of flight 0
Curve turn_curve(const BladeProfile& b, int n) {
  const double a = kTwoPi * n, e = std::min(kTwoPi * (n + 1), b.total_angle);
  std::vector<std::pair<double, double>> pts;  // (phi, radius)
  const int samples = 720;
  for (int i = 0; i <= samples; ++i) {
    const double phi = a + (e - a) * i / samples;
    pts.push_back({phi, b.radius(phi)});
  }
  // sharp steps: both radii at the step angle
  for (double st : b.steps()) {
    if (st < a || st > e) continue;
    pts.push_back({st, b.radius_before(st)});
    pts.push_back({st + 1e-12, b.radius_after(st)});
  }
  std::stable_sort(pts.begin(), pts.end(), [](auto& p, auto& q) { return p.first < q.first; });
  Curve out;
  for (auto [phi, r] : pts) {
    const double th = b.body_angle(phi);
    out.push_back({r * std::cos(th) * kMm, r * std::sin(th) * kMm});
  }
  return out;
}

void write_block(std::ostream& out, const std::vector<Curve>& curves) {
  for (const Curve& c : curves) {
    for (auto [x, y] : c) out << x << " " << y << "\n";
    out << "\n";
  }
  out << "\n";  // two blank lines end a gnuplot index
}

std::string summary(const ScrewDesign& d) {
  std::ostringstream s;
  s.precision(4);
  s << "screw " << d.name;
  if (!d.description.empty()) s << ": " << d.description;
  s << "\npitch ";
  double lo = d.pitch.front().pitch, hi = lo;
  for (const PitchPoint& p : d.pitch) lo = std::min(lo, p.pitch), hi = std::max(hi, p.pitch);
  if (hi > lo)
    s << lo * kMm << " to " << hi * kMm << " mm";
  else
    s << lo * kMm << " mm";
  s << ", shaft " << d.shaft_diameter * kMm << " mm, blade " << d.blade_thickness * kMm
    << " mm thick, " << d.blade_turns << " turns, " << d.flights
    << (d.flights == 1 ? " flight, " : " flights, ")
    << (d.handedness == Handedness::right ? "right" : "left") << "-handed, blade area per pitch "
    << blade_area_per_pitch(d) * kMm * kMm << " mm²";
  return s.str();
}

}  // namespace

void write_preview_png(const ScrewDesign& design, const std::string& path,
                       const PreviewOptions& options) {
  validate_design(design);
  const std::vector<BladeProfile> blades = blade_profiles(design);
  const double rs = design.shaft_radius();

  // the data: shaft, blade sections above and below, one curve per distinct pattern
  std::vector<Curve> shaft{{{design.start * kMm, -rs * kMm},
                            {design.end() * kMm, -rs * kMm},
                            {design.end() * kMm, rs * kMm},
                            {design.start * kMm, rs * kMm},
                            {design.start * kMm, -rs * kMm}}};
  const std::vector<Curve> above = sections_at(blades, 0.5 * std::numbers::pi, 1.0);
  const std::vector<Curve> below = sections_at(blades, 1.5 * std::numbers::pi, -1.0);
  std::vector<std::pair<std::string, Curve>> turns;
  std::vector<std::size_t> shown;
  for (std::size_t n = 0; n < design.patterns.size() && kTwoPi * n < blades[0].total_angle; ++n) {
    bool seen = false;
    for (std::size_t j : shown) seen = seen || same_pattern(design.patterns[j], design.patterns[n]);
    if (seen) continue;
    shown.push_back(n);
    turns.push_back(
        {"pitch pattern " + std::to_string(n + 1) + " (turn " + std::to_string(n + 1) + ")",
         turn_curve(blades[0], static_cast<int>(n))});
  }
  Curve circle;
  for (int i = 0; i <= 360; ++i)
    circle.push_back(
        {rs * kMm * std::cos(kTwoPi * i / 360), rs * kMm * std::sin(kTwoPi * i / 360)});

  // the data
  std::ostringstream data;
  write_block(data, shaft);
  write_block(data, above);
  write_block(data, below);
  for (const auto& t : turns) write_block(data, {t.second});
  write_block(data, {circle});

  // the script
  double rmax = rs;
  for (const PitchPattern& p : design.patterns)
    for (const RadiusSegment& s : p.segments) rmax = std::max(rmax, s.radius);
  const double ylim = 1.2 * rmax * kMm;
  const std::string df = "$DATA";
  std::ostringstream gp;
  gp << "set terminal pngcairo size " << options.width << "," << options.height
     << " noenhanced font 'Sans,11'\n"
     << "set output " << gnuplot_quoted(path) << "\n"
     << "set multiplot title " << gnuplot_quoted(summary(design)) << "\n"
     << "set grid\nset key tmargin center horizontal\n"
     << "set origin 0,0\nset size noratio 0.66,0.9\n"
     << "set title "
     << gnuplot_quoted(
            "side view at rotation 0: section through the axis, blade tips above (+) and below (-)")
     << "\n"
     << "set xlabel " << gnuplot_quoted(label("along the axis", design.axis)) << "\n"
     << "set ylabel " << gnuplot_quoted(label("height across the axis", design.quarter_direction())) << "\n"
     << "set xrange [" << design.start * kMm - 5 << ":" << design.end() * kMm + 5 << "]\n"
     << "set yrange [" << -ylim << ":" << ylim << "]\n"
     << "plot " << df << " index 0 with filledcurves closed fc rgb '#b0b0b0' title 'shaft'";
  if (!above.empty())
    gp << ", '' index 1 with filledcurves closed fc rgb '#1f77b4' title 'blade above the axis'";
  if (!below.empty())
    gp << ", '' index 2 with filledcurves closed fc rgb '#d62728' title 'blade below the axis'";
  gp << "\n"
     << "set origin 0.66,0\nset size ratio -1 0.34,0.9\n"
     << "set title " << gnuplot_quoted("cross-section seen from +axis: blade tip radius round the turn")
     << "\n"
     << "set xlabel " << gnuplot_quoted(label("theta = 0", design.zero_direction)) << "\n"
     << "set ylabel " << gnuplot_quoted(label("theta = 90 deg", design.quarter_direction())) << "\n"
     << "set xrange [" << -ylim << ":" << ylim << "]\n"
     << "set key bmargin center vertical\n"
     << "plot " << df << " index " << 3 + turns.size()
     << " with filledcurves closed fc rgb '#b0b0b0' title 'shaft'";
  for (std::size_t i = 0; i < turns.size(); ++i)
    gp << ", '' index " << 3 + i << " with lines lw 2 title " << gnuplot_quoted(turns[i].first);
  gp << "\nunset multiplot\nset output\n";
  run_gnuplot(gp.str(), data.str(), path, "the screw preview");
}

}  // namespace screwdem
