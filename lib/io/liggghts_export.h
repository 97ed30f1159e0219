// A feeder scene written as a LIGGGHTS-PUBLIC 3.8 input deck, for running
// the same scene in a peer code (`screwdem export liggghts`): the walls as
// closed STL meshes, the particles (a settled bed from a checkpoint, or the
// scene's pour), the materials and contact coefficients mapped onto
// `pair_style gran model hertz tangential history rolling_friction cdt`, the
// screw turning with `fix move/mesh rotate`, and the outlet as a region whose
// particles are deleted and counted. Every mapping and what differs is
// listed in tools/peer/README.md.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "feeder/feeder_walls.h"
#include "io/scene_file.h"

namespace screwdem {

/// LIGGGHTS's coefficientRestitution whose Hertz damping equals screwdem's
/// normal damping c_n (-): LIGGGHTS damps with 2 sqrt(5/6) |beta|
/// sqrt(2 E* sqrt(R* delta) m*), beta = ln e / sqrt(ln^2 e + pi^2); screwdem
/// with c_n sqrt(6 m* E* sqrt(R* delta)), the same law when |beta| = c_n
/// sqrt(0.9). Both then rebound with restitution_of_damping(c_n). Throws
/// Error when c_n sqrt(0.9) >= 1 (LIGGGHTS cannot damp that much).
double liggghts_restitution(double c_n);

/// How to export.
struct LiggghtsExportOptions {
  std::string out_dir;  ///< created if missing; the deck is out_dir/in.feeder
  /// A checkpoint written before the bodies moved (settled.h5 from
  /// [output] checkpoint_at_settle) of this scene's bed: its particles
  /// start the deck. Empty: the deck pours the scene's fill and settles it.
  std::string bed;
  /// Cohesion: "auto" (sjkr when the scene has cohesion, else none), "off"
  /// or "sjkr". LIGGGHTS has no constant force within a gap; sjkr is set to
  /// give k |m g| at the overlap under one particle's weight (README).
  std::string cohesion = "auto";
  double wall_thickness = 0;       ///< m, slab thickness (0: half the smallest particle radius)
  double outlet_interval = 0.005;  ///< s between deletions of the particles at the outlet
  double duration = -1;            ///< s with the screw turning (< 0: the scene's [run] duration)
  int facets_per_turn = 0;         ///< circles and screw (0: the scene's [feeder] facets_per_turn)
};

/// What was written.
struct LiggghtsExport {
  std::string deck;                 ///< path of in.feeder
  std::string data;                 ///< path of bed.data ("" without a bed)
  std::vector<std::string> meshes;  ///< paths of the STL files
  std::uint64_t particles = 0;      ///< in the bed, or to be poured
  std::uint64_t run_steps = 0;      ///< steps with the screw turning
  std::uint64_t outlet_every = 0;   ///< steps between deletions at the outlet
  double dt = 0;                    ///< s
  double period = 0;                ///< s per turn of the screw (0: it does not turn)
  int axis_sign = 1;                ///< the screw turns right-handed about this sign times +x
  std::vector<std::string> notes;   ///< what differs from the screwdem run, for the user
};

/// The walls of a feeder scene as closed meshes (feeder_wall_meshes in
/// feeder/feeder_walls.h). Throws Error for a setup without a [feeder]
/// table or with walls other than the feeder's.
std::vector<ExportedMesh> feeder_meshes(const SceneSetup& setup, double thickness,
                                        int facets_per_turn, double screw_angle = 0.0);

/// Write the deck, meshes and bed for a feeder scene. Throws Error naming
/// what cannot be exported (no [feeder] table, a bed of another scene, a
/// damping beyond LIGGGHTS's range, an unwritable folder).
LiggghtsExport export_liggghts(const SceneSetup& setup, const LiggghtsExportOptions& options);

}  // namespace screwdem
