#include "core/gnuplot.h"

#include <stdlib.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"

namespace screwdem {

namespace fs = std::filesystem;

std::string gnuplot_quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

void run_gnuplot(std::string script, const std::string& data, const std::string& png,
                 const std::string& what) {
  if (std::system("command -v gnuplot > /dev/null 2>&1") != 0)
    throw Error(what + " is drawn with gnuplot, which is not installed; install it "
                "(Debian/Ubuntu: sudo apt-get install gnuplot-nox) and run again");
  // a private folder for the data, the script and gnuplot's messages
  std::string tmpl = (fs::temp_directory_path() / "screwdem-plot-XXXXXX").string();
  if (!mkdtemp(tmpl.data()))
    throw Error("cannot create a temporary folder for " + what + " in " +
                fs::temp_directory_path().string());
  const fs::path dir = tmpl;
  const fs::path data_file = dir / "plot.dat", script_file = dir / "plot.gp", log = dir / "gnuplot.log";
  const std::string quoted_data = gnuplot_quoted(data_file.string());
  for (std::size_t at = 0; (at = script.find("$DATA", at)) != std::string::npos; at += quoted_data.size())
    script.replace(at, 5, quoted_data);
  try {
    write_file_atomically(data_file.string(), data);
    write_file_atomically(script_file.string(), script);
  } catch (const Error&) {
    std::error_code ignored;
    fs::remove_all(dir, ignored);
    throw;
  }

  std::error_code ec;
  fs::remove(png, ec);
  const std::string cmd = "gnuplot " + gnuplot_quoted(script_file.string()) + " > " +
                          gnuplot_quoted(log.string()) + " 2>&1";
  const int rc = std::system(cmd.c_str());
  std::ostringstream log_text;
  log_text << std::ifstream(log).rdbuf();
  const bool written = fs::exists(png, ec) && fs::file_size(png, ec) > 8;
  fs::remove_all(dir, ec);
  if (rc != 0 || !written)
    throw Error("gnuplot could not draw " + what + " '" + png +
                "' (is the folder writable, and does gnuplot have the pngcairo terminal?): " +
                log_text.str());
}

}  // namespace screwdem
