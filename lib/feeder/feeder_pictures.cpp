#include "feeder/feeder_pictures.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/gnuplot.h"

namespace screwdem {

void plot_slab(const std::string& png, const SlabPicture& p) {
  std::ostringstream data;
  double top = p.bin_height;
  for (std::size_t i = 0; i < p.position.size(); ++i) {
    const Vec3& x = p.position[i];
    if (std::abs(x.y()) > p.slab_half_width) continue;
    data << x.x() * 1e3 << " " << x.z() * 1e3 << " " << p.radius[i] * 1e3 << " "
         << p.velocity[i].norm() << "\n";
    top = std::max(top, x.z());
  }
  if (data.str().empty()) data << "0 0 0 0\n";  // an empty slab still draws its walls
  std::ostringstream gp;
  gp << "set terminal pngcairo size 1100,700 noenhanced font 'Sans,11'\n"
     << "set output " << gnuplot_quoted(png) << "\n"
     << "set title " << gnuplot_quoted(p.title) << "\n"
     << "set xlabel 'x along the screw (mm; the bin at x < 0, the outlet at the right)'\n"
     << "set ylabel 'z above the axis (mm)'\nset size ratio -1\n"
     << "set cblabel 'speed (m/s)'\nset palette rgb 33,13,10\nset cbrange [0:*]\n";
  // the bin's walls and the casing's outline, in mm
  const double L = p.bin_length * 1e3, H = p.bin_height * 1e3, R = p.casing_radius * 1e3;
  const double C = p.casing_length * 1e3;
  int object = 1;
  if (L > 0 && H > 0)
    gp << "set object " << object++ << " rect from " << -L << "," << R << " to 0," << H
       << " fs empty border rgb 'gray40' lw 2 behind\n";
  if (R > 0)
    gp << "set object " << object++ << " rect from " << -L << "," << -R << " to " << C << "," << R
       << " fs empty border rgb 'gray60' lw 1 dt 2 behind\n";
  gp << "set xrange [" << -L - 5 << ":" << C + 5 << "]\nset yrange [" << -R - 5 << ":"
     << std::max(H, top * 1e3) + 5 << "]\n"
     << "plot $DATA using 1:2:3:4 with circles fs solid 0.9 noborder lc palette notitle\n";
  run_gnuplot(gp.str(), data.str(), png, "the slab picture");
}

void plot_discharge_spectrum(const std::string& png, const DischargeFigures& f,
                             const std::string& title) {
  std::ostringstream data;
  for (std::size_t i = 0; i < f.frequency.size(); ++i)
    data << f.frequency[i] << " " << f.amplitude[i] << "\n";
  if (f.frequency.empty()) data << "0 0\n";
  std::ostringstream gp;
  gp << "set terminal pngcairo size 1000,500 noenhanced font 'Sans,11'\n"
     << "set output " << gnuplot_quoted(png) << "\n"
     << "set title " << gnuplot_quoted(title) << "\n"
     << "set xlabel 'frequency (Hz)'\nset ylabel 'amplitude of the discharge rate (particles/s)'\n"
     << "set grid\nset key top right\n";
  const double fmax = f.blade_pass_frequency > 0 ? 6 * f.blade_pass_frequency : 0;
  if (fmax > 0) gp << "set xrange [0:" << fmax << "]\n";
  for (int h = 1; h <= 5 && f.blade_pass_frequency > 0; ++h)
    gp << "set arrow " << h << " from " << h * f.blade_pass_frequency << ", graph 0 to "
       << h * f.blade_pass_frequency << ", graph 1 nohead dt 2 lc rgb 'red'\n";
  gp << "plot $DATA using 1:2 with impulses lw 2 lc rgb '#1f5fa8' title "
     << gnuplot_quoted("discharge spectrum (dashed: blade-passing frequency " +
                       std::to_string(f.blade_pass_frequency) + " Hz and its harmonics)")
     << "\n";
  run_gnuplot(gp.str(), data.str(), png, "the discharge spectrum");
}

}  // namespace screwdem
