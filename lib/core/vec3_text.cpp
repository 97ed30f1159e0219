#include "core/vec3_text.h"
#include <sstream>

namespace screwdem {

std::string point_text(const Vec3& v) {
  std::ostringstream s;
  s.precision(6);
  s << "(" << v.x() << ", " << v.y() << ", " << v.z() << ") m";
  return s.str();
}

std::string number_text(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

}  // namespace screwdem
