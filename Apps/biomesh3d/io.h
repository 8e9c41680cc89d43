// biomesh3d's stages shared by the commands: reading the input, running a filter, quality,
// improvement and writing the output.
#pragma once

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>

#include <cstdio>
#include <optional>
#include <string>
#include <utility>

#include "biomesh_io.h"
#include "options.h"
#include "report.h"
#include "vtkBioMeshConvert.h"

class vtkDataObject;

namespace cli
{
template <typename Filter>
void run(Filter* f, const char* what)
{
  biomesh::io::MessageCapture cap;
  cap.watch(f);
  f->Update();
  if (!cap.errors().empty())
    fail(cap.errors());
  if (!cap.warnings().empty())
    std::fprintf(stderr, "biomesh3d: warning: %s: %s\n", what, cap.warnings().c_str());
}

// Point labels read where they are (no int32 copy of a uint8 scan); false when refused.
template <class F>
bool with_labels(vtkImageData* image, vtkDataArray* a, F&& f)
{
  std::string error;
  return biomesh::vtkconv::with_label_view(image, a, false, std::forward<F>(f), error);
}

// --threshold T: the value a voxel needs to be label 1 (the rest become 0); checked here.
std::optional<double> threshold_of(const Args& a);

// Replaces the voxel values of `a` (one component, any numeric type) by uint8 labels:
// 1 where value >= t, else 0 (NaN: 0). Fails when one of the two labels would be empty.
vtkDataArray* apply_threshold(
  vtkImageData* image, vtkDataArray* a, double t, const std::string& spec);

vtkSmartPointer<vtkImageData> read_input(
  const std::string& spec, Report& rep, std::optional<double> threshold = std::nullopt);

void quality_stage(vtkUnstructuredGrid* mesh, const Args& a, Report& rep, const char* name);

// The improvement stage; returns the improved mesh. Extra points (electrodes) stay where they
// were put.
vtkSmartPointer<vtkUnstructuredGrid> improve_stage(
  vtkUnstructuredGrid* mesh, const Args& a, Report& rep);

// Checks the values of --bins, --msh-version and --split-interface (exit code 2, the option
// named) before any stage runs; write_output() and quality_stage() apply them.
void check_output_options(const Args& a);

void write_output(
  vtkDataObject* data, const std::string& path, Report& rep, const Args* a = nullptr);

std::string output_of(const Args& a, const char* needExt);

// The start of the commands that take one MESH and write OUT.vtu: reads the mesh (tets or
// hexes with cells) and records the read stage.
vtkSmartPointer<vtkUnstructuredGrid> read_mesh_command(
  const Args& a, const char* command, Report& rep);
} // namespace cli
