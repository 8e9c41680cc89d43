#include "tet_pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <set>

#include "errors.h"
#include "memory_budget.h"
#include "stair_step_surface.h"
#include "surface_topology.h"

namespace biomesh
{
namespace
{
using Clock = std::chrono::steady_clock;

// Records a stage in the report and tells the caller.
struct Stages
{
  TetPipelineReport* report;
  const StageFn& on_stage;
  void add(
    const std::string& name, double seconds, std::vector<std::pair<std::string, double>> counts)
  {
    PipelineStage s{ name, seconds, std::move(counts) };
    if (on_stage)
      on_stage(s);
    if (report)
      report->stages.push_back(std::move(s));
  }
  void warn(const std::string& w)
  {
    if (report)
      report->warnings.push_back(w);
  }
};

bool is_identity(const std::array<double, 9>& d)
{
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (std::abs(d[size_t(3 * i + j)] - (i == j ? 1.0 : 0.0)) > 1e-12)
        return false;
  return true;
}

// The image's direction about its origin, as vtkBioMeshConvert's apply_image_direction.
void apply_direction(
  SurfaceMesh& s, const std::array<double, 9>& d, const std::array<double, 3>& origin)
{
  if (is_identity(d))
    return;
  for (int64_t p = 0; p < s.point_count(); ++p)
  {
    double x[3];
    for (int a = 0; a < 3; ++a)
      x[a] = s.points[size_t(3 * p + a)] - origin[size_t(a)];
    for (int a = 0; a < 3; ++a)
      s.points[size_t(3 * p + a)] = d[size_t(3 * a)] * x[0] + d[size_t(3 * a + 1)] * x[1] +
                                    d[size_t(3 * a + 2)] * x[2] + origin[size_t(a)];
  }
}

// Labels of the input that have no face in the surface (stray voxels removed by the majority
// vote, labels not kept): worth a warning, the user may not expect them to vanish.
template <typename T>
void warn_vanished_labels(const LabelView<T>& labels, const SurfaceMesh& surface,
  const TetPipelineParams& p, Stages& stages)
{
  const std::vector<int32_t> present = surface_labels(surface);
  for (const LabelCount& h : label_histogram(labels))
  {
    if (h.label == p.background || std::binary_search(present.begin(), present.end(), h.label))
      continue;
    stages.warn("label " + std::to_string(h.label) + " (" + std::to_string(h.voxels) +
                " voxels) is not in the surface: " +
                (!p.keep.empty()   ? "it was not among the labels kept"
                  : p.resample > 1 ? "it vanished in the majority vote of the resampling"
                                   : "it has no interface"));
  }
}

// The labels as meshed: the view itself, or a copy when labels are kept or resampled.
template <typename T, class F>
auto with_meshed_labels(const LabelView<T>& labels, const TetPipelineParams& p, F&& f)
{
  if (p.keep.empty() && p.resample == 1)
    return f(labels);
  LabelVolume v = to_volume(labels);
  if (!p.keep.empty())
    keep_labels(v, p.keep, p.background);
  if (p.resample > 1)
  {
    ResampleParams rp;
    rp.factor = p.resample;
    rp.background = p.background;
    v = resample_majority(v, rp);
  }
  return f(view_of(v));
}
} // namespace

TetPipelinePolicy resolve_policy(const TetPipelineParams& p)
{
  TetPipelinePolicy r;
  const bool nets = p.extraction == SurfaceExtraction::SurfaceNets;
  r.fair = p.fair == Toggle::Auto ? !nets : p.fair == Toggle::On;
  r.decimate = p.decimate == Toggle::Auto ? !p.remesh : p.decimate == Toggle::On;
  r.keep_boundary =
    p.keep_boundary == Toggle::Auto ? r.decimate || p.remesh : p.keep_boundary == Toggle::On;
  if (p.interior_edge_factor >= 0)
    r.interior_edge_factor = p.interior_edge_factor;
  else
    r.interior_edge_factor = p.tet.max_volume == 0 && (r.decimate || p.remesh) ? 1.6 : 0.0;
  return r;
}

template <typename T>
SurfaceMesh surface_from_labels(const LabelView<T>& labels, const TetPipelineParams& p,
  TetPipelineReport* report, const StageFn& on_stage, std::map<int32_t, double>* voxel_volumes,
  const ProgressFn& progress)
{
  p.validate();
  ProgressRange prog(progress);
  Stages stages{ report, on_stage };
  const TetPipelinePolicy policy = resolve_policy(p);
  const bool nets = p.extraction == SurfaceExtraction::SurfaceNets;
  auto t0 = Clock::now();
  SurfaceMesh surface;
  // The stair-step surface encloses the voxel volumes exactly: measure them there (for nets
  // before the surface is replaced, outside the timed extraction).
  auto measure = [&]()
  {
    if (!voxel_volumes)
      return;
    const std::vector<int32_t> ls = surface_labels(surface);
    const std::vector<double> vols = material_volumes(surface, ls);
    for (size_t i = 0; i < ls.size(); ++i)
      (*voxel_volumes)[ls[i]] = vols[i];
  };
  StairStepParams sp;
  sp.background = p.background;
  sp.keep = p.keep;
  sp.resample = p.resample;
  sp.triangles = p.triangles;
  // (Surface nets only measure the voxel volumes on the stair-step surface: the whole faces.)
  sp.square_faces = nets ? SquareFaces::Off : p.square_faces;
  sp.auto_angle = p.decimate_params.finish_angle > 0 ? p.decimate_params.finish_angle
                                                     : p.decimate_params.min_angle;
  if (!nets || voxel_volumes)
    surface = stair_step_surface(labels, sp, prog.sub(0.0, 0.05));
  if (nets)
  {
    measure();
    SurfaceNetsParams np;
    np.background = p.background;
    np.keep = p.keep;
    np.resample = p.resample;
    np.iterations = p.nets_iterations;
    np.triangles = p.triangles;
    t0 = Clock::now();
    surface = surface_nets(to_volume(labels), np, nullptr, prog.sub(0.0, 0.1));
  }
  apply_direction(surface, p.direction, labels.origin);
  warn_vanished_labels(labels, surface, p, stages);
  if (surface.face_count() == 0)
    throw InvalidInputError("the surface is empty: after resampling and label selection the "
                            "volume holds a single label, so there is no interface to mesh");
  stages.add(nets ? "surface nets" : "stair-step surface", seconds_since(t0),
    { { "triangles", double(surface.face_count()) }, { "points", double(surface.point_count()) } });
  if (!nets)
    measure();

  if (policy.fair)
  {
    t0 = Clock::now();
    FairParams fp = p.fair_params;
    fp.wedge.background = p.background;
    FairReport fr;
    surface = fair(surface, fp, &fr, prog.sub(0.1, 0.3));
    // The fairing's freed temporaries go back to the system before the decimation allocates
    // (the real liver: 364 -> 218 MB resident between the two; the decimation's own peak,
    // +370 MB for 550 k triangles in two blocks, is what sets the process peak: 612 -> 600 MB).
    release_free_memory();
    const int64_t left = fr.reverted_vertices - fr.resmoothed_vertices;
    if (left > 0)
      stages.warn("fair: " + std::to_string(left) +
                  " vertices were put back where they were, because moving them made triangles "
                  "intersect or wedges too thin (thin structures)");
    stages.add("fair", seconds_since(t0),
      { { "triangles", double(surface.face_count()) }, { "iterations", double(fp.iterations) } });
  }
  if (policy.decimate)
  {
    t0 = Clock::now();
    DecimateParams dp = p.decimate_params;
    dp.wedge.background = p.background;
    for (int k = 0; k < 3; ++k)
      dp.voxel_spacing[size_t(k)] = labels.spacing[size_t(k)] * double(p.resample);
    DecimateReport dr;
    surface = decimate(surface, dp, &dr, prog.sub(0.3, 0.6));
    if (dr.small_angle_faces > 0)
      stages.warn("decimate: " + std::to_string(dr.small_angle_faces) + " triangles remain below " +
                  std::to_string(int(dp.min_angle)) +
                  " degrees (between vertices that cannot move)");
    stages.add("decimate", seconds_since(t0),
      { { "triangles", double(surface.face_count()) }, { "points", double(surface.point_count()) },
        { "volume_offset", dr.volume_offset },
        { "volume_held_vertices", double(dr.volume_held_vertices) },
        { "blocks", double(dr.blocks) }, { "block_axis", double(dr.block_axis) },
        { "seconds_setup", dr.seconds_setup }, { "seconds_collapse", dr.seconds_collapse },
        { "seconds_cleanup", dr.seconds_cleanup }, { "seconds_check", dr.seconds_check },
        { "seconds_volume", dr.seconds_volume }, { "max_error", dr.max_error_used },
        { "rejected_error", double(dr.rejected_error) },
        { "rejected_thickness", double(dr.rejected_thickness) },
        { "rejected_angle", double(dr.rejected_angle) },
        { "rejected_wedge", double(dr.rejected_wedge) },
        { "rejected_normal", double(dr.rejected_normal) },
        { "rejected_length", double(dr.rejected_length) },
        { "rejected_topology", double(dr.rejected_topology) },
        { "rejected_intersection", double(dr.rejected_intersection) } });
  }
  if (p.remesh)
  {
    t0 = Clock::now();
    // The target edge in voxels of the (resampled) image; the smallest spacing is one voxel.
    const double voxel =
      std::min({ labels.spacing[0], labels.spacing[1], labels.spacing[2] }) * double(p.resample);
    RemeshParams rp;
    rp.target_edge = p.remesh_edge * voxel;
    rp.adaptivity = p.remesh_adaptivity;
    if (p.remesh_max_edge > 0)
      rp.max_edge = p.remesh_max_edge * voxel;
    surface = remesh(surface, rp, nullptr, prog.sub(0.3, 0.6));
    stages.add("remesh", seconds_since(t0),
      { { "triangles", double(surface.face_count()) },
        { "points", double(surface.point_count()) } });
  }

  if (!p.triangles)
    return surface; // quads: for looking at, not for TetGen (the check needs triangles)
  // The surface check: refuse to call TetGen on a surface it would fail on.
  t0 = Clock::now();
  SurfaceCheckParams cp;
  cp.intersections = p.check_intersections;
  cp.background = p.background;
  SurfaceCheckReport check = check_surface(surface, cp, prog.sub(0.6, 0.65));
  int64_t problems = 0;
  std::string list;
  for (const SurfaceCheckRow& row : summary_rows(check))
    if (row.blocks_tetgen)
    {
      problems += row.count;
      list +=
        (list.empty() ? "" : ", ") + std::string(row.check) + ": " + std::to_string(row.count);
    }
  stages.add("surface check", seconds_since(t0), { { "problems", double(problems) } });
  if (report)
  {
    report->surface_triangles = surface.face_count();
    report->surface_points = surface.point_count();
    report->surface_check = check;
  }
  if (!check.tetgen_ready())
    throw TopologyError("the surface check found problems that would make TetGen fail (" + list +
                        "); not calling TetGen. Try without decimation or with fewer fairing "
                        "iterations, or inspect the surface with BioMesh Surface Check");
  return surface;
}

// The surface of the block copies of the labels (tet_blocks.h): the volume as meshed (kept
// labels, resampled) is cut into blocks, each block's labels renumbered, and the surface stages
// run on that, so that the cut planes become seams they mesh once. The image direction is
// applied about the input's origin, as surface_from_labels() does; the voxel volumes are those
// of the input labels.
template <typename T>
SurfaceMesh block_surface_from_labels(const LabelView<T>& labels, const TetPipelineParams& q,
  TetPipelineReport& rep, const StageFn& on_stage, std::map<int32_t, double>& voxelVolumes,
  const ProgressFn& progress)
{
  Stages stages{ &rep, on_stage };
  std::map<int32_t, double> blockVolumes;
  SurfaceMesh surface = with_meshed_labels(labels, q,
    [&](const auto& v)
    {
      auto t0 = Clock::now();
      rep.partition = plan_blocks(v, q.blocks, q.background);
      const LabelVolume copies = block_labels(v, rep.partition);
      std::vector<std::pair<std::string, double>> counts = {
        { "blocks", double(rep.partition.blocks()) }, { "axis", double(rep.partition.axis) }
      };
      for (size_t k = 0; k < rep.partition.cuts.size(); ++k)
        counts.push_back({ "cut" + std::to_string(k + 1), double(rep.partition.cuts[k]) });
      stages.add("blocks", seconds_since(t0), std::move(counts));
      TetPipelineParams qb = q;
      qb.keep.clear();
      qb.resample = 1;
      qb.direction = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
      const BlockPartition part = rep.partition;
      qb.fair_params.original_label = [part](int32_t l) { return part.original_label(l); };
      return surface_from_labels(view_of(copies), qb, &rep, on_stage, &blockVolumes, progress);
    });
  apply_direction(surface, q.direction, labels.origin);
  voxelVolumes.clear();
  for (const auto& kv : blockVolumes)
    voxelVolumes[rep.partition.original_label(kv.first)] += kv.second;
  return surface;
}

template <typename T>
VolumeMesh mesh_labels(const LabelView<T>& labels, const TetPipelineParams& p,
  TetPipelineReport* report, const StageFn& on_stage, const ProgressFn& progress)
{
  if (!p.triangles)
    throw InvalidInputError("tets need a triangle surface (quads are for looking at)");
  TetPipelineReport local;
  TetPipelineReport& rep = report ? *report : local;
  ProgressRange prog(progress);
  Stages stages{ &rep, on_stage };
  std::map<int32_t, double> voxelVolumes;
  // The route actually taken: where a smoothed route cannot give TetGen a surface it meshes
  // with one label per region (the surface check or the region labels fail), the volume is
  // meshed again by the next safer route, with a warning naming the place: surface nets or
  // remeshing -> the default stair-step route (fair, decimate) -> the exact stair-step surface
  // (no fairing, decimation or remeshing), which encloses every material exactly and which
  // TetGen meshes. A valid segmentation therefore always gives a mesh.
  TetPipelineParams q = p;
  if (q.hold_pinches)
    q.fair_params.hold_pinches = true;
  TetPipelinePolicy policy;
  TetrahedralizeParams tp;
  VolumeMesh mesh;
  for (;;)
  {
    policy = resolve_policy(q);
    try
    {
      const bool exactRoute = q.extraction == SurfaceExtraction::StairStep && !policy.fair &&
                              !policy.decimate && !q.remesh;
      const bool inBlocks =
        q.blocks > 1 && !exactRoute && q.tet.electrodes.empty() && q.tet.extra_points.empty();
      if (q.blocks > 1 && !inBlocks && !exactRoute)
        stages.warn("blocks: electrodes and extra points are meshed in one TetGen run, not in " +
                    std::to_string(q.blocks) + " blocks");
      rep.partition = BlockPartition();
      rep.blocks = BlockTetReport();
      SurfaceMesh surface;
      if (inBlocks)
        surface =
          block_surface_from_labels(labels, q, rep, on_stage, voxelVolumes, prog.sub(0.0, 0.45));
      else
        surface =
          surface_from_labels(labels, q, &rep, on_stage, &voxelVolumes, prog.sub(0.0, 0.45));
      auto t0 = Clock::now();
      tp = q.tet;
      tp.background = q.background;
      tp.keep_boundary = policy.keep_boundary;
      tp.interior_edge_factor = policy.interior_edge_factor;
      if (q.only_block >= rep.partition.blocks())
      {
        stages.warn("block " + std::to_string(q.only_block + 1) + ": the volume is cut into " +
                    std::to_string(rep.partition.blocks()) + " blocks only; nothing to mesh here");
        rep.materials.clear();
        rep.has_agreement = false;
        return VolumeMesh();
      }
      if (rep.partition.blocks() > 1)
        mesh = tetrahedralize_blocks(surface, tp, rep.partition, &rep.tetrahedralize, &rep.blocks,
          prog.sub(0.45, 0.7), q.only_block);
      else
        mesh = tetrahedralize(surface, tp, &rep.tetrahedralize, prog.sub(0.45, 0.7));
      const TetrahedralizeReport& tr0 = rep.tetrahedralize;
      std::vector<std::pair<std::string, double>> counts = { { "tets", double(mesh.cell_count()) },
        { "points", double(mesh.point_count()) }, { "regions", double(tr0.regions.size()) },
        { "lattice_points", double(tr0.lattice_points) } };
      if (rep.partition.blocks() > 1)
      {
        counts.push_back({ "blocks", double(rep.partition.blocks()) });
        counts.push_back({ "seam_faces", double(rep.blocks.seam_faces) });
        for (size_t b = 0; b < rep.blocks.block_seconds.size(); ++b)
          counts.push_back(
            { "seconds_block" + std::to_string(b + 1), rep.blocks.block_seconds[b] });
      }
      stages.add("tetrahedralize", seconds_since(t0), std::move(counts));
      break;
    }
    catch (const TopologyError& e)
    {
      const bool nets = q.extraction == SurfaceExtraction::SurfaceNets;
      const bool exact = !nets && !policy.fair && !policy.decimate && !q.remesh;
      if (exact || !p.fallback)
        throw;
      std::string route;
      if (nets || q.remesh)
      {
        q.extraction = SurfaceExtraction::StairStep;
        q.remesh = false;
        q.fair = Toggle::Auto;
        q.decimate = Toggle::Auto;
        q.keep_boundary = Toggle::Auto;
        route = "the default stair-step route (fair, decimate)";
      }
      else
      {
        q.fair = Toggle::Off;
        q.decimate = Toggle::Off;
        route = "the exact stair-step surface (no fairing or decimation)";
      }
      stages.warn(std::string(e.what()) + "; meshed again with " + route);
      rep.fallbacks.push_back(route);
    }
  }
  const TetrahedralizeReport& tr = rep.tetrahedralize;
  auto t0 = Clock::now();
  if (!tp.electrodes.empty())
    stages.add("electrode sizing", 0.0,
      { { "tets_in_spheres", double(tr.electrode_tets) },
        { "max_edge_over_size_x1000", 1000 * tr.electrode_max_edge_ratio },
        { "bisection_rounds", double(tr.electrode_bisection_rounds) },
        { "uniform_mesh_tets", tr.uniform_equivalent_tets } });
  if (mesh.cell_count() == 0)
    throw SolverError("TetGen produced no tetrahedra");

  prog(0.75);

  if (p.improve)
  {
    t0 = Clock::now();
    rep.quality_before = summarize_quality(mesh_quality(mesh), mesh.material);
    stages.add("quality before", seconds_since(t0), { { "cells", double(mesh.cell_count()) } });
    t0 = Clock::now();
    // Extra points and electrode centres stay where they were put.
    ImproveParams ip = p.improve_params;
    std::vector<std::array<double, 3>> fixed;
    for (size_t i = 0; i + 2 < tp.extra_points.size(); i += 3)
      fixed.push_back({ tp.extra_points[i], tp.extra_points[i + 1], tp.extra_points[i + 2] });
    for (const auto& e : tp.electrodes)
      fixed.push_back({ e.x, e.y, e.z });
    for (const auto& x : fixed)
      for (int64_t i = mesh.point_count() - 1; i >= 0; --i)
        if (mesh.points[size_t(3 * i)] == x[0] && mesh.points[size_t(3 * i + 1)] == x[1] &&
            mesh.points[size_t(3 * i + 2)] == x[2])
        {
          ip.pinned.push_back(i);
          break;
        }
    rep.pinned_nodes = ip.pinned;
    // The exact stair-step surface (no fairing, decimation or remeshing) stays exact.
    const bool exactSurface = !policy.fair && !policy.decimate && !q.remesh &&
                              q.extraction != SurfaceExtraction::SurfaceNets;
    if (ip.surface_nodes != SurfaceNodes::Fixed && !exactSurface)
      ip.surface_envelope = p.envelope *
                            std::min({ labels.spacing[0], labels.spacing[1], labels.spacing[2] }) *
                            double(p.resample);
    rep.improve_params = ip;
    if (rep.partition.blocks() > 1 && p.only_block >= 0)
    {
      // One block of several processes: its seam nodes are the neighbours' too.
      ip.pinned.insert(ip.pinned.end(), rep.blocks.seam_nodes.begin(), rep.blocks.seam_nodes.end());
      mesh = improve_mesh(mesh, ip, &rep.improve, prog.sub(0.75, 1.0));
    }
    else if (rep.partition.blocks() > 1 && p.improve_blocks)
      mesh = improve_blocks(mesh, rep.blocks, ip, &rep.improve, prog.sub(0.75, 1.0));
    else
      mesh = improve_mesh(mesh, ip, &rep.improve, prog.sub(0.75, 1.0));
    // Improvement moves nodes and flips edges: the electrode bounds are enforced again on the
    // improved mesh (edges had ended up to 18 % above the size inside the spheres).
    if (!tp.electrodes.empty())
    {
      enforce_electrode_sizes(mesh, tp, &rep.tetrahedralize);
      stages.add("electrode sizing after improvement", 0.0,
        { { "tets_in_spheres", double(tr.electrode_tets) },
          { "max_edge_over_size_x1000", 1000 * tr.electrode_max_edge_ratio },
          { "bisection_rounds", double(tr.electrode_bisection_rounds) } });
    }
    if (rep.improve.inverted_after > 0)
      stages.warn(
        "improve: " + std::to_string(rep.improve.inverted_after) + " cells are still inverted");
    stages.add("improve", seconds_since(t0),
      { { "cells", double(mesh.cell_count()) }, { "points", double(mesh.point_count()) },
        { "envelope_moves", double(rep.improve.envelope_moves) },
        { "envelope_max_offset", rep.improve.envelope_max_offset },
        { "seconds_smoothing", rep.improve.seconds_smoothing },
        { "seconds_topology", rep.improve.seconds_topology },
        { "seconds_worst", rep.improve.seconds_worst } });
  }
  // Volumes per material of the final tets against the voxels (the stair-step surface encloses
  // exactly the voxel volume).
  rep.materials.clear();
  for (const auto& kv : voxelVolumes)
    rep.materials[kv.first].voxel_volume = kv.second;
  for (int64_t c = 0; c < mesh.cell_count(); ++c)
  {
    const int64_t* t = mesh.cells.data() + 4 * c;
    const double* q[4];
    for (int i = 0; i < 4; ++i)
      q[i] = mesh.points.data() + 3 * t[i];
    auto& m = rep.materials[mesh.material[size_t(c)]];
    m.tet_volume += tet_signed_volume(q[0], q[1], q[2], q[3]);
    m.tets += 1;
  }
  rep.materials.erase(p.background);

  // Label agreement of the final tets at voxel centres, on the grid that was meshed (after
  // resampling).
  rep.has_agreement = false;
  if (p.agreement && !(p.only_block >= 0 && rep.partition.blocks() > 1))
  {
    t0 = Clock::now();
    rep.agreement = with_meshed_labels(
      labels, p, [&](const auto& v) { return label_agreement(mesh, v, p.background); });
    rep.has_agreement = true;
    stages.add("label agreement", seconds_since(t0),
      { { "voxels", double(rep.agreement.voxels) }, { "agreeing", double(rep.agreement.agree) } });
  }
  prog(1.0);
  return mesh;
}

#define BIOMESH_TET_PIPELINE(T)                                                                    \
  template SurfaceMesh surface_from_labels<T>(const LabelView<T>&, const TetPipelineParams&,       \
    TetPipelineReport*, const StageFn&, std::map<int32_t, double>*, const ProgressFn&);            \
  template VolumeMesh mesh_labels<T>(const LabelView<T>&, const TetPipelineParams&,                \
    TetPipelineReport*, const StageFn&, const ProgressFn&);
BIOMESH_TET_PIPELINE(int8_t)
BIOMESH_TET_PIPELINE(uint8_t)
BIOMESH_TET_PIPELINE(int16_t)
BIOMESH_TET_PIPELINE(uint16_t)
BIOMESH_TET_PIPELINE(int32_t)
#undef BIOMESH_TET_PIPELINE

} // namespace biomesh
