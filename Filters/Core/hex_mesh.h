#pragma once
// Umbrella header of the hex meshing filters, kept so that existing callers compile; new code
// includes what it uses:
//   hex_from_labels.h      hexes straight from a label grid, regular hex grids
//   hex_layer_insertion.h  conformal hex meshes by inserting layers along a triangle surface
//   ellipsoid.h            the (bumpy) ellipsoid surface of vtkBioMeshEllipsoidSource
//   triangle_locator.h     closest-point / side / segment queries on a triangle surface
// (hex_volume is in volume_mesh.h.)
#include "ellipsoid.h"
#include "hex_from_labels.h"
#include "hex_layer_insertion.h"
#include "triangle_locator.h"
#include "volume_mesh.h"
