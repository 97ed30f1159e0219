#include <map>

#include "feeder/measure_spec.h"
#include "core/error.h"

namespace screwdem {
namespace {

struct MmBox {
  double x0, x1, y0, y1, z0, z1;  // mm
};

// the study's boxes in mm (Li, Hou, Dong, Zou and Yu 2019, its contact-force analysis)
const std::map<std::string, MmBox>& table() {
  static const std::map<std::string, MmBox> boxes = {
      {"A", {-120, -80, -20, 20, 50, 90}},   {"B", {-120, -80, -60, -20, 50, 90}},
      {"C", {-120, -80, -60, -20, 10, 50}},  {"D", {-120, -80, -20, 20, 110, 150}},
      {"E", {-120, -80, -20, 20, 160, 200}}, {"F", {-120, -80, -75, -35, 160, 200}},
      {"1", {-120, -80, -75, 75, 50, 70}},   {"2", {-150, 0, -20, 20, 50, 70}},
      {"3", {-150, 0, -20, 20, 70, 90}},     {"4", {-150, 0, -20, 20, 130, 150}},
  };
  return boxes;
}

}  // namespace

const std::vector<std::string>& study_box_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& [k, v] : table()) n.push_back(k);
    return n;
  }();
  return names;
}

MeasureBox study_box(const std::string& name) {
  const auto it = table().find(name);
  if (it == table().end()) {
    std::string known;
    for (const auto& n : study_box_names()) known += " " + n;
    throw Error("no study box named \"" + name + "\"; the study's boxes are" + known);
  }
  const MmBox& b = it->second;
  return {"box " + name, Aabb::from(Vec3(b.x0, b.y0, b.z0) * 1e-3, Vec3(b.x1, b.y1, b.z1) * 1e-3)};
}

}  // namespace screwdem
