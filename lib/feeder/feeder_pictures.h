// Pictures of a feeder run for the working-range protocol: the bed in the
// slab through the screw axis (where an arch's cavity shows) and the
// discharge spectrum with the blade-passing frequency marked.
#pragma once

#include <string>
#include <vector>

#include "core/vec3.h"
#include "feeder/discharge_figures.h"

namespace screwdem {

/// The particles of one snapshot and the slab to draw.
struct SlabPicture {
  std::vector<Vec3> position;  ///< m
  std::vector<Vec3> velocity;  ///< m/s
  std::vector<double> radius;  ///< m
  double slab_half_width = 0.004;  ///< m: particles with |y| below it are drawn
  double casing_radius = 0;    ///< m: the casing's circle is outlined in x < 0 and beyond (0: none)
  double bin_length = 0;       ///< m: the bin spans -bin_length < x < 0
  double bin_height = 0;       ///< m above the axis
  double casing_length = 0;    ///< m past the bin
  std::string title;
};

/// The slab y in [-w, w] seen along y, particles as discs coloured by speed
/// (m/s), with the bin and casing outlined. Throws Error naming the file
/// when gnuplot fails.
void plot_slab(const std::string& png, const SlabPicture& picture);

/// The discharge spectrum: amplitude against frequency, the blade-passing
/// frequency and its harmonics marked.
void plot_discharge_spectrum(const std::string& png, const DischargeFigures& figures,
                             const std::string& title);

}  // namespace screwdem
