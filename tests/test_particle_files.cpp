// Files of explicit particles: CSV with named columns and units, HDF5
// datasets; every error names the file, the line or row and the column.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "io/hdf5_file.h"
#include "io/particle_files.h"
#include "io/scene_file.h"
#include "support.h"

using namespace screwdem;
using Catch::Matchers::Contains;

namespace {

std::filesystem::path folder() {
  const auto f = std::filesystem::temp_directory_path() / "screwdem-particle-files";
  std::filesystem::create_directories(f);
  return f;
}

std::string write(const std::string& name, const std::string& text) {
  const auto path = folder() / name;
  std::ofstream(path) << text;
  return path.string();
}

const TypeLookup kTypes = [](const std::string& name, const std::string& where) {
  if (name == "small") return 0;
  if (name == "large") return 1;
  throw Error(where + ": no particle type named \"" + name + "\"");
};

std::string csv_error(const std::string& text) {
  try {
    read_particle_csv(write("bad.csv", text), 0, kTypes);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST_CASE("a CSV particle table is read in its stated units in any column order",
          "[particle_files]") {
  const std::string path = write("bed.csv",
                                 "# a bed\n"
                                 "type, z [mm], x [m], y [um], vz [mm/s], wx [rpm], wy [rad/s]\n"
                                 "\n"
                                 "large, 2, 0.01, 500, -100, 60, 3\n"
                                 "small, 6.5, 0.02, 0, 0, 0, 0\n");
  const std::vector<ExplicitParticle> p = read_particle_csv(path, -1, kTypes);
  REQUIRE(p.size() == 2);
  CHECK(p[0].type == 1);
  CHECK(p[0].position.x() == 0.01);
  CHECK(p[0].position.y() == Approx(5e-4));
  CHECK(p[0].position.z() == Approx(2e-3));
  CHECK(p[0].velocity == Vec3(0, 0, -0.1));
  CHECK(p[0].angular_velocity.x() == Approx(2 * M_PI));  // 60 rpm = 2 pi rad/s
  CHECK(p[0].angular_velocity.y() == 3);
  CHECK(p[1].type == 0);
  CHECK(p[1].position.z() == Approx(6.5e-3));
  CHECK_THAT(p[1].origin, Contains("bed.csv:5"));  // comment and blank lines counted
}

TEST_CASE("a bad CSV particle table is refused naming the file line and column",
          "[particle_files]") {
  CHECK_THAT(csv_error("x [m],y [m],z [m]\n0,0,zero\n"), Contains("bad.csv:2: column 3 (z [m]): expected a number, got 'zero'"));
  CHECK_THAT(csv_error("x [m],y [m],z [m]\n0,0\n"), Contains("bad.csv:2: 2 values, the header names 3 columns"));
  CHECK_THAT(csv_error("x [m],y,z [m]\n"), Contains("bad.csv:1: column 2: column 'y' needs its unit"));
  CHECK_THAT(csv_error("x [m],y [m],z [ft]\n"), Contains("bad.csv:1: column 3: column 'z' in [ft]; expected one of [m], [mm], [um]"));
  CHECK_THAT(csv_error("x [m],y [m],q [m]\n"), Contains("bad.csv:1: column 3: unknown column 'q'"));
  CHECK_THAT(csv_error("x [m],y [m]\n"), Contains("bad.csv") && Contains("no column 'z'"));
  CHECK_THAT(csv_error("x [m],y [m],z [m],x [m]\n"), Contains("bad.csv:1: column 4: column 'x' given twice"));
  CHECK_THAT(csv_error("x [m],y [m],z [m],type\n0,0,0,huge\n"), Contains("bad.csv:2: column 4 (type): no particle type named \"huge\""));
  CHECK_THAT(csv_error("x [m],y [m],z [m]\n0,0,inf\n"),
             Contains("bad.csv:2: column 3 (z [m])") && Contains("finite"));
  CHECK_THAT(csv_error("# only a comment\n"), Contains("bad.csv") && Contains("no header line"));
  try {
    read_particle_csv(write("untyped.csv", "x [m],y [m],z [m]\n"), -1, kTypes);
    FAIL("a table without types was read");
  } catch (const Error& e) {
    CHECK_THAT(e.what(), Contains("untyped.csv") && Contains("no column 'type'"));
  }
}

TEST_CASE("HDF5 particle datasets are read and checked for shape and unit", "[particle_files]") {
  const std::string path = (folder() / "bed.h5").string();
  {
    h5::Handle file = h5::create_file(path);
    h5::Handle group = h5::create_group(file.id(), "bed");
    const double x[6] = {0, 0, 0.002, 0, 0, 0.006};
    const double v[6] = {1, 0, 0, 0, 0, -1};
    h5::write_array(group.id(), "position", h5::Type::f64, 3, x, 2);
    h5::write_array(group.id(), "velocity", h5::Type::f64, 3, v, 2);
    h5::Handle set = h5::open_dataset(group.id(), "velocity");
    h5::write_attribute(set.id(), "unit", "m/s");
    h5::write_array(group.id(), "angular_velocity", h5::Type::f64, 3, v, 1);  // one row short
    set.close();
    group.close();
    h5::close_file(file);
  }
  try {
    read_particle_hdf5(path, "/bed", 0);
    FAIL("a short dataset was read");
  } catch (const Error& e) {
    CHECK_THAT(e.what(), Contains("bed.h5: /bed/angular_velocity has 1 rows, position 2"));
  }
  {
    h5::Handle file = h5::open_file_rw(path);
    h5::remove(file.id(), "/bed/angular_velocity");
    h5::Handle set = h5::open_dataset(file.id(), "/bed/position");
    h5::write_attribute(set.id(), "unit", "mm");
    set.close();
    h5::close_file(file);
  }
  CHECK_THROWS_WITH(read_particle_hdf5(path, "/bed", 0), Contains("/bed/position has unit 'mm'; expected 'm'"));
  CHECK_THROWS_WITH(read_particle_hdf5(path, "/none", 0), Contains("no dataset /none/position"));
  {
    h5::Handle file = h5::open_file_rw(path);
    h5::Handle set = h5::open_dataset(file.id(), "/bed/position");
    h5::write_attribute(set.id(), "unit", "m");
    set.close();
    h5::close_file(file);
  }
  const std::vector<ExplicitParticle> p = read_particle_hdf5(path, "/bed", 0);
  REQUIRE(p.size() == 2);
  CHECK(p[1].position == Vec3(0, 0, 0.006));
  CHECK(p[1].velocity == Vec3(0, 0, -1));
  CHECK(p[1].angular_velocity == Vec3::Zero());
  CHECK_THAT(p[1].origin, Contains("bed.h5:/bed/position row 1"));
}

TEST_CASE("a scene places particles from a file beside it and inline", "[particle_files]") {
  write("stack.csv", "x [m],y [m],z [m],vz [m/s]\n0,0,0.01,-0.5\n0,0,0.02,0\n");
  const std::string scene_path =
      write("stack.toml", test::scene_text({}, "[domain]\nmin = [-0.1, -0.1, -0.1]\nmax = [0.1, 0.1, 0.1]\n"
                                              "[[particles]]\nfile = \"stack.csv\"\ntype = \"p\"\n"
                                              "[[particles]]\ntype = \"p\"\nposition = [0, 0, 0.03]\n"));
  const Scene s = read_scene_file(scene_path);
  REQUIRE(s.explicit_particles.size() == 3);
  CHECK(s.explicit_particles[0].velocity == Vec3(0, 0, -0.5));
  CHECK(s.explicit_particles[2].position == Vec3(0, 0, 0.03));
  // the overlap rule is recorded with its default where particles are given
  CHECK_THAT(s.resolved_text, Contains("[initial_overlap]"));
  CHECK_FALSE(s.initial_overlap.allowed);
  const std::string bad = write("bad-ext.toml", test::scene_text({}, "[[particles]]\nfile = \"stack.txt\"\n"));
  CHECK_THROWS_WITH(read_scene_file(bad), Contains("particles[0].file: expected a .csv, .h5 or .hdf5 file"));
  const std::string missing = write("missing.toml", test::scene_text({}, "[[particles]]\nfile = \"none.csv\"\ntype = \"p\"\n"));
  CHECK_THROWS_WITH(read_scene_file(missing), Contains("none.csv"));
}
