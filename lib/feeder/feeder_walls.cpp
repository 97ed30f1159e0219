#include "feeder/feeder_walls.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>

#include "core/error.h"
#include "screws/blade_mesh.h"

namespace screwdem {
namespace {

using Chain = std::vector<Vec3>;

// a length or height in a message
std::string number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

double signed_volume(const TriangleMesh& m) {
  double v = 0;
  for (std::size_t t = 0; t < m.size(); ++t)
    v += m.corner(t, 0).dot(m.corner(t, 1).cross(m.corner(t, 2)));
  return v / 6.0;
}

// counter-clockwise seen from outside: flip every triangle of a solid built inside out
void orient_outward(TriangleMesh& m) {
  if (signed_volume(m) < 0)
    for (auto& t : m.triangles) std::swap(t[1], t[2]);
}

void add_quad(TriangleMesh& m, std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
  m.triangles.push_back({a, b, c});
  m.triangles.push_back({a, c, d});
}

// LIGGGHTS refuses a wall with a triangle whose smallest angle is under
// about 0.26 degrees ("lower than the specified curvature") and warns under
// 0.5. The thin slabs below would have such slivers along their long edges,
// so each is cut into pieces no longer than this many times its shortest
// edge (angles of about 1.4 degrees or more).
constexpr double kMaxAspect = 40;

using UvChain = std::vector<std::array<double, 2>>;

// A closed solid between a front and a back cap. Each cap is a stack of
// strips between chains of the same n points (chain j to chain j + 1, in
// quads (c_j[i], c_j[i + 1], c_j+1[i + 1], c_j+1[i])). Its outline runs along
// the first chain, up the last points of the chains between, back along the
// last chain and down their first points. The two outlines are joined point
// for point by side quads, in `side_steps` equal steps from front to back.
TriangleMesh layered_solid(const std::vector<Chain>& front, const std::vector<Chain>& back,
                           int side_steps) {
  const std::size_t layers = front.size(), n = front.front().size();
  const auto at = [n](std::size_t j, std::size_t i) {
    return static_cast<std::uint32_t>(j * n + i);
  };
  std::vector<std::uint32_t> outline;
  for (std::size_t i = 0; i < n; ++i) outline.push_back(at(0, i));
  for (std::size_t j = 1; j + 1 < layers; ++j) outline.push_back(at(j, n - 1));
  for (std::size_t i = n; i-- > 0;) outline.push_back(at(layers - 1, i));
  for (std::size_t j = layers - 1; j-- > 1;) outline.push_back(at(j, 0));

  TriangleMesh m;
  for (const Chain& c : front) m.vertices.insert(m.vertices.end(), c.begin(), c.end());
  const auto k = static_cast<std::uint32_t>(m.vertices.size());
  for (const Chain& c : back) m.vertices.insert(m.vertices.end(), c.begin(), c.end());
  for (std::size_t j = 0; j + 1 < layers; ++j)
    for (std::size_t i = 0; i + 1 < n; ++i) {
      add_quad(m, at(j, i), at(j, i + 1), at(j + 1, i + 1), at(j + 1, i));  // front cap
      add_quad(m, k + at(j, i), k + at(j + 1, i), k + at(j + 1, i + 1),
               k + at(j, i + 1));  // back cap, against it
    }
  // the sides: rings of the outline from the front's to the back's
  const std::size_t ring = outline.size();
  std::vector<std::uint32_t> from(outline), to(ring);
  for (int step = 1; step <= side_steps; ++step) {
    for (std::size_t q = 0; q < ring; ++q) {
      if (step == side_steps) {
        to[q] = k + outline[q];
        continue;
      }
      const Vec3 a = m.vertices[outline[q]], b = m.vertices[k + outline[q]];
      to[q] = static_cast<std::uint32_t>(m.vertices.size());
      m.vertices.push_back(a + (b - a) * (static_cast<double>(step) / side_steps));
    }
    for (std::size_t q = 0; q < ring; ++q) {
      const std::size_t r = (q + 1) % ring;
      add_quad(m, from[r], from[q], to[q], to[r]);
    }
    from = to;
  }
  orient_outward(m);
  return m;
}

// the most pieces an edge is cut into: more means a wall far too thin for
// its size, and millions of triangles
constexpr int kMostPieces = 4096;

// how many pieces of at most `longest` a length needs
int pieces(double length, double longest) {
  const double n = std::ceil(length / longest);
  if (!(n <= kMostPieces))
    throw Error("wall thickness: an edge of " + number(length) + " m would need " +
                (std::isfinite(n) ? std::to_string(static_cast<long long>(n)) : "infinitely many") +
                " pieces of at most " + number(longest) +
                " m; give a thicker wall (--wall-thickness) for a bin this size");
  return std::max(1, static_cast<int>(n));
}

double distance(const std::array<double, 2>& a, const std::array<double, 2>& b) {
  return std::hypot(b[0] - a[0], b[1] - a[1]);
}

std::array<double, 2> between(const std::array<double, 2>& a, const std::array<double, 2>& b,
                              double f) {
  return {a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f};
}

// The cross-section between `bottom` and `top` (chains of equal length) as
// layers of chains with no segment longer than `longest`: each segment cut
// into equal pieces, as many on both chains, and chains between the two
// where they lie farther apart.
std::vector<UvChain> layers_between(const UvChain& bottom, const UvChain& top, double longest) {
  UvChain b{bottom.front()}, t{top.front()};
  for (std::size_t i = 0; i + 1 < bottom.size(); ++i) {
    const double d = std::max(distance(bottom[i], bottom[i + 1]), distance(top[i], top[i + 1]));
    const int cut = pieces(d, longest);
    for (int k = 1; k <= cut; ++k) {
      b.push_back(between(bottom[i], bottom[i + 1], static_cast<double>(k) / cut));
      t.push_back(between(top[i], top[i + 1], static_cast<double>(k) / cut));
    }
  }
  double apart = 0;
  for (std::size_t i = 0; i < b.size(); ++i) apart = std::max(apart, distance(b[i], t[i]));
  const int count = pieces(apart, longest);
  std::vector<UvChain> layers;
  for (int j = 0; j <= count; ++j) {
    UvChain c;
    for (std::size_t i = 0; i < b.size(); ++i)
      c.push_back(between(b[i], t[i], static_cast<double>(j) / count));
    layers.push_back(c);
  }
  return layers;
}

// the shortest edge a prism of this cross-section and length would have
double shortest_edge(const UvChain& bottom, const UvChain& top, double length) {
  double e = length;
  for (std::size_t i = 0; i < bottom.size(); ++i) {
    e = std::min(e, distance(bottom[i], top[i]));
    if (i + 1 < bottom.size())
      e = std::min({e, distance(bottom[i], bottom[i + 1]), distance(top[i], top[i + 1])});
  }
  return e;
}

// the same cross-section (chains of (u, v) points) swept from s0 to s1, cut
// so that no triangle is a sliver (kMaxAspect)
TriangleMesh prism(const std::function<Vec3(double s, double u, double v)>& at, double s0,
                   double s1, const UvChain& bottom, const UvChain& top) {
  const double length = std::abs(s1 - s0);
  // a zero edge (a point where the chains meet) sets no scale: no cut then
  const double shortest = shortest_edge(bottom, top, length);
  const double longest =
      shortest > 0 ? kMaxAspect * shortest : std::numeric_limits<double>::infinity();
  const std::vector<UvChain> layers = layers_between(bottom, top, longest);
  auto chains = [&](double s) {
    std::vector<Chain> cs;
    for (const UvChain& uv : layers) {
      Chain c;
      for (const auto& p : uv) c.push_back(at(s, p[0], p[1]));
      cs.push_back(c);
    }
    return cs;
  };
  const int steps = pieces(length, longest);
  return layered_solid(chains(s0), chains(s1), steps);
}

// a closed profile (x, r) turned about the x axis in `segments` steps, its
// long sides cut so that no triangle is a sliver (kMaxAspect)
TriangleMesh revolve_x(const UvChain& outline, int segments) {
  double shortest = 2 * M_PI / segments * outline.front()[1];
  for (std::size_t j = 0; j < outline.size(); ++j) {
    shortest = std::min(shortest, 2 * M_PI / segments * outline[j][1]);
    shortest = std::min(shortest, distance(outline[j], outline[(j + 1) % outline.size()]));
  }
  const double longest =
      shortest > 0 ? kMaxAspect * shortest : std::numeric_limits<double>::infinity();
  UvChain profile;
  for (std::size_t j = 0; j < outline.size(); ++j) {
    const auto& a = outline[j];
    const auto& b = outline[(j + 1) % outline.size()];
    const int cut = pieces(distance(a, b), longest);
    for (int k = 0; k < cut; ++k) profile.push_back(between(a, b, static_cast<double>(k) / cut));
  }
  TriangleMesh m;
  const auto np = static_cast<std::uint32_t>(profile.size());
  for (int k = 0; k < segments; ++k) {
    const double phi = 2 * M_PI * k / segments;
    for (const auto& p : profile)
      m.vertices.emplace_back(p[0], p[1] * std::cos(phi), p[1] * std::sin(phi));
  }
  const auto id = [np, segments](std::uint32_t j, int k) {
    return static_cast<std::uint32_t>((k % segments) * static_cast<int>(np)) + j % np;
  };
  for (int k = 0; k < segments; ++k)
    for (std::uint32_t j = 0; j < np; ++j)
      add_quad(m, id(j, k), id(j + 1, k), id(j + 1, k + 1), id(j, k + 1));
  orient_outward(m);
  return m;
}

void append(TriangleMesh& to, const TriangleMesh& from) {
  const auto offset = static_cast<std::uint32_t>(to.vertices.size());
  to.vertices.insert(to.vertices.end(), from.vertices.begin(), from.vertices.end());
  for (auto t : from.triangles)
    to.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
}

// the lengths every wall of the export is made of
struct WallFrame {
  double L = 0, W = 0, H = 0, hf = 0;  // bin length, width, height; floor height
  double rc = 0, xe = 0;               // casing radius, casing length (the outlet's x)
  double t = 0;                        // slab thickness
  double zb = 0, yw = 0;               // the trough's bottom; the bin's outer half width
  int half = 0;                        // facets per half turn
};

WallFrame wall_frame(const FeederDimensions& d, double thickness, int facets_per_turn) {
  WallFrame w;
  w.L = d.bin_length, w.W = d.bin_width, w.H = d.bin_height, w.hf = d.floor_height;
  w.rc = d.casing_radius, w.xe = d.casing_length, w.t = thickness;
  w.zb = d.trough_bottom, w.yw = d.bin_width / 2 + thickness;
  if (!(w.t > 0) || w.t >= 0.5 * w.rc || w.t >= w.xe || w.t >= w.W / 2 - w.rc)
    throw Error("wall thickness " + number(w.t) +
                " m: it must be positive and smaller than half the casing radius, " +
                "the casing length and the bin's margin beside the casing");
  if (facets_per_turn < 8 || facets_per_turn % 2 != 0)
    throw Error("facets per turn " + std::to_string(facets_per_turn) +
                ": give an even number, 8 or more");
  w.half = facets_per_turn / 2;
  return w;
}

Vec3 x_prism(double x, double y, double z) { return Vec3(x, y, z); }
Vec3 y_prism(double y, double x, double z) { return Vec3(x, y, z); }

// the floor either side of the slot, chamfered down and out at the slot's edge
TriangleMesh floor_mesh(const WallFrame& w) {
  TriangleMesh m;
  append(m, prism(x_prism, -w.L - w.t, 0, {{w.rc + w.t, w.hf - w.t}, {w.yw, w.hf - w.t}},
                  {{w.rc, w.hf}, {w.yw, w.hf}}));
  append(m, prism(x_prism, -w.L - w.t, 0, {{-w.yw, w.hf - w.t}, {-w.rc - w.t, w.hf - w.t}},
                  {{-w.yw, w.hf}, {-w.rc, w.hf}}));
  return m;
}

// the front wall from the axis up with the tube's upper half open, whatever
// the floor's height, as the simulation's (build_feeder.cpp, make_bin): with
// a floor above the axis the trough's straight sides rise above the tube,
// and a wall from the floor up left the trough open into the space outside
// the tube. The opening widens at 45 degrees through the slab: the half
// circle, joined to the wall's outline by rays from the axis (strips from
// the circle straight up would be too thin near the axis for LIGGGHTS,
// which aborts on slivers); the two rays nearest the top corners are moved
// onto them, the same two in both caps
TriangleMesh front_wall_mesh(const WallFrame& w) {
  const double H = w.H, rc = w.rc, t = w.t, yw = w.yw;
  const int half = w.half;
  const double corner_l = std::atan2(H, -yw), corner_r = std::atan2(H, yw);
  // the rays' angles about the axis, from -y over the top to +y
  std::vector<double> front_phi(half + 1);
  for (int k = 0; k <= half; ++k) front_phi[k] = M_PI - M_PI * k / half;
  // the corners must lie inside the fan, a ray or more from its ends
  if (!(corner_r > front_phi[half - 1] && corner_l < front_phi[1]))
    throw Error("bin height " + number(H) + " m against a width of " + number(2 * yw) +
                " m: the front wall is too low for the LIGGGHTS export's rays (give more "
                "facets per turn or a taller bin)");
  const auto nearest = [&front_phi](double a, int lo, int hi) {
    int best = lo;
    for (int k = lo; k <= hi; ++k)
      if (std::abs(front_phi[k] - a) < std::abs(front_phi[best] - a)) best = k;
    return best;
  };
  const int kl = nearest(corner_l, 1, half - 2);
  const int kr = nearest(corner_r, kl + 1, half - 1);
  auto rays = [&](double x, double r, Chain& bottom, Chain& top) {
    std::vector<double> phi = front_phi;
    phi[kl] = corner_l;
    phi[kr] = corner_r;
    for (int k = 0; k <= half; ++k) {
      const double c = std::cos(phi[k]), sn = std::sin(phi[k]);
      bottom.emplace_back(x, r * c, r * sn);
      if (k == 0 || k == half)
        top.emplace_back(x, k == 0 ? -yw : yw, 0.0);
      else if (k == kl || k == kr)
        top.emplace_back(x, k == kl ? -yw : yw, H);
      else if (k < kl || k > kr)
        top.emplace_back(x, std::copysign(yw, c), yw * sn / std::abs(c));  // on a side
      else
        top.emplace_back(x, H * c / sn, H);  // on the top edge
    }
  };
  Chain fb, ft, bb, bt;
  rays(0.0, rc, fb, ft);
  rays(t, rc + t, bb, bt);
  const double spacing = M_PI / half;  // between the rays, rad
  // where rays meet the sides at a grazing angle, the outline between two
  // of them is long against the slab's thickness: points between them
  // there, on every ring (on the circle they fall on its chords)
  std::vector<int> between_rays(fb.size() - 1);
  int most_between = 1;
  for (std::size_t k = 0; k + 1 < fb.size(); ++k) {
    const double d = std::max((ft[k + 1] - ft[k]).norm(), (bt[k + 1] - bt[k]).norm());
    between_rays[k] = pieces(d, kMaxAspect * t);
    most_between = std::max(most_between, between_rays[k]);
  }
  // rings between circle and outline, spaced geometrically along each ray
  // so that a strip is at most kMaxAspect times as long as it is wide (a
  // moved ray may sit half a spacing from its neighbour)
  const auto ratio = [](const Vec3& inner, const Vec3& outer) {
    return std::hypot(outer.y(), outer.z()) / std::hypot(inner.y(), inner.z());
  };
  double widest = 1;
  for (std::size_t k = 0; k < fb.size(); ++k)
    widest = std::max({widest, ratio(fb[k], ft[k]), ratio(bb[k], bt[k])});
  const int rings =
      std::max(1, static_cast<int>(std::ceil(
                      std::log(widest) / std::log1p(kMaxAspect * spacing / (2 * most_between)))));
  if (rings > kMostPieces) throw Error("bin_front: " + std::to_string(rings) + " rings");
  auto cap = [&](const Chain& inner, const Chain& outer) {
    std::vector<Chain> layers(static_cast<std::size_t>(rings) + 1);
    for (std::size_t k = 0; k < inner.size(); ++k) {
      const double q = ratio(inner[k], outer[k]);
      for (int j = 0; j <= rings; ++j) {
        const double along = static_cast<double>(j) / rings;
        const double frac = j == rings      ? 1.0
                            : q - 1 < 1e-12 ? along
                                            : (std::pow(q, along) - 1) / (q - 1);
        layers[static_cast<std::size_t>(j)].push_back(inner[k] + (outer[k] - inner[k]) * frac);
      }
    }
    for (Chain& layer : layers) {
      Chain fine{layer.front()};
      for (std::size_t k = 0; k + 1 < layer.size(); ++k)
        for (int p = 1; p <= between_rays[k]; ++p)
          fine.push_back(layer[k] +
                         (layer[k + 1] - layer[k]) * (static_cast<double>(p) / between_rays[k]));
      layer = fine;
    }
    return layers;
  };
  return layered_solid(cap(fb, ft), cap(bb, bt), 1);
}

// the bin: floor, back wall (down past the trough's bottom, behind every wall
// it meets), front wall, the sides past back and front and below the floor,
// and the trough's straight sides up to the floor, chamfered under its slot edge
void add_bin(const WallFrame& w, int bin, std::vector<ExportedMesh>& out) {
  const double L = w.L, W = w.W, H = w.H, hf = w.hf, rc = w.rc, t = w.t, yw = w.yw;
  out.push_back({"bin_floor", bin, floor_mesh(w)});
  out.push_back({"bin_back", bin,
                 prism(x_prism, -L - t, -L, {{-yw, w.zb - t}, {yw, w.zb - t}}, {{-yw, H}, {yw, H}})});
  out.push_back({"bin_front", bin, front_wall_mesh(w)});
  out.push_back(
      {"bin_side_y_min", bin,
       prism(y_prism, -yw, -W / 2, {{-L - t, hf - t}, {t, hf - t}}, {{-L - t, H}, {t, H}})});
  out.push_back(
      {"bin_side_y_max", bin,
       prism(y_prism, W / 2, yw, {{-L - t, hf - t}, {t, hf - t}}, {{-L - t, H}, {t, H}})});
  if (hf > 0) {
    const double c = std::min(t, 0.5 * hf);
    out.push_back(
        {"bin_trough_side_y_min", bin,
         prism(x_prism, -L - t, 0, {{-rc - t, 0}, {-rc, 0}}, {{-rc - t, hf - c}, {-rc, hf}})});
    out.push_back(
        {"bin_trough_side_y_max", bin,
         prism(x_prism, -L - t, 0, {{rc, 0}, {rc + t, 0}}, {{rc, hf}, {rc + t, hf - c}})});
  }
}

// the casing: the trough (the lower half under the bin, from behind the back
// wall; with the floor at the axis its edges are chamfered under the floor's
// slot edges) and the tube to the outlet, its outside chamfered behind the
// front wall
void add_casing(const WallFrame& w, int casing, int facets_per_turn,
                std::vector<ExportedMesh>& out) {
  const double rc = w.rc, t = w.t;
  const double alpha = w.hf > 0 ? 0.0 : std::asin(t / (rc + t));
  std::vector<std::array<double, 2>> outer, inner;
  for (int k = 0; k <= w.half; ++k) {
    const double u = static_cast<double>(k) / w.half;
    const double po = M_PI + alpha + (M_PI - 2 * alpha) * u, pi = M_PI + M_PI * u;
    outer.push_back({(rc + t) * std::cos(po), (rc + t) * std::sin(po)});
    inner.push_back({rc * std::cos(pi), rc * std::sin(pi)});
  }
  out.push_back({"casing_trough", casing, prism(x_prism, -w.L - t, 0, outer, inner)});
  out.push_back({"casing_tube", casing,
                 revolve_x({{0, rc}, {w.xe, rc}, {w.xe, rc + t}, {t, rc + t}}, facets_per_turn)});
}

// the screw: shaft and blades (a mesh screw: its shells as read), turned by
// `angle` about its axis (+x through the origin)
ExportedMesh screw_mesh(const Feeder& f, int facets_per_turn, double angle) {
  MeshResolution res;
  res.facets_per_turn = facets_per_turn;
  ExportedMesh screw{"screw", f.screw_body,
                     f.spec.mesh_screw.present() ? merge_shells(f.spec.mesh_screw.shells)
                                                 : generate_screw_mesh(f.design, res).mesh};
  if (angle != 0) {
    const Vec3 origin = Vec3::Zero();
    const Mat3 r = Eigen::AngleAxisd(angle, Vec3::UnitX()).toRotationMatrix();
    for (Vec3& v : screw.mesh.vertices) v = origin + r * (v - origin);
  }
  return screw;
}

}  // namespace

std::vector<ExportedMesh> feeder_wall_meshes(const Feeder& f, double thickness,
                                             int facets_per_turn, double screw_angle) {
  std::vector<ExportedMesh> out;
  if (f.spec.housing.present) {
    // the user's housing surface as the wall uses it (in the feeder's frame,
    // after units and axis): its mid-surface, in place of the bin and casing
    out.push_back({"housing", f.bin_body, f.spec.housing.mesh});
  } else {
    const WallFrame w = wall_frame(f.dimensions, thickness, facets_per_turn);
    add_bin(w, f.bin_body, out);
    add_casing(w, f.casing_body, facets_per_turn, out);
  }
  out.push_back(screw_mesh(f, facets_per_turn, screw_angle));
  return out;
}

}  // namespace screwdem
