// `screwdem study voxel|mesh|timestep|skin`: a tiny run of each through the
// command line. Each must write its table (the columns docs/accuracy.md
// shows, one row per setting) and the values must agree with what the
// study measures: Hertz's contact duration, the skin leaving the result
// unchanged, the mesh and the level set converging as they are refined.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  double at(std::size_t row, const std::string& column) const {
    for (std::size_t c = 0; c < header.size(); ++c)
      if (header[c] == column) return rows.at(row).at(c);
    FAIL("no column " << column);
    return 0;
  }
};

Csv read_csv(const fs::path& path) {
  std::ifstream f(path);
  REQUIRE(f);
  Csv csv;
  std::string line, cell;
  std::getline(f, line);
  std::istringstream head(line);
  while (std::getline(head, cell, ',')) csv.header.push_back(cell);
  while (std::getline(f, line)) {
    std::istringstream in(line);
    std::vector<double> row;
    while (std::getline(in, cell, ',')) row.push_back(std::stod(cell));
    REQUIRE(row.size() == csv.header.size());
    csv.rows.push_back(row);
  }
  return csv;
}

// runs `screwdem study ARGS --out DIR` in a fresh folder; returns DIR
fs::path run_study(const std::string& name, const std::string& args) {
  const fs::path dir = fs::path(SCREWDEM_BINARY_DIR) / "test-study" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  // its own level-set cache, so the voxel study builds what it measures
  const std::string command = "SCREWDEM_CACHE='" + (dir / "cache").string() + "' '" + SCREWDEM_CLI +
                              "' study " + args + " --out '" + dir.string() + "' > '" +
                              (dir / "log.txt").string() + "' 2>&1";
  INFO(command);
  REQUIRE(std::system(command.c_str()) == 0);
  return dir;
}

}  // namespace

TEST_CASE("study timestep: Hertz's duration and the restitution, converging with the step",
          "[study]") {
  const fs::path dir =
      run_study("timestep", "timestep --fractions 0.1 0.2 --box-particles 30 --box-time 0.002");
  const Csv t = read_csv(dir / "timestep.csv");
  CHECK(t.header == std::vector<std::string>{"dt/t_Rayleigh", "dt_s", "steps/contact",
                                             "duration_err", "restit_err_undamped",
                                             "restit_err_damped", "box_energy_drift",
                                             "box_wall_s"});
  REQUIRE(t.rows.size() == 2);
  // (the CSV keeps 10 digits)
  CHECK(t.at(1, "dt_s") == Approx(2 * t.at(0, "dt_s")).epsilon(1e-8));
  // the study's particle (r = 2 mm, E = 1e8 Pa, nu = 0.3, 2500 kg/m^3):
  // t_R = pi r sqrt(rho / G) / (0.1631 nu + 0.8766), G = E / (2 (1 + nu))
  const double g = 1e8 / (2 * 1.3);
  const double t_rayleigh = M_PI * 0.002 * std::sqrt(2500 / g) / (0.1631 * 0.3 + 0.8766);
  CHECK(t.at(0, "dt_s") == Approx(0.1 * t_rayleigh).epsilon(1e-3));
  for (std::size_t r = 0; r < 2; ++r) {
    CHECK(t.at(r, "duration_err") < 0.005);        // Hertz: t_c = 2.868 (m*^2/(R* E*^2 v))^(1/5)
    CHECK(t.at(r, "restit_err_undamped") < 1e-3);  // no damping: e = 1
    CHECK(t.at(r, "box_energy_drift") < 1e-3);     // closed box, nothing dissipates
  }
  // the damped restitution converges to restitution_of_damping as the step shrinks
  CHECK(t.at(0, "restit_err_damped") < t.at(1, "restit_err_damped"));
  CHECK(t.at(1, "restit_err_damped") < 0.05);
}

TEST_CASE("study mesh: the blade mesh approaches the design as facets are added", "[study]") {
  const fs::path dir = run_study("mesh", "mesh A --facets 32 128");
  const Csv t = read_csv(dir / "mesh.csv");
  CHECK(t.header == std::vector<std::string>{"facets_per_turn", "triangles", "dev_mean_um",
                                             "dev_p99_um", "dev_max_um", "generate_s",
                                             "exact_query_ns"});
  REQUIRE(t.rows.size() == 2);
  // four times the facets along the helix: about four times the triangles
  CHECK(t.at(1, "triangles") / t.at(0, "triangles") == Approx(4).epsilon(0.05));
  // first order in the facet angle (a twisted quad split in two): 4x fewer
  // facets' angle, at least 3x less deviation; 128 per turn is within 50 um
  CHECK(t.at(0, "dev_max_um") > 3 * t.at(1, "dev_max_um"));
  CHECK(t.at(1, "dev_max_um") < 50);
  CHECK(t.at(1, "dev_mean_um") > 0);
}

TEST_CASE("study skin: rebuilds fall with the skin and the result does not change", "[study]") {
  const fs::path dir = run_study("skin", "skin --skins 0.2 0.8 --particles 300 --time 0.005");
  const Csv t = read_csv(dir / "skin.csv");
  CHECK(t.header == std::vector<std::string>{"skin_mm", "rebuilds", "list_per_particle", "wall_s",
                                             "Mps_per_s", "max_shift_m", "kinetic_rel_diff"});
  REQUIRE(t.rows.size() == 3);  // two skins and the chaos-floor control
  CHECK(t.at(0, "max_shift_m") == 0);
  CHECK(t.at(1, "rebuilds") < t.at(0, "rebuilds"));
  CHECK(t.at(1, "list_per_particle") > t.at(0, "list_per_particle"));
  // the larger skin moves no particle by more than rounding: far below the
  // 1e-12 m nudge's grown difference in the control row
  CHECK(t.at(1, "max_shift_m") < 1e-11);
  CHECK(t.at(2, "max_shift_m") > t.at(1, "max_shift_m"));
}

TEST_CASE("study voxel: level-set errors shrink with the voxel and no contact is missed",
          "[study]") {
  const fs::path dir = run_study("voxel", "voxel A --voxels 1.0 0.5 --points 300");
  const Csv t = read_csv(dir / "voxel.csv");
  CHECK(t.header == std::vector<std::string>{"voxel_mm", "dist_p99_um", "dist_max_um",
                                             "normal_p99_deg", "force_err_10um", "force_err_100um",
                                             "sign_errors", "missed", "build_or_read_s", "grid_MiB",
                                             "ns_query_1thr"});
  REQUIRE(t.rows.size() == 2);
  for (std::size_t r = 0; r < 2; ++r) {
    CHECK(t.at(r, "missed") == 0);
    // trilinear interpolation: well inside one voxel of the exact distance
    CHECK(t.at(r, "dist_p99_um") < 0.25 * 1000 * t.at(r, "voxel_mm"));
  }
  CHECK(t.at(1, "dist_p99_um") < t.at(0, "dist_p99_um"));
  CHECK(t.at(1, "normal_p99_deg") < t.at(0, "normal_p99_deg"));
  // the narrow band holds more voxels (its width is partly fixed in metres)
  CHECK(t.at(1, "grid_MiB") > 1.5 * t.at(0, "grid_MiB"));
  CHECK(fs::is_directory(dir / "cache"));
}
