#!/usr/bin/env bash
# The third-party headers each layer may include. The build keeps a layer
# from including another layer's headers (lib/CMakeLists.txt), but system
# headers sit in /usr/include where any file finds them; this check keeps
# them where docs/design.md ("Layers") says they are:
#   OpenVDB   geometry's .cpp files only (never a header)
#   HDF5      io/hdf5_file.cpp;  assimp: io/mesh_io.cpp
#   toml++    io and app (scene, design and sweep files), tools
#   JSON      app (summary.json, judgement.json, range.json);  MPI: app/mpi/
# and the engine (dem) writes no files. Exits 1 naming each file that breaks it.
set -uo pipefail
cd "$(dirname "$0")/../.."
bad=0
refuse() {  # PATTERN WHAT FILES...: no file may include PATTERN
  local pattern=$1 what=$2; shift 2
  for f in "$@"; do
    [ -f "$f" ] || continue
    if grep -qE "^#include <$pattern" "$f"; then
      echo "layer_libraries: $f includes $what, which its layer may not"; bad=1
    fi
  done
}
all=$(find lib -name '*.h' -o -name '*.cpp' | sort)
except() { echo "$all" | grep -vE "$1"; }
refuse 'openvdb' OpenVDB $(except '^lib/geometry/[^/]*\.cpp$')
refuse '(hdf5|H5)' HDF5 $(except '^lib/io/hdf5_file\.cpp$')
refuse 'assimp' assimp $(except '^lib/io/mesh_io\.cpp$')
refuse 'toml\+\+' 'toml++' $(except '^lib/(io|app)/')
refuse 'nlohmann' 'a JSON library' $(except '^lib/app/')
refuse 'mpi\.h' MPI $(except '^lib/app/mpi/')
refuse '(fstream|filesystem)>' 'files' $(echo "$all" | grep '^lib/dem/')
if grep -rnE '^#include "\.\./' lib; then echo "layer_libraries: a relative include climbs out of its layer"; bad=1; fi
[ $bad = 0 ] && echo "layer_libraries: every layer includes only its own libraries"
exit $bad
