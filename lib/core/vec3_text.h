#pragma once
// Numbers and points in messages, six significant digits: "0.0125",
// "(x, y, z) m".
#include <string>
#include "core/vec3.h"

namespace screwdem {

std::string point_text(const Vec3& point_m);
std::string number_text(double v);

}  // namespace screwdem
