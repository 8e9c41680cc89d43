// biomesh3d hex: hexes from a label grid, and/or conformal to surfaces by layer insertion.
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "biomesh_io.h"
#include "commands.h"
#include "hex_from_labels.h"
#include "hex_layer_insertion.h"
#include "io.h"
#include "options.h"
#include "report.h"
#include "vtkBioMeshConvert.h"
#include "vtkBioMeshHexFromLabels.h"
#include "vtkBioMeshHexLayerInsertion.h"
#include "vtkBioMeshMeshWriter.h"

namespace cli
{
// Hex meshes: from a label grid, and/or conformal to surfaces by layer insertion.
int cmd_hex(const Args& a)
{
  Report rep;
  rep.command = "hex";
  rep.output = output_of(a, ".vtu");
  const bool surfaces = a.has("--surface");
  if (a.positional.size() > 1 || (a.positional.empty() && !surfaces))
    fail("hex takes one LABELS volume, or --surface S.vtp with --cell-size H", 2);
  const std::string ext = biomesh::io::extension(rep.output);
  if (ext != ".vtu" && ext != ".vtk" &&
      vtkBioMeshMeshWriter::FormatForFileName(rep.output) == vtkBioMeshMeshWriter::AUTO)
    fail(
      "hex writes .vtu, .vtk, .msh, .inp, .mesh, .exo, .stl, .off or .vtp, not '" + ext + "'", 2);
  if (a.positional.empty() && a.has("--threshold"))
    fail("--threshold applies to a LABELS volume; hex --surface alone reads none", 2);
  // The numeric options, checked against their ranges before any stage runs.
  const std::optional<double> resample = checked_number(a, "--resample");
  const std::optional<double> background = checked_number(a, "--background");
  const std::vector<int> keepLabels =
    a.has("--keep") && !surfaces ? checked_labels(a.get("--keep"), "--keep") : std::vector<int>();
  const std::optional<double> cellSize = checked_number(a, "--cell-size");
  const std::optional<double> offset = checked_number(a, "--offset");
  const std::optional<double> rings = checked_number(a, "--rings");
  const std::string keep = a.get("--keep", "inside");
  if (surfaces && keep != "inside" && keep != "outside" && keep != "both")
    fail("--keep takes inside, outside or both", 2);
  const std::string cut = a.get("--intersected", "inside");
  if (cut != "inside" && cut != "outside")
    fail("--intersected takes inside or outside", 2);
  std::optional<int> iterations;
  if (surfaces && a.has("--iterations"))
  {
    // The layers' improvement (the hexes from labels take ImproveParams' range: improve_stage).
    iterations = to_int(a.get("--iterations"), "--iterations");
    check_option(
      "--iterations (hex layers)", biomesh::LayerInsertionParams::NumberOfIterations, *iterations);
  }
  vtkSmartPointer<vtkUnstructuredGrid> mesh;
  if (!a.positional.empty())
  {
    rep.input = a.positional[0];
    vtkSmartPointer<vtkImageData> image = read_input(rep.input, rep, threshold_of(a));
    const auto t0 = Clock::now();
    vtkNew<vtkBioMeshHexFromLabels> hx;
    hx->SetInputData(image);
    if (resample)
      hx->SetResampleFactor(to_int(a.get("--resample"), "--resample"));
    if (background)
      hx->SetBackgroundLabel(to_int(a.get("--background"), "--background"));
    for (int l : keepLabels)
      hx->AddKeepLabel(l);
    if (surfaces)
      hx->IncludeBackgroundOn(); // the layers need the grid on both sides of the surface
    run(hx.Get(), "hex from labels");
    mesh = hx->GetOutput();
    rep.stages.push_back({ "hex from labels", seconds_since(t0),
      { { "hexes", double(mesh->GetNumberOfCells()) },
        { "points", double(mesh->GetNumberOfPoints()) } } });
    rep.print_last_stage();
  }
  if (surfaces)
  {
    const auto& files = a.options.at("--surface");
    std::vector<vtkSmartPointer<vtkPolyData>> surf;
    double lo[3] = { 1e300, 1e300, 1e300 }, hi[3] = { -1e300, -1e300, -1e300 };
    for (const std::string& f : files)
    {
      std::string error;
      vtkSmartPointer<vtkDataObject> d = biomesh::io::read_data(f, error);
      if (!d)
        fail(error);
      vtkPolyData* pd = vtkPolyData::SafeDownCast(d);
      if (!pd || pd->GetNumberOfPolys() == 0)
        fail("'" + f + "' is not a surface with polygons (write one with biomesh3d surface)");
      double b[6];
      pd->GetBounds(b);
      for (int k = 0; k < 3; ++k)
      {
        lo[k] = std::min(lo[k], b[2 * k]);
        hi[k] = std::max(hi[k], b[2 * k + 1]);
      }
      surf.push_back(pd);
    }
    if (rep.input.empty())
      rep.input = files[0];
    if (!mesh)
    {
      if (!cellSize)
        fail("hex --surface needs --cell-size H (the edge of the grid's cubes)", 2);
      const double h = *cellSize;
      const auto t0 = Clock::now();
      biomesh::VolumeMesh grid;
      try
      {
        grid = biomesh::regular_hex_grid({ lo[0] - 2 * h, lo[1] - 2 * h, lo[2] - 2 * h },
          { hi[0] + 2 * h, hi[1] + 2 * h, hi[2] + 2 * h }, h);
      }
      catch (const std::exception& e)
      {
        fail(e.what());
      }
      mesh = vtkSmartPointer<vtkUnstructuredGrid>::New();
      biomesh::vtkconv::volume_to_ugrid(grid, mesh);
      rep.stages.push_back({ "grid", seconds_since(t0),
        { { "hexes", double(mesh->GetNumberOfCells()) }, { "cell size", h } } });
      rep.print_last_stage();
    }
    for (size_t i = 0; i < surf.size(); ++i)
    {
      const auto t0 = Clock::now();
      vtkNew<vtkBioMeshHexLayerInsertion> ins;
      ins->SetInputData(mesh);
      ins->SetSurfaceData(surf[i]);
      ins->SetIntersectedSide(cut == "inside" ? 1 : 2);
      if (!a.positional.empty())
        ins->SetMaterialsToRegions(); // the label grid's materials follow the surfaces
      else
      {
        // Surface k (from 1): its inside becomes material k; the first surface's outside 0.
        ins->SetSide1Label(int(i) + 1);
        ins->SetSide2Label(i == 0 ? 0 : -1);
      }
      if (i == 0 && keep != "both")
        ins->SetKeep(keep == "inside" ? vtkBioMeshHexLayerInsertion::KEEP_SIDE1
                                      : vtkBioMeshHexLayerInsertion::KEEP_SIDE2);
      if (a.has("--no-improve"))
        ins->ImproveOff();
      if (offset)
        ins->SetOffset(*offset);
      if (rings)
        ins->SetRings(to_int(a.get("--rings"), "--rings"));
      if (iterations)
        ins->SetNumberOfIterations(*iterations);
      run(ins.Get(), "hex layer insertion");
      mesh = ins->GetOutput();
      rep.stages.push_back({ "layers along " + files[i], seconds_since(t0),
        { { "hexes", double(mesh->GetNumberOfCells()) },
          { "points", double(mesh->GetNumberOfPoints()) } } });
      if (ins->GetNeckRadius() > 0)
      {
        // Pinches (non-manifold edges or vertices): surface nodes on their necks, off the surface.
        auto& f = rep.stages.back().counts;
        f.push_back({ "neck nodes", double(ins->GetNeckNodes()) });
        f.push_back({ "neck radius", ins->GetNeckRadius() });
        f.push_back({ "max neck offset", ins->GetMaxNeckOffset() });
      }
      rep.print_last_stage();
    }
  }
  else if (a.has("--improve"))
  {
    rep.qualityBefore = nullptr;
    quality_stage(mesh, a, rep, "quality before");
    rep.qualityBefore = rep.quality;
    mesh = improve_stage(mesh, a, rep);
  }
  quality_stage(mesh, a, rep, "quality");
  write_output(mesh, rep.output, rep, &a);
  print_quality(rep.quality);
  std::printf("\npeak memory: %.0f MiB\n", biomesh::io::peak_memory_mb());
  if (a.has("--report"))
    rep.write_json(a.get("--report"));
  return 0;
}
} // namespace cli
