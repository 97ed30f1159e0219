#include "dem/time_step.h"

#include <cmath>

namespace screwdem {

double rayleigh_time(const Material& m, double radius) {
  const double shear_modulus = m.youngs_modulus / (2.0 * (1.0 + m.poisson_ratio));
  return M_PI * radius * std::sqrt(m.density / shear_modulus) /
         (0.1631 * m.poisson_ratio + 0.8766);
}

double hertz_max_overlap(double e_star, double r_star, double m_star, double v) {
  return std::pow(15.0 * m_star * v * v / (16.0 * e_star * std::sqrt(r_star)), 0.4);
}

double hertz_contact_time(double e_star, double r_star, double m_star, double v) {
  return 2.9432 * hertz_max_overlap(e_star, r_star, m_star, v) / v;
}

}  // namespace screwdem
