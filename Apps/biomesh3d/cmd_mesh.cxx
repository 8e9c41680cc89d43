// biomesh3d quality, improve, refine, export and phantom: the commands on a mesh or a phantom.
#include <vtkCellType.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "biomesh_io.h"
#include "commands.h"
#include "hex_refine.h"
#include "io.h"
#include "options.h"
#include "phantom.h"
#include "report.h"
#include "tet_refine.h"
#include "vtkBioMeshMeshWriter.h"
#include "vtkBioMeshPhantomSource.h"
#include "vtkBioMeshRefineHex.h"
#include "vtkBioMeshRefineTet.h"

namespace cli
{
int cmd_quality(const Args& a)
{
  if (a.positional.size() != 1)
    fail(std::string("quality takes one MESH"), 2);
  Report rep;
  rep.command = "quality";
  rep.input = a.positional[0];
  const auto t0 = Clock::now();
  std::string error;
  vtkSmartPointer<vtkDataObject> d = biomesh::io::read_data(rep.input, error);
  if (!d)
    fail(error);
  vtkUnstructuredGrid* mesh = vtkUnstructuredGrid::SafeDownCast(d);
  if (!mesh)
    fail("'" + rep.input + "' is not an unstructured grid (a .vtu or legacy .vtk mesh)");
  if (mesh->GetNumberOfCells() == 0)
    fail("'" + rep.input + "' holds no cells");
  rep.stages.push_back(
    { "read", seconds_since(t0), { { "cells", double(mesh->GetNumberOfCells()) } } });
  rep.print_last_stage();
  quality_stage(mesh, a, rep, "quality");
  print_quality(rep.quality);
  if (a.has("--report"))
    rep.write_json(a.get("--report"));
  return 0;
}

int cmd_improve(const Args& a)
{
  Report rep;
  vtkSmartPointer<vtkUnstructuredGrid> mesh = read_mesh_command(a, "improve", rep);
  quality_stage(mesh, a, rep, "quality before");
  rep.qualityBefore = rep.quality;
  vtkSmartPointer<vtkUnstructuredGrid> out = improve_stage(mesh, a, rep);
  quality_stage(out, a, rep, "quality");
  write_output(out, rep.output, rep);
  print_before_after(rep, "improvement");
  if (a.has("--report"))
    rep.write_json(a.get("--report"));
  return 0;
}

int cmd_refine(const Args& a)
{
  Report rep;
  vtkSmartPointer<vtkUnstructuredGrid> mesh = read_mesh_command(a, "refine", rep);
  const int type = mesh->GetCellType(0);
  const bool hex = type == VTK_HEXAHEDRON || type == VTK_VOXEL;
  if (!hex && type != VTK_TETRA)
    fail("refine needs a tet or hex mesh (cell 0 is of VTK type " + std::to_string(type) + ")");
  if (!a.has("--materials") && !a.has("--near") && !a.has("--mark-array"))
    fail("refine needs --materials, --near or --mark-array to say what to refine", 2);
  quality_stage(mesh, a, rep, "quality before");
  rep.qualityBefore = rep.quality;
  vtkNew<vtkBioMeshRefineTet> rt;
  vtkNew<vtkBioMeshRefineHex> rh;
  vtkBioMeshRefineBase* r = hex ? static_cast<vtkBioMeshRefineBase*>(rh) : rt;
  r->SetInputData(mesh);
  for (int m :
    a.has("--materials") ? checked_labels(a.get("--materials"), "--materials") : std::vector<int>())
    r->AddMaterial(m);
  if (a.has("--near"))
    for (const auto& s : a.options.at("--near"))
    {
      const auto p = to_list(s, "--near");
      if (p.size() != 4)
        fail("--near takes X,Y,Z,R", 2);
      check_option("--near's radius R", *option("--near").core, p[3]);
      r->AddSphere(p[0], p[1], p[2], p[3]);
    }
  if (a.has("--mark-array"))
    r->SetMarkArrayName(a.get("--mark-array"));
  if (a.has("--levels"))
  {
    const int n = to_int(a.get("--levels"), "--levels");
    check_option(hex ? "--levels (hexes)" : "--levels (tets)",
      hex ? biomesh::HexRefineParams::NumberOfLevels : biomesh::TetRefineParams::NumberOfLevels, n);
    r->SetNumberOfLevels(n);
  }
  if (a.has("--scheme") || a.has("--smooth"))
  {
    if (!hex)
      fail(
        "--scheme and --smooth apply to hex meshes; tets are refined by longest-edge bisection", 2);
    const std::string sc = a.get("--scheme", "auto");
    if (sc == "auto")
      rh->SetScheme(vtkBioMeshRefineHex::AUTOMATIC);
    else if (sc == "convex")
      rh->SetScheme(vtkBioMeshRefineHex::CONVEX);
    else if (sc == "node")
      rh->SetScheme(vtkBioMeshRefineHex::NODE);
    else
      fail("--scheme must be auto, convex or node", 2);
    rh->SetSmooth(a.has("--smooth"));
  }
  const auto t1 = Clock::now();
  if (hex)
    run(rh.Get(), "refine");
  else
    run(rt.Get(), "refine");
  vtkSmartPointer<vtkUnstructuredGrid> out =
    vtkUnstructuredGrid::SafeDownCast(r->GetOutputDataObject(0));
  Stage st{ "refine", seconds_since(t1),
    { { "cells", double(out->GetNumberOfCells()) },
      { "points", double(out->GetNumberOfPoints()) } } };
  if (hex)
  {
    st.counts.push_back(
      { "scheme_convex", rh->GetSchemeUsed() == vtkBioMeshRefineHex::CONVEX ? 1.0 : 0.0 });
    rep.notes.push_back(
      { "scheme", rh->GetSchemeUsed() == vtkBioMeshRefineHex::CONVEX ? "convex" : "node" });
  }
  rep.stages.push_back(st);
  rep.print_last_stage();
  quality_stage(out, a, rep, "quality");
  write_output(out, rep.output, rep);
  print_before_after(rep, "refinement");
  if (a.has("--report"))
    rep.write_json(a.get("--report"));
  return 0;
}

int cmd_export(const Args& a)
{
  if (a.positional.size() != 1)
    fail("export takes one MESH", 2);
  Report rep;
  rep.command = "export";
  rep.input = a.positional[0];
  rep.output = output_of(a, ".msh");
  std::string error;
  const auto t0 = Clock::now();
  vtkSmartPointer<vtkDataObject> d = biomesh::io::read_data(rep.input, error);
  if (!d)
    fail(error);
  vtkUnstructuredGrid* mesh = vtkUnstructuredGrid::SafeDownCast(d);
  if (!mesh)
    fail("'" + rep.input + "' is not an unstructured grid");
  rep.stages.push_back(
    { "read", seconds_since(t0), { { "cells", double(mesh->GetNumberOfCells()) } } });
  rep.print_last_stage();
  if (vtkBioMeshMeshWriter::FormatForFileName(rep.output) == vtkBioMeshMeshWriter::AUTO &&
      biomesh::io::extension(rep.output) != ".vtu" && biomesh::io::extension(rep.output) != ".vtk")
    fail("export writes .msh, .inp, .mesh, .node, .exo, .stl, .off, .vtp, .vtu or .vtk", 2);
  write_output(mesh, rep.output, rep, &a);
  return 0;
}

int cmd_phantom(const Args& a)
{
  if (a.positional.size() != 1)
    fail(std::string("phantom takes one NAME (") + biomesh::phantom_names + ")", 2);
  const std::string out = output_of(a, ".nrrd");
  // --dims N|NXxNYxNZ and --spacing S|SXxSYxSZ: each value in Core's range (PhantomParams).
  for (const char* opt : { "--dims", "--spacing" })
    if (a.has(opt))
    {
      std::string s = a.get(opt);
      std::replace(s.begin(), s.end(), 'x', ',');
      const std::vector<double> v = checked_list(s, opt);
      if (v.size() != 1 && v.size() != 3)
        fail(std::string(opt) + " takes one value or three (" + option(opt).metavar + ")", 2);
      if (opt == std::string("--dims"))
        for (double n : v)
          to_int(biomesh::format_param(n), opt);
    }
  const std::optional<double> seed = checked_number(a, "--seed");
  // The phantom's own default size unless --dims is given.
  std::string error;
  biomesh::PhantomParams defaults;
  if (!biomesh::parse_phantom_spec("phantom:" + a.positional[0], defaults, error))
    fail(error);
  // Without --spacing the spec leaves it out: the phantom's default for its dims
  // (phantom_default_spacing: 1, or the thorax's 358.4 x 358.4 x 277.5 mm box).
  const std::string dims0 = std::to_string(defaults.dims[0]) + "x" +
                            std::to_string(defaults.dims[1]) + "x" +
                            std::to_string(defaults.dims[2]);
  std::string spec = "phantom:" + a.positional[0] + ":" + a.get("--dims", dims0) +
                     (a.has("--spacing") ? ":" + a.get("--spacing") : std::string());
  vtkSmartPointer<vtkImageData> image;
  if (seed)
  {
    vtkNew<vtkBioMeshPhantomSource> src;
    // Parse through the spec reader for validation, then re-run with the seed.
    image = biomesh::io::read_label_image(spec, error);
    if (!image)
      fail(error);
    int dims[3];
    image->GetDimensions(dims);
    src->SetPhantomType(int(defaults.type));
    src->SetDimensions(dims);
    src->SetSpacing(image->GetSpacing());
    src->SetSeed(to_int(a.get("--seed"), "--seed"));
    src->Update();
    image = src->GetOutput();
  }
  else
  {
    image = biomesh::io::read_label_image(spec, error);
  }
  if (!image)
    fail(error);
  if (!biomesh::io::write_data(image, out, error))
    fail(error);
  int dims[3];
  image->GetDimensions(dims);
  std::printf("wrote %s: %d x %d x %d voxels\n", out.c_str(), dims[0], dims[1], dims[2]);
  return 0;
}
} // namespace cli
