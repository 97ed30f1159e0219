// Drawing PNG plots with gnuplot (Debian package gnuplot-nox, pngcairo).
#pragma once

#include <string>

namespace screwdem {

/// A string as a gnuplot double-quoted literal.
std::string gnuplot_quoted(const std::string& s);

/// Run gnuplot on `script` after writing `data` to a private temporary file;
/// every "$DATA" in the script becomes that file's quoted name. Checks that
/// `png` was written; throws Error naming `what` (e.g. "the screw preview")
/// with gnuplot's own message, or saying how to install gnuplot.
void run_gnuplot(std::string script, const std::string& data, const std::string& png,
                 const std::string& what);

}  // namespace screwdem
