#include "io.h"

#include <vtkCellType.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkTable.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <iterator>
#include <map>
#include <sstream>
#include <vector>

#include "mesh_export.h"
#include "vtkBioMeshImproveMesh.h"
#include "vtkBioMeshMeshWriter.h"
#include "vtkBioMeshQuality.h"

namespace cli
{
// --threshold T: the value a voxel needs to be label 1 (the rest become 0); checked here.
std::optional<double> threshold_of(const Args& a)
{
  return checked_number(a, "--threshold");
}

// Replaces the voxel values of `a` (one component, any numeric type) by uint8 labels:
// 1 where value >= t, else 0 (NaN: 0). Fails when one of the two labels would be empty.
vtkDataArray* apply_threshold(
  vtkImageData* image, vtkDataArray* a, double t, const std::string& spec)
{
  if (a->GetNumberOfComponents() != 1)
    fail("--threshold needs one value per voxel; '" + spec + "' has " +
         std::to_string(a->GetNumberOfComponents()));
  const vtkIdType n = a->GetNumberOfTuples();
  vtkNew<vtkUnsignedCharArray> out;
  out->SetName(a->GetName() ? a->GetName() : "labels");
  out->SetNumberOfTuples(n);
  vtkIdType above = 0;
  unsigned char* o = out->GetPointer(0);
  for (vtkIdType i = 0; i < n; ++i)
  {
    const bool in = a->GetComponent(i, 0) >= t;
    o[i] = in ? 1 : 0;
    above += in ? 1 : 0;
  }
  if (above == 0 || above == n)
  {
    double range[2];
    a->GetRange(range);
    std::ostringstream s;
    s << "--threshold " << t << " puts " << (above == 0 ? "no" : "every") << " voxel of '" << spec
      << "' at or above it (values " << range[0] << " to " << range[1]
      << "): there is nothing to mesh";
    fail(s.str());
  }
  image->GetPointData()->SetScalars(out);
  std::printf("threshold %g: %lld of %lld voxels become label 1, the rest 0\n", t, (long long)above,
    (long long)n);
  return image->GetPointData()->GetScalars();
}

vtkSmartPointer<vtkImageData> read_input(
  const std::string& spec, Report& rep, std::optional<double> threshold)
{
  const auto t0 = Clock::now();
  std::string error;
  vtkSmartPointer<vtkImageData> image = biomesh::io::read_label_image(spec, error);
  if (!image)
    fail(error);
  vtkDataArray* a = image->GetPointData()->GetScalars();
  if (!a && image->GetPointData()->GetNumberOfArrays() > 0)
    a = image->GetPointData()->GetArray(0);
  if (!a)
    fail("'" + spec + "' holds no voxel values");
  if (threshold)
    a = apply_threshold(image, a, *threshold, spec);
  const int dt = a->GetDataType();
  if (dt == VTK_FLOAT || dt == VTK_DOUBLE)
  {
    // Accepted only when every value is whole (checked by the filter); say so up front.
    std::fprintf(stderr,
      "biomesh3d: note: '%s' has floating-point voxels; they must be whole numbers (or give "
      "--threshold T)\n",
      spec.c_str());
  }
  // The range of integer labels by a plain scan (vtkDataArray::GetRange took 0.37 s on two
  // threads for the 25 M-voxel uint8 liver; this takes a few ms).
  double range[2] = { 0, 0 };
  const bool integer = dt != VTK_FLOAT && dt != VTK_DOUBLE;
  if (!integer || a->GetNumberOfComponents() != 1 ||
      !with_labels(image, a,
        [&](const auto& v)
        {
          const auto mm = std::minmax_element(v.labels, v.labels + v.voxel_count());
          range[0] = double(*mm.first);
          range[1] = double(*mm.second);
        }))
    a->GetRange(range);
  if (range[0] == range[1])
  {
    fail("the volume holds a single label (" + std::to_string((long long)range[0]) +
         "): there is nothing to mesh");
  }
  int dims[3];
  image->GetDimensions(dims);
  rep.stages.push_back({ "read", seconds_since(t0),
    { { "voxels", double(image->GetNumberOfPoints()) }, { "nx", double(dims[0]) },
      { "ny", double(dims[1]) }, { "nz", double(dims[2]) } } });
  rep.print_last_stage();
  return image;
}

void quality_stage(vtkUnstructuredGrid* mesh, const Args& a, Report& rep, const char* name)
{
  const auto t0 = Clock::now();
  vtkNew<vtkBioMeshQuality> q;
  q->SetInputData(mesh);
  if (checked_number(a, "--bins"))
    q->SetHistogramBins(to_int(a.get("--bins"), "--bins"));
  run(q.Get(), "quality");
  rep.quality = vtkTable::SafeDownCast(q->GetOutputDataObject(1));
  rep.histogram = vtkTable::SafeDownCast(q->GetOutputDataObject(2));
  rep.stages.push_back(
    { name, seconds_since(t0), { { "cells", double(mesh->GetNumberOfCells()) } } });
  rep.print_last_stage();
}

// The improvement stage; returns the improved mesh. Extra points (electrodes) stay where they
// were put.
vtkSmartPointer<vtkUnstructuredGrid> improve_stage(
  vtkUnstructuredGrid* mesh, const Args& a, Report& rep)
{
  const auto t0 = Clock::now();
  vtkNew<vtkBioMeshImproveMesh> imp;
  imp->SetInputData(mesh);
  std::vector<std::string> fixedPoints;
  for (const char* opt : { "--extra-point", "--electrode" })
    if (a.has(opt))
      fixedPoints.insert(fixedPoints.end(), a.options.at(opt).begin(), a.options.at(opt).end());
  if (!fixedPoints.empty())
  {
    for (const auto& s : fixedPoints)
    {
      const auto p = to_list(s, "--extra-point/--electrode");
      for (vtkIdType i = mesh->GetNumberOfPoints() - 1; i >= 0; --i)
      {
        double x[3];
        mesh->GetPoint(i, x);
        if (x[0] == p[0] && x[1] == p[1] && x[2] == p[2])
        {
          imp->AddPinnedPoint(i);
          break;
        }
      }
    }
  }
  if (a.has("--method"))
  {
    const std::string m = a.get("--method");
    const std::map<std::string, int> methods = { { "laplacian", 0 }, { "smart-laplacian", 1 },
      { "untangle", 2 }, { "shape", 3 }, { "full", 4 } };
    auto it = methods.find(m);
    if (it == methods.end())
      fail("--method must be laplacian, smart-laplacian, untangle, shape or full", 2);
    imp->SetMethod(it->second);
  }
  // The improvement's own range (ImproveParams::NumberOfIterations, the recipe's too).
  if (checked_number(a, "--iterations"))
    imp->SetNumberOfIterations(to_int(a.get("--iterations"), "--iterations"));
  if (a.has("--fixed-surface"))
    imp->SetSurfaceNodes(0);
  if (auto c = checked_number(a, "--crease-angle"))
    imp->SetCreaseAngle(*c);
  run(imp.Get(), "improve");
  vtkSmartPointer<vtkUnstructuredGrid> out = imp->GetOutput();
  rep.stages.push_back({ "improve", seconds_since(t0),
    { { "cells", double(out->GetNumberOfCells()) },
      { "points", double(out->GetNumberOfPoints()) } } });
  rep.print_last_stage();
  return out;
}

namespace
{
// --msh-version V: the writer's range (ExportOptions::MshVersion), and one of the versions.
std::optional<double> msh_version_of(const Args& a)
{
  const std::optional<double> v = checked_number(a, "--msh-version");
  if (v && std::find(std::begin(biomesh::kMshVersions), std::end(biomesh::kMshVersions), *v) ==
             std::end(biomesh::kMshVersions))
    fail("--msh-version must be 2.2 or 4.1, got " + a.get("--msh-version"), 2);
  return v;
}

// --split-interface A,B (repeatable): pairs of labels.
std::vector<std::pair<int, int>> split_interfaces_of(const Args& a)
{
  std::vector<std::pair<int, int>> pairs;
  if (a.has("--split-interface"))
    for (const auto& s : a.options.at("--split-interface"))
    {
      const auto pr = checked_labels(s, "--split-interface");
      if (pr.size() != 2)
        fail("--split-interface takes two labels A,B", 2);
      pairs.emplace_back(pr[0], pr[1]);
    }
  return pairs;
}
} // namespace

void check_output_options(const Args& a)
{
  checked_number(a, "--bins");
  msh_version_of(a);
  split_interfaces_of(a);
}

void write_output(vtkDataObject* data, const std::string& path, Report& rep, const Args* a)
{
  const auto t0 = Clock::now();
  std::string error;
  const int format = vtkBioMeshMeshWriter::FormatForFileName(path);
  if (format != vtkBioMeshMeshWriter::AUTO && vtkUnstructuredGrid::SafeDownCast(data))
  {
    // Solver formats.
    vtkNew<vtkBioMeshMeshWriter> w;
    biomesh::io::MessageCapture cap;
    cap.watch(w);
    w->SetInputData(data);
    w->SetFileName(path.c_str());
    if (a && a->has("--per-interface"))
      w->SetPerInterface(1);
    if (a)
    {
      if (auto v = msh_version_of(*a))
        w->SetMshVersion(*v);
      for (const auto& pr : split_interfaces_of(*a))
        w->AddSplitInterface(pr.first, pr.second);
    }
    w->Write();
    if (!cap.errors().empty())
      fail(cap.errors());
  }
  else if (!biomesh::io::write_data(data, path, error))
    fail(error);
  rep.stages.push_back({ "write", seconds_since(t0), {} });
  rep.print_last_stage();
}

std::string output_of(const Args& a, const char* needExt)
{
  if (!a.has("-o"))
    fail(std::string("missing -o OUT") + needExt, 2);
  return a.get("-o");
}

// The start of the commands that take one MESH and write OUT.vtu: reads the mesh (tets or
// hexes with cells) and records the read stage.
vtkSmartPointer<vtkUnstructuredGrid> read_mesh_command(
  const Args& a, const char* command, Report& rep)
{
  if (a.positional.size() != 1)
    fail(std::string(command) + " takes one MESH", 2);
  rep.command = command;
  rep.input = a.positional[0];
  rep.output = output_of(a, ".vtu");
  const auto t0 = Clock::now();
  std::string error;
  vtkSmartPointer<vtkDataObject> d = biomesh::io::read_data(rep.input, error);
  if (!d)
    fail(error);
  vtkSmartPointer<vtkUnstructuredGrid> mesh = vtkUnstructuredGrid::SafeDownCast(d);
  if (!mesh || mesh->GetNumberOfCells() == 0)
    fail("'" + rep.input + "' is not a mesh with cells (a .vtu or legacy .vtk unstructured grid)");
  rep.stages.push_back(
    { "read", seconds_since(t0), { { "cells", double(mesh->GetNumberOfCells()) } } });
  rep.print_last_stage();
  return mesh;
}
} // namespace cli
