#!/bin/sh
# Installs the Debian 12 packages needed to build BioMesh3D against ParaView 5.11
# and to run its tests. Safe to run more than once; does nothing when all are present.
set -e
PKGS="cmake g++ ninja-build paraview paraview-dev python3-paraview libtet1.5-dev tetgen libeigen3-dev \
 libgtest-dev libgmock-dev libbenchmark-dev xvfb xauth \
 qtbase5-dev libqt5opengl5-dev qttools5-dev libqt5svg5-dev qtxmlpatterns5-dev-tools libutfcpp-dev libqt5x11extras5-dev \
 libhdf5-mpi-dev libnetcdf-dev libdouble-conversion-dev libexpat1-dev libfreetype6-dev libgdal-dev libgl2ps-dev \
 libglew-dev libjpeg-dev libjsoncpp-dev liblz4-dev liblzma-dev libpng-dev libtiff-dev libtheora-dev libxml2-dev \
 libavcodec-dev libavformat-dev libswscale-dev mpi-default-dev libboost-dev python3-mpi4py libpython3-dev \
 libx11-dev libxt-dev libgl-dev zlib1g-dev libtbb-dev libproj-dev python3-numpy python3-meshio gmsh \
 clang clang-format libclang-rt-14-dev openmpi-bin \
 libcgal-demo"
missing=""
for p in $PKGS; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [ -n "$missing" ]; then
  echo "install-deps: installing:$missing"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends $missing
else
  echo "install-deps: all packages present"
fi
