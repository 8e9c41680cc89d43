// biomesh3d's commands; each returns the exit code or throws cli::Failure.
#pragma once

#include "options.h"

namespace cli
{
int cmd_tet(const Args& a);     // cmd_tet.cxx
int cmd_surface(const Args& a); // cmd_tet.cxx
int cmd_hex(const Args& a);     // cmd_hex.cxx
int cmd_quality(const Args& a); // cmd_mesh.cxx
int cmd_improve(const Args& a); // cmd_mesh.cxx
int cmd_refine(const Args& a);  // cmd_mesh.cxx
int cmd_export(const Args& a);  // cmd_mesh.cxx
int cmd_phantom(const Args& a); // cmd_mesh.cxx
} // namespace cli
