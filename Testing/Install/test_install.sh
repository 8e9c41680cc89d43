#!/bin/sh
# `cmake --install` into a scratch prefix, then use what was installed, as a user would:
# the CLI from bin/, the plugin auto-loaded through PV_PLUGIN_PATH, and the Python module
# (which finds the installed plugin on its own).
# Usage: test_install.sh BUILD_DIR SCRATCH_PREFIX PVPYTHON
set -eu
build=$1; prefix=$2; pvpython=$3
rm -rf "$prefix"
cmake --install "$build" --prefix "$prefix" > "$prefix.log" 2>&1 || { cat "$prefix.log"; echo "FAIL: cmake --install"; exit 1; }
plugdir=$(dirname "$(find "$prefix" -name BioMesh3D.so | head -1)")
pydir=$(dirname "$(find "$prefix" -path '*dist-packages/biomesh3d/__init__.py' | head -1)")
[ -f "$plugdir/BioMesh3D.so" ] || { echo "FAIL: no plugin installed"; exit 1; }
[ -f "$pydir/__init__.py" ] || { echo "FAIL: no Python module installed"; exit 1; }
[ -f "$plugdir/../BioMesh3D.plugins.xml" ] || { echo "FAIL: no plugin configuration XML"; exit 1; }
echo "ok   installed: $prefix/bin/biomesh3d, $plugdir/BioMesh3D.so, $(dirname "$pydir")/biomesh3d"
work=$prefix/work; mkdir -p "$work"; cd "$work"
unset PV_PLUGIN_PATH PYTHONPATH BIOMESH3D_PLUGIN || true
"$prefix/bin/biomesh3d" tet phantom:torso:16 -o cli.msh > cli.log 2>&1 || { cat cli.log; echo "FAIL: installed CLI"; exit 1; }
echo "ok   the installed CLI runs (its RPATH finds the filter library)"
PV_PLUGIN_PATH=$plugdir "$pvpython" --force-offscreen-rendering -c "
import paraview.simple as s
assert hasattr(s, 'BioMeshTetrahedralize'), 'plugin not auto-loaded from PV_PLUGIN_PATH'
" > pv.log 2>&1 || { cat pv.log; echo "FAIL: PV_PLUGIN_PATH auto-load"; exit 1; }
echo "ok   PV_PLUGIN_PATH=$plugdir auto-loads the plugin in pvpython"
PYTHONPATH=$(dirname "$pydir") "$pvpython" --force-offscreen-rendering -m biomesh3d tet phantom:torso:16 -o mod.msh > mod.log 2>&1 \
  || { cat mod.log; echo "FAIL: installed module"; exit 1; }
cmp -s cli.msh mod.msh || { echo "FAIL: installed module and CLI differ"; exit 1; }
echo "ok   the installed module finds the installed plugin; its mesh equals the CLI's"
echo "all passed"
