// A picture of a design to read before running anything: the blade tip
// heights above and below the axis along the screw, and the blade radius
// round the axis for each distinct pitch pattern. Drawn with gnuplot.
#pragma once

#include <string>

#include "screws/design.h"

namespace screwdem {

struct PreviewOptions {
  int width = 1600;  ///< pixels
  int height = 650;  ///< pixels
};

/// Write a PNG preview of `design` to `path`:
///  - left, a side view at rotation angle 0: the section of shaft and blade in
///    the plane through the axis and the body-angle-90-degree direction (+z for
///    the default frame), blade tips above (+) and below (-) the axis, in mm
///    along the axis;
///  - right, the cross-section seen from +axis: the tip radius r(theta) as a
///    polar curve (mm) for the first turn of each distinct pitch pattern, and
///    the shaft.
/// Needs gnuplot with the pngcairo terminal (Debian: apt-get install
/// gnuplot-nox); throws Error saying so when it is missing, and when gnuplot
/// fails or the file cannot be written.
void write_preview_png(const ScrewDesign& design, const std::string& path,
                       const PreviewOptions& options = {});

}  // namespace screwdem
