// biomesh3d tet and surface: the tet recipe (biomesh::mesh_labels) and its surface stages, with
// the options mapped to biomesh::TetPipelineParams.
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSMPTools.h>
#include <vtkSmartPointer.h>
#include <vtkTable.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "biomesh_io.h"
#include "commands.h"
#include "io.h"
#include "options.h"
#include "report.h"
#include "tet_pipeline.h"
#include "union_find.h"
#include "vtkBioMeshConvert.h"
#include "vtkBioMeshLabelsToTets.h"
#include "vtkBioMeshMeshWriter.h"

namespace cli
{
namespace
{
// The recipe's parameters from the options (biomesh::TetPipelineParams holds the defaults and
// the policy; the options only change them). Values are checked against the recipe's Core ranges
// with the option's name (checked_number, check_option); TetPipelineParams::validate() then
// checks the whole.
biomesh::TetPipelineParams pipeline_params(const Args& a)
{
  biomesh::TetPipelineParams p;
  const std::string extract = a.has("--extract") ? a.get("--extract") : "stairstep";
  if (extract != "stairstep" && extract != "nets")
    fail("--extract takes stairstep or nets, not '" + extract + "'", 2);
  p.extraction = extract == "nets" ? biomesh::SurfaceExtraction::SurfaceNets
                                   : biomesh::SurfaceExtraction::StairStep;
  if (checked_number(a, "--resample"))
    p.resample = to_int(a.get("--resample"), "--resample");
  if (checked_number(a, "--background"))
    p.background = to_int(a.get("--background"), "--background");
  if (a.has("--keep"))
    for (int l : checked_labels(a.get("--keep"), "--keep"))
      p.keep.push_back(int32_t(l));
  if (checked_number(a, "--nets-iterations"))
    p.nets_iterations = to_int(a.get("--nets-iterations"), "--nets-iterations");
  // Surface nets are already smooth: no fairing unless asked for with --fair-iterations.
  if (a.has("--square-faces"))
  {
    const std::string sq = a.get("--square-faces");
    if (sq != "auto" && sq != "on" && sq != "off")
      fail("--square-faces takes auto, on or off, not '" + sq + "'", 2);
    p.square_faces = sq == "on"
                       ? biomesh::SquareFaces::On
                       : (sq == "off" ? biomesh::SquareFaces::Off : biomesh::SquareFaces::Auto);
  }
  if (a.has("--no-fair"))
    p.fair = biomesh::Toggle::Off;
  else if (a.has("--fair-iterations"))
    p.fair = biomesh::Toggle::On;
  if (checked_number(a, "--fair-iterations"))
    p.fair_params.iterations = to_int(a.get("--fair-iterations"), "--fair-iterations");
  // Remeshing replaces decimation (unless --decimate is given as well).
  p.remesh = a.has("--remesh");
  if (a.has("--no-decimate"))
    p.decimate = biomesh::Toggle::Off;
  else if (a.has("--decimate"))
    p.decimate = biomesh::Toggle::On;
  if (auto r = checked_number(a, "--decimate"))
    p.decimate_params.target_reduction = *r;
  if (auto d = checked_number(a, "--decimate-min-angle"))
    p.decimate_params.min_angle = *d;
  if (auto d = checked_number(a, "--decimate-finish-angle"))
    p.decimate_params.finish_angle = *d;
  if (checked_number(a, "--decimate-blocks"))
    p.decimate_params.blocks = to_int(a.get("--decimate-blocks"), "--decimate-blocks");
  if (auto d = checked_number(a, "--decimate-max-edge"))
    p.decimate_params.max_edge = *d;
  if (auto d = checked_number(a, "--decimate-thickness"))
    p.decimate_params.thickness_factor = *d;
  if (auto w = checked_number(a, "--min-wedge"))
    p.fair_params.wedge.material_deg = p.decimate_params.wedge.material_deg = *w;
  if (p.remesh)
  {
    // --remesh EDGE in voxels of the (resampled) image; the smallest spacing is one voxel.
    const std::string v = a.get("--remesh");
    const double voxels = v.empty() ? 2.0 : to_double(v, "--remesh");
    check_option("--remesh", *option("--remesh").core, voxels);
    p.remesh_edge = voxels;
  }
  if (auto ad = checked_number(a, "--remesh-adaptivity"))
    p.remesh_adaptivity = *ad;
  if (auto mx = checked_number(a, "--remesh-max-edge"))
    p.remesh_max_edge = *mx;
  p.triangles = !a.has("--quads");
  const biomesh::TetPipelinePolicy policy = biomesh::resolve_policy(p);
  if (!p.triangles && (policy.fair || policy.decimate || p.remesh))
    fail("--quads needs --no-fair and --no-decimate (fairing and decimation make triangles)", 2);

  // TetGen.
  biomesh::TetrahedralizeParams& t = p.tet;
  if (auto r = checked_number(a, "--radius-edge"))
    t.radius_edge_ratio = *r;
  if (auto d = checked_number(a, "--min-dihedral"))
    t.min_dihedral = *d;
  if (auto v = checked_number(a, "--max-volume"))
    t.max_volume = *v;
  if (a.has("--keep-boundary"))
    p.keep_boundary = biomesh::Toggle::On;
  else if (a.has("--split-boundary"))
    p.keep_boundary = biomesh::Toggle::Off;
  if (auto l = checked_number(a, "--tetgen-time-limit"))
    t.time_limit = *l;
  if (a.has("--extra-point"))
    for (const auto& s : a.options.at("--extra-point"))
    {
      const auto pt = checked_list(s, "--extra-point");
      if (pt.size() != 3)
        fail("--extra-point takes X,Y,Z", 2);
      t.extra_points.insert(t.extra_points.end(), pt.begin(), pt.end());
    }
  if (a.has("--electrode"))
    for (const auto& s : a.options.at("--electrode"))
    {
      const auto e = to_list(s, "--electrode");
      if (e.size() != 5)
        fail("--electrode takes X,Y,Z,R,SIZE (position, radius, target edge length)", 2);
      check_option("--electrode's radius R", biomesh::TetrahedralizeParams::ElectrodeRadius, e[3]);
      check_option("--electrode's SIZE", biomesh::TetrahedralizeParams::ElectrodeSize, e[4]);
      t.electrodes.push_back({ e[0], e[1], e[2], e[3], e[4] });
    }
  if (checked_number(a, "--blocks"))
    p.blocks = to_int(a.get("--blocks"), "--blocks");
  if (auto f = checked_number(a, "--interior-size"))
    p.interior_edge_factor = *f;
  t.interior_lattice = !a.has("--no-lattice");
  if (auto f = checked_number(a, "--lattice-spacing"))
    t.lattice_spacing = *f;
  if (auto f = checked_number(a, "--lattice-clearance"))
    t.lattice_clearance = *f;
  if (a.has("--material-size"))
    for (const auto& s : a.options.at("--material-size"))
    {
      const size_t c = s.find(':');
      if (c == std::string::npos)
        fail("--material-size takes LABEL:SIZE", 2);
      const double size = to_double(s.substr(c + 1), "--material-size");
      check_option("--material-size's SIZE", biomesh::TetrahedralizeParams::MaterialSize, size);
      t.size_per_material[to_int(s.substr(0, c), "--material-size")] = size;
    }
  if (auto g = checked_number(a, "--gradation"))
    t.gradation = *g;

  // Checks and improvement.
  p.agreement = !a.has("--no-agreement");
  p.improve = !a.has("--no-improve");
  p.fallback = !a.has("--no-fallback");
  if (a.has("--method"))
  {
    const std::string m = a.get("--method");
    const std::map<std::string, biomesh::ImproveMethod> methods = {
      { "laplacian", biomesh::ImproveMethod::Laplacian },
      { "smart-laplacian", biomesh::ImproveMethod::SmartLaplacian },
      { "untangle", biomesh::ImproveMethod::Untangle }, { "shape", biomesh::ImproveMethod::Shape },
      { "full", biomesh::ImproveMethod::Full }
    };
    auto it = methods.find(m);
    if (it == methods.end())
      fail("--method must be laplacian, smart-laplacian, untangle, shape or full", 2);
    p.improve_params.method = it->second;
  }
  if (checked_number(a, "--iterations"))
    p.improve_params.iterations = to_int(a.get("--iterations"), "--iterations");
  if (a.has("--fixed-surface"))
    p.improve_params.surface_nodes = biomesh::SurfaceNodes::Fixed;
  if (auto c = checked_number(a, "--crease-angle"))
    p.improve_params.crease_angle = *c;
  if (auto e = checked_number(a, "--envelope"))
    p.envelope = *e;
  try
  {
    p.validate();
  }
  catch (const std::exception& e)
  {
    fail(e.what(), 2);
  }
  return p;
}

// The surface check's table (what would make TetGen fail), as the filter's summary lists it.
void print_surface_check(const biomesh::SurfaceCheckReport& c)
{
  std::printf("\nsurface check\n");
  for (const biomesh::SurfaceCheckRow& row : biomesh::summary_rows(c))
    std::printf("  %-40s %10lld%s\n", row.check, (long long)row.count,
      row.blocks_tetgen ? "  (blocks TetGen)" : "");
}

// The pipeline's stages as the report records and prints them.
biomesh::StageFn stage_printer(Report& rep)
{
  return [&rep](const biomesh::PipelineStage& s)
  {
    rep.stages.push_back({ s.name, s.seconds, s.counts });
    rep.print_last_stage();
  };
}

void print_warnings(const biomesh::TetPipelineReport& r)
{
  for (const std::string& w : r.warnings)
    std::fprintf(stderr, "biomesh3d: warning: %s\n", w.c_str());
}

// Per label of a label volume: voxels, 6-connected components and thickness: the largest,
// over the label's voxels, of the shortest run of that label through the voxel along x, y or
// z (1 for a one-voxel sheet or tube, 3 for a three-voxel one; a label whose thickness is at
// most 3 is a thin structure everywhere; runs are counted up to 255). Components are unions of
// row runs (x) that overlap a run of the same label in the previous row or slice.
template <class View>
std::map<int, std::array<int64_t, 3>> label_stats(const View& v)
{
  const int64_t nx = v.dims[0], ny = v.dims[1], nz = v.dims[2], n = v.voxel_count();
  struct Run
  {
    int64_t x0, x1;
    int32_t label;
  };
  std::vector<Run> runs;
  std::vector<int64_t> rowStart(size_t(ny * nz + 1), 0);
  std::vector<uint8_t> minRun(static_cast<size_t>(n)), run(static_cast<size_t>(n));
  for (int64_t r = 0; r < ny * nz; ++r)
  {
    rowStart[size_t(r)] = int64_t(runs.size());
    const auto* row = v.labels + r * nx;
    for (int64_t x = 0; x < nx;)
    {
      int64_t e = x + 1;
      while (e < nx && row[e] == row[x])
        ++e;
      runs.push_back({ x, e, int32_t(row[x]) });
      std::fill(minRun.begin() + r * nx + x, minRun.begin() + r * nx + e,
        uint8_t(std::min<int64_t>(e - x, 255)));
      x = e;
    }
  }
  rowStart[size_t(ny * nz)] = int64_t(runs.size());
  biomesh::UnionFind uf(int64_t(runs.size()));
  auto join = [&](int64_t ra, int64_t rb)
  {
    int64_t a = rowStart[size_t(ra)], b = rowStart[size_t(rb)];
    const int64_t ae = rowStart[size_t(ra + 1)], be = rowStart[size_t(rb + 1)];
    while (a < ae && b < be)
    {
      const Run &p = runs[size_t(a)], &q = runs[size_t(b)];
      if (p.label == q.label && p.x0 < q.x1 && q.x0 < p.x1)
        uf.unite(a, b);
      if (p.x1 < q.x1)
        ++a;
      else
        ++b;
    }
  };
  for (int64_t k = 0; k < nz; ++k)
    for (int64_t j = 0; j < ny; ++j)
    {
      const int64_t r = j + ny * k;
      if (j > 0)
        join(r, r - 1);
      if (k > 0)
        join(r, r - ny);
    }
  // Runs along y and z, row by row in memory order: counts up the axis, then the run's
  // length (its last voxel's count) carried back down.
  const auto* L = v.labels;
  for (int axis = 1; axis < 3; ++axis)
  {
    const int64_t st = axis == 1 ? nx : nx * ny;
    // Row r = j + ny k starts at r nx; it has a predecessor along the axis when j > 0 (y) or
    // k > 0 (z).
    auto hasPrev = [&](int64_t r) { return axis == 1 ? r % ny > 0 : r >= ny; };
    auto hasNext = [&](int64_t r) { return axis == 1 ? r % ny < ny - 1 : r < ny * (nz - 1); };
    for (int64_t r = 0; r < ny * nz; ++r)
    {
      const int64_t o = r * nx;
      if (!hasPrev(r))
        std::fill(run.begin() + o, run.begin() + o + nx, uint8_t(1));
      else
        for (int64_t i = o; i < o + nx; ++i)
          run[size_t(i)] = L[i] == L[i - st] ? uint8_t(std::min(run[size_t(i - st)] + 1, 255)) : 1;
    }
    for (int64_t r = ny * nz - 1; r >= 0; --r)
    {
      const int64_t o = r * nx;
      if (hasNext(r))
        for (int64_t i = o; i < o + nx; ++i)
          if (L[i] == L[i + st])
            run[size_t(i)] = run[size_t(i + st)];
      for (int64_t i = o; i < o + nx; ++i)
        minRun[size_t(i)] = std::min(minRun[size_t(i)], run[size_t(i)]);
    }
  }
  std::map<int, std::array<int64_t, 3>> out;
  std::array<int64_t, 3>* last = nullptr;
  int lastLabel = 0;
  for (int64_t r = 0; r < ny * nz; ++r)
    for (int64_t q = rowStart[size_t(r)]; q < rowStart[size_t(r + 1)]; ++q)
    {
      const Run& u = runs[size_t(q)];
      if (!last || u.label != lastLabel)
      {
        last = &out[u.label];
        lastLabel = u.label;
      }
      (*last)[0] += u.x1 - u.x0;
      const auto* m = minRun.data() + r * nx;
      (*last)[2] = std::max<int64_t>((*last)[2], *std::max_element(m + u.x0, m + u.x1));
      if (uf.find(q) == q)
        ++(*last)[1];
    }
  return out;
}

// Connected components of each material of a tet mesh (cell array Material): tets joined
// through shared faces of tets of the same material.
std::map<int, int64_t> mesh_components(vtkUnstructuredGrid* mesh)
{
  std::map<int, int64_t> out;
  vtkDataArray* matArray = mesh->GetCellData()->GetArray("Material");
  if (!matArray)
    return out;
  const vtkIdType n = mesh->GetNumberOfCells();
  std::vector<int> mat(static_cast<size_t>(n));
  for (vtkIdType c = 0; c < n; ++c)
    mat[size_t(c)] = int(matArray->GetTuple1(c));
  // Faces as (sorted node ids packed in 63 bits, tet) when the ids fit in 21 bits each, else
  // (three ids, tet); equal keys are the two sides of one face.
  const bool packed = mesh->GetNumberOfPoints() < (vtkIdType(1) << 21);
  std::vector<std::pair<uint64_t, vtkIdType>> keys;
  std::vector<std::array<vtkIdType, 4>> faces;
  if (packed)
    keys.reserve(size_t(4 * n));
  else
    faces.reserve(size_t(4 * n));
  for (vtkIdType c = 0; c < n; ++c)
  {
    vtkIdType npts = 0;
    const vtkIdType* pts = nullptr;
    mesh->GetCellPoints(c, npts, pts);
    if (mesh->GetCellType(c) != VTK_TETRA || npts != 4)
      continue;
    for (int f = 0; f < 4; ++f)
    {
      std::array<vtkIdType, 4> t{};
      for (int q = 0, w = 0; q < 4; ++q)
        if (q != f)
          t[size_t(w++)] = pts[q];
      std::sort(t.begin(), t.begin() + 3);
      t[3] = c;
      if (packed)
        keys.emplace_back((uint64_t(t[0]) << 42) | (uint64_t(t[1]) << 21) | uint64_t(t[2]), c);
      else
        faces.push_back(t);
    }
  }
  biomesh::UnionFind uf(n);
  auto join = [&](vtkIdType a, vtkIdType b)
  {
    if (mat[size_t(a)] == mat[size_t(b)])
      uf.unite(a, b);
  };
  if (packed)
  {
    std::sort(keys.begin(), keys.end());
    for (size_t f = 1; f < keys.size(); ++f)
      if (keys[f - 1].first == keys[f].first)
        join(keys[f - 1].second, keys[f].second);
  }
  else
  {
    std::sort(faces.begin(), faces.end());
    for (size_t f = 1; f < faces.size(); ++f)
      if (std::equal(faces[f - 1].begin(), faces[f - 1].begin() + 3, faces[f].begin()))
        join(faces[f - 1][3], faces[f][3]);
  }
  for (vtkIdType c = 0; c < n; ++c)
    if (uf.find(c) == c)
      ++out[mat[size_t(c)]];
  return out;
}

} // namespace

int cmd_tet(const Args& a)
{
  if (a.positional.size() != 1)
    fail(std::string("tet takes one INPUT"), 2);
  Report rep;
  rep.command = "tet";
  rep.input = a.positional[0];
  rep.output = output_of(a, ".vtu");
  const std::string ext = biomesh::io::extension(rep.output);
  if (ext != ".vtu" && ext != ".vtk" &&
      vtkBioMeshMeshWriter::FormatForFileName(rep.output) == vtkBioMeshMeshWriter::AUTO)
    fail("tet writes .vtu, .vtk, .msh, .inp, .mesh, .node, .exo, .stl, .off or .vtp, not '" + ext +
           "'",
      2);
  const biomesh::TetPipelineParams params = pipeline_params(a);
  std::printf("biomesh3d tet %s -> %s (%s, %d threads)\n", rep.input.c_str(), rep.output.c_str(),
    vtkSMPTools::GetBackend(), vtkSMPTools::GetEstimatedNumberOfThreads());
  vtkSmartPointer<vtkImageData> image = read_input(rep.input, rep, threshold_of(a));
  if (a.has("--report"))
  {
    // The input's components and thickness per label, for the report's fidelity columns.
    const auto t0 = Clock::now();
    vtkDataArray* labels = image->GetPointData()->GetScalars();
    if (!labels && image->GetPointData()->GetNumberOfArrays() > 0)
      labels = image->GetPointData()->GetArray(0);
    if (labels)
      with_labels(image, labels, [&](const auto& v) { rep.inputLabels = label_stats(v); });
    rep.componentSeconds[0] = seconds_since(t0);
  }

  // The one recipe (biomesh::mesh_labels), run by the filter the ParaView GUI runs.
  vtkNew<vtkBioMeshLabelsToTets> tets;
  tets->SetParams(params);
  tets->QualityArraysOff(); // the solver formats and the .vtu carry Material only
  if (checked_number(a, "--bins"))
    tets->SetHistogramBins(to_int(a.get("--bins"), "--bins"));
  const biomesh::StageFn print = stage_printer(rep);
  tets->SetStageCallback(
    [&](const std::string& name, double seconds,
      const std::vector<std::pair<std::string, double>>& counts) {
      print({ name, seconds, counts });
    });
  tets->SetInputData(image);
  {
    biomesh::io::MessageCapture cap;
    cap.watch(tets);
    tets->Update();
    print_warnings(tets->GetReport());
    if (!cap.errors().empty())
    {
      const biomesh::TetPipelineReport& r = tets->GetReport();
      if (r.surface_triangles > 0 && !r.surface_check.tetgen_ready())
        print_surface_check(r.surface_check);
      fail(cap.errors());
    }
  }
  image = nullptr;
  const biomesh::TetPipelineReport& r = tets->GetReport();
  for (const auto& kv : r.materials)
    rep.materials[kv.first] = { kv.second.tet_volume, kv.second.voxel_volume,
      double(kv.second.tets) };
  if (r.has_agreement)
  {
    rep.agreement = r.agreement.fraction();
    for (const auto& kv : r.agreement.per_label)
      rep.materialVoxels[kv.first] = kv.second.first;
  }
  if (vtkTable* before = vtkTable::SafeDownCast(tets->GetOutputDataObject(4));
      before && before->GetNumberOfRows() > 0)
    rep.qualityBefore = before;
  rep.quality = vtkTable::SafeDownCast(tets->GetOutputDataObject(1));
  rep.histogram = vtkTable::SafeDownCast(tets->GetOutputDataObject(2));
  vtkUnstructuredGrid* finalMesh = tets->GetOutput();
  if (a.has("--report"))
  {
    const auto t0 = Clock::now();
    rep.meshComponents = mesh_components(finalMesh);
    rep.componentSeconds[1] = seconds_since(t0);
  }
  write_output(finalMesh, rep.output, rep, &a);

  std::printf("\nmaterials (volume in input units cubed)\n  %-8s %10s %14s %14s %10s\n", "label",
    "tets", "tet volume", "voxel volume", "diff");
  for (const auto& m : rep.materials)
  {
    std::printf("  %-8d %10.0f %14.6g %14.6g %9.4f%%\n", m.first, m.second[2], m.second[0],
      m.second[1], m.second[1] != 0 ? 100.0 * (m.second[0] - m.second[1]) / m.second[1] : 0.0);
  }
  if (rep.agreement >= 0)
    std::printf("\nlabel agreement at voxel centres: %.3f %%\n", 100.0 * rep.agreement);
  if (params.tet.electrodes.size())
    std::printf("  electrodes: %lld tets in the spheres, longest edge %.3f of the size; the whole "
                "mesh has %lld tets, a uniform mesh of the smallest size about %.0f\n",
      (long long)r.tetrahedralize.electrode_tets, r.tetrahedralize.electrode_max_edge_ratio,
      (long long)finalMesh->GetNumberOfCells(), r.tetrahedralize.uniform_equivalent_tets);
  print_before_after(rep, "improvement");
  std::printf("\npeak memory: %.0f MiB (this process), %.0f MiB (TetGen child)\n",
    biomesh::io::peak_memory_mb(), child_peak_memory_mb());
  if (a.has("--report"))
    rep.write_json(a.get("--report"));
  return 0;
}

int cmd_surface(const Args& a)
{
  if (a.positional.size() != 1)
    fail(std::string("surface takes one INPUT"), 2);
  Report rep;
  rep.command = "surface";
  rep.input = a.positional[0];
  rep.output = output_of(a, ".vtp");
  const std::string ext = biomesh::io::extension(rep.output);
  if (ext != ".vtp" && ext != ".vtk")
    fail("surface writes .vtp or .vtk, not '" + ext + "'", 2);
  biomesh::TetPipelineParams params = pipeline_params(a);
  std::printf("biomesh3d surface %s -> %s\n", rep.input.c_str(), rep.output.c_str());
  vtkSmartPointer<vtkImageData> image = read_input(rep.input, rep, threshold_of(a));
  biomesh::vtkconv::image_direction(image, params.direction);
  biomesh::SurfaceMesh surface;
  biomesh::TetPipelineReport r;
  vtkDataArray* labels = image->GetPointData()->GetScalars();
  try
  {
    std::string error;
    if (!biomesh::vtkconv::with_label_view(
          image, labels, false,
          [&](const auto& v)
          { surface = biomesh::surface_from_labels(v, params, &r, stage_printer(rep)); },
          error))
      fail(error);
  }
  catch (const biomesh::TopologyError& e)
  {
    print_warnings(r);
    print_surface_check(r.surface_check);
    fail(e.what());
  }
  catch (const std::exception& e)
  {
    print_warnings(r);
    fail(e.what());
  }
  print_warnings(r);
  vtkNew<vtkPolyData> out;
  biomesh::vtkconv::surface_to_polydata(surface, out);
  const biomesh::TetPipelinePolicy policy = biomesh::resolve_policy(params);
  if (policy.fair || policy.decimate || params.remesh) // as the fairing and decimation filters
    biomesh::vtkconv::add_vertex_kinds(surface, out);
  write_output(out, rep.output, rep);
  if (a.has("--report"))
    rep.write_json(a.get("--report"));
  return 0;
}
} // namespace cli
