#include "dem/material.h"

namespace screwdem {

double effective_modulus(const Material& a, const Material& b) {
  const double ca = (1.0 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus;
  const double cb = (1.0 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus;
  return 1.0 / (ca + cb);
}

double mindlin_factor(const Material& a, const Material& b) {
  const double nu = 0.5 * (a.poisson_ratio + b.poisson_ratio);
  return (2.0 - nu) / (2.0 * (1.0 - nu));
}

}  // namespace screwdem
