#pragma once
// The default tet recipe, written once: label volume -> surface (stair-step or surface nets) ->
// fairing -> topology-preserving decimation (or remeshing) -> surface check -> TetGen ->
// mesh improvement -> volumes and voxel agreement of the final tets. `biomesh3d tet`, the ParaView
// filter BioMesh Labels To Tets (vtkBioMeshLabelsToTets) and pvpython's biomesh3d.mesh_labels all
// run mesh_labels() with these parameters, so they give the same mesh for the same input.
#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "decimate.h"
#include "fair.h"
#include "improve_mesh.h"
#include "label_volume.h"
#include "mesh_agreement.h"
#include "progress.h"
#include "quality.h"
#include "remesh.h"
#include "stair_step_surface.h"
#include "surface_check.h"
#include "surface_mesh.h"
#include "surface_nets.h"
#include "tet_blocks.h"
#include "tetrahedralize.h"
#include "volume_mesh.h"

namespace biomesh
{

/// A switch whose default depends on the rest of the recipe.
enum class Toggle
{
  Auto = -1, ///< the recipe decides (see each field)
  Off = 0,
  On = 1
};

/// How the surface is taken from the labels.
enum class SurfaceExtraction
{
  StairStep = 0,  ///< every voxel face between two labels (exact voxel volumes), then faired
  SurfaceNets = 1 ///< Frisken's constrained surface nets: already smooth, not faired by default
};

/// Everything mesh_labels() does, with the recipe's defaults. Each stage's own parameter struct
/// keeps its documented defaults; the fields here are the policy that joins them. The ranges
/// are named by BioMesh Labels To Tets' properties; those of the stages' parameters are the
/// stages' own ranges under the recipe's names.
struct TetPipelineParams
{
  /// Label treated as empty space (not meshed), also assumed outside the volume. Default 0.
  int32_t background = 0;
  /// Labels to keep; others merge into the background. Empty (default): all.
  std::vector<int32_t> keep;
  /// Majority-vote resampling factor. Default 1 (the voxels as they are).
  int resample = 1;
  static constexpr ParamRange ResampleFactor = ResampleParams::ResampleFactor;
  /// Direction matrix of the image (row major), applied to the surface about the labels'
  /// origin; identity (default) for axis-aligned images.
  std::array<double, 9> direction = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };

  /// Triangles (default) or, for surface_from_labels() without fairing and decimation, the
  /// voxel faces as quads.
  bool triangles = true;
  /// Anisotropic voxels: the stair-step surface's faces cut into near-square pieces
  /// (StairStepParams::square_faces; Auto takes the decimation's finish_angle, or its min_angle
  /// when that is 0, as StairStepParams::auto_angle). Default Auto.
  SquareFaces square_faces = SquareFaces::Auto;
  static constexpr ParamRange SquareFacesMode = StairStepParams::SquareFacesMode;
  /// Surface extraction. Default StairStep.
  SurfaceExtraction extraction = SurfaceExtraction::StairStep;
  static constexpr ParamRange Extraction = ranges::closed("Extraction", 0, 1);
  /// Surface-nets relaxation sweeps (SurfaceNets only). Default: SurfaceNetsParams' 64.
  int nets_iterations = SurfaceNetsParams().iterations;
  static constexpr ParamRange NetsIterations =
    SurfaceNetsParams::NumberOfIterations.named("NetsIterations");
  /// Fairing. Auto (default): on for stair-step surfaces, off for surface nets.
  Toggle fair = Toggle::Auto;
  static constexpr ParamRange Fair = ranges::closed("Fair", -1, 1);
  FairParams fair_params;
  static constexpr ParamRange FairIterations =
    FairParams::NumberOfIterations.named("FairIterations");
  /// Remeshing to `remesh_edge` voxels (of the resampled grid's smallest spacing) instead of
  /// decimation. Default false.
  bool remesh = false;
  double remesh_edge = 2.0; ///< target edge in voxels. Default 2.
  static constexpr ParamRange RemeshEdge = ranges::open_closed("RemeshEdge", 0, 1000);
  double remesh_max_edge = 0.0; ///< longest edge in voxels, 0 = RemeshParams' default.
  static constexpr ParamRange RemeshMaxEdge = ranges::at_least("RemeshMaxEdge", 0);
  double remesh_adaptivity = RemeshParams().adaptivity; ///< curvature tolerance
  static constexpr ParamRange RemeshAdaptivity = RemeshParams::Adaptivity.named("RemeshAdaptivity");
  /// Decimation. Auto (default): on unless remeshing.
  Toggle decimate = Toggle::Auto;
  static constexpr ParamRange Decimate = ranges::closed("Decimate", -1, 1);
  DecimateParams decimate_params;
  static constexpr ParamRange TargetReduction = DecimateParams::TargetReduction;
  static constexpr ParamRange DecimateMinimumAngle =
    DecimateParams::MinimumAngle.named("DecimateMinimumAngle");
  static constexpr ParamRange DecimateFinishAngle =
    DecimateParams::FinishAngle.named("DecimateFinishAngle");
  static constexpr ParamRange DecimateBlocks = DecimateParams::Blocks.named("DecimateBlocks");
  static constexpr ParamRange DecimateMaximumEdge =
    DecimateParams::MaximumEdge.named("DecimateMaximumEdge");
  static constexpr ParamRange DecimateThicknessFactor =
    DecimateParams::ThicknessFactor.named("DecimateThicknessFactor");
  /// The material wedge floor of fairing and decimation (fair_params.wedge.material_deg and
  /// decimate_params.wedge.material_deg, which the filter and the command line set together).
  static constexpr ParamRange MinimumWedgeAngle = WedgeFloor::MinimumWedgeAngle;
  /// Intersection check of the surface before TetGen (TetGen fails or crashes on intersecting
  /// triangles). Default true.
  bool check_intersections = true;

  /// TetGen. Two fields are the recipe's:
  /// - keep_boundary (-Y): `keep_boundary` below;
  /// - interior_edge_factor: `interior_edge_factor` below.
  TetrahedralizeParams tet;
  static constexpr ParamRange RadiusEdgeRatio = TetrahedralizeParams::RadiusEdgeRatio;
  static constexpr ParamRange MinDihedralAngle = TetrahedralizeParams::MinDihedralAngle;
  static constexpr ParamRange MaxVolume = TetrahedralizeParams::MaxVolume;
  static constexpr ParamRange LatticeSpacing = TetrahedralizeParams::LatticeSpacing;
  static constexpr ParamRange LatticeClearance = TetrahedralizeParams::LatticeClearance;
  static constexpr ParamRange Gradation = TetrahedralizeParams::Gradation;
  static constexpr ParamRange TimeLimit = TetrahedralizeParams::TimeLimit;
  /// Keep the surface as it is in TetGen (-Y). Auto (default): on when the surface was decimated
  /// or remeshed
  /// (TetGen's refinement otherwise splits the large decimated triangles that interior points
  /// encroach: torso 128^3, 19 k triangles grow back to 103 k and the mesh to 440 k tets; with
  /// -Y 71 k tets, and the boundary is exactly the surface the check passed).
  Toggle keep_boundary = Toggle::Auto;
  /// Tets: fairing holds the stars of pinches (FairParams::hold_pinches), so that the sectors
  /// of one-voxel structures at pinches keep room for tets. Applied by mesh_labels() only:
  /// surface_from_labels() alone (`biomesh3d surface`, the surface for hex layers) takes
  /// fair_params as given. Default true.
  bool hold_pinches = true;
  static constexpr ParamRange KeepBoundary = ranges::closed("KeepBoundary", -1, 1);
  /// TetGen in blocks on the SMP threads (tet_blocks.h): the (resampled) volume is cut into
  /// this many blocks along voxel planes across its longest axis; the cut planes become seams
  /// between two copies of each material that the surface stages mesh once, and that every
  /// block's TetGen run keeps face for face (-Y), so the blocks merge into one conforming mesh;
  /// the improvement then runs on the whole mesh, where the seams are inside a material.
  /// 1 (default): one TetGen run. Not with electrodes or extra points (one run, with a
  /// warning), nor on the exact stair-step route (one run).
  int blocks = 1;
  static constexpr ParamRange Blocks = ranges::closed("Blocks", 1, 64);
  /// With blocks: improve block by block on the SMP threads with the seam nodes held, then the
  /// tets around the seams (improve_blocks), as processes that mesh one block each must. False
  /// (default): the improvement on the whole merged mesh, where the seams are inside a material.
  /// Measured on the corpus (blocks 2 and 4, 16 inputs each): the same floors met and missed,
  /// except the real liver's thin label 84 at 4 blocks (3.06 % off its volume against 2.50 %, the
  /// floor 3 %) and its SJ at 2 blocks (0.2032 against 0.2080, 35 mm from the seam: the blocks'
  /// runs stop elsewhere than the whole mesh's); torso 256^3 improves in 4.4 s instead of 5.6.
  bool improve_blocks = false;
  /// With blocks: mesh only this block (0-based; -1, default: all), for processes that mesh one
  /// block each (the MPI ranks of a pvbatch or pvserver). The surface stages run on the whole
  /// volume as always; TetGen and the improvement (seam nodes held, no seam pass) on this
  /// block alone. The result is that block's tets, its node ids in the merged numbering in
  /// TetPipelineReport::blocks (merged_ids, -1 for inner nodes); the voxel agreement is not
  /// measured (has_agreement false) and the materials' tet volumes are this block's. A block
  /// past the partition's (a volume too thin for that many) gives an empty mesh.
  int only_block = -1;
  /// Interior volume bound as a factor of the mean surface edge. Negative (default): 1.6 when the
  /// surface was decimated or remeshed and no max volume is set (average scaled Jacobian after
  /// improvement 0.57 -> 0.65 on the 128^3 torso), 0 otherwise (the dense stair-step or nets
  /// surface would mesh the inside at voxel size); 0: off; > 0: that factor (at most
  /// TetrahedralizeParams::InteriorEdgeFactor's 1000).
  double interior_edge_factor = -1.0;
  static constexpr ParamRange InteriorEdgeFactor =
    ranges::at_most("InteriorEdgeFactor", TetrahedralizeParams::InteriorEdgeFactor.hi);

  /// Voxel-centre label agreement of the final tets (on the grid that was meshed).
  /// Default true.
  bool agreement = true;
  /// Mesh improvement; the tet extra points and electrode centres stay where they are. Default
  /// true.
  bool improve = true;
  ImproveParams improve_params;
  /// (named ...Range: a member ImproveMethod would hide the enum.)
  static constexpr ParamRange ImproveMethodRange = ImproveParams::Method.named("ImproveMethod");
  static constexpr ParamRange ImproveIterations =
    ImproveParams::NumberOfIterations.named("ImproveIterations");
  static constexpr ParamRange CreaseAngle = ImproveParams::CreaseAngle;
  /// How far the improvement's worst-cell passes may move boundary and interface nodes off the
  /// surface TetGen was given, in voxels of the meshed grid (the smallest spacing times
  /// `resample`): ImproveParams::surface_envelope (the outer boundary moves outwards only where the
  /// background outside is clear). Default 0.5 (a node stays within half a voxel of the faired
  /// surface, which itself lies within about half a voxel of the voxel boundary; a quarter voxel
  /// left caps of two interface faces at SJ 0.18-0.195 on the torso at 96, 128, 144 and 176). 0:
  /// nodes stay on the surface. At most 0.5. Not used on the exact stair-step surface (without
  /// fairing, decimation and remeshing), whose tets keep the voxel volumes exactly.
  double envelope = 0.5;
  static constexpr ParamRange Envelope = ranges::closed("Envelope", 0, 0.5);
  /// Where the asked route cannot give TetGen a surface with one label per region (the surface
  /// check or the region labels fail, a TopologyError), mesh the volume again by the next safer
  /// route with a warning: surface nets or remeshing -> the default stair-step route -> the
  /// exact stair-step surface. Default true; false: stop with the error.
  bool fallback = true;

  /// Throws InvalidInputError naming the property and its range ("Labels to tets:
  /// DecimateMinimumAngle must be in [0, 60), got 75") for any value outside it, then runs the
  /// stages' own validate() on fair_params, decimate_params, tet and improve_params.
  void validate() const;
};

/// The recipe's defaults for `params`' Auto fields, resolved.
struct TetPipelinePolicy
{
  bool fair = false, decimate = false, keep_boundary = false;
  double interior_edge_factor = 0;
};
TetPipelinePolicy resolve_policy(const TetPipelineParams& params);

/// One stage as it finished: name, wall seconds and the counts worth printing.
struct PipelineStage
{
  std::string name;
  double seconds = 0;
  std::vector<std::pair<std::string, double>> counts;
};

/// What mesh_labels() measured.
struct TetPipelineReport
{
  std::vector<PipelineStage> stages;
  /// Warnings a user should see (vanished labels, vertices put back by fairing, ...).
  std::vector<std::string> warnings;
  /// Per material label: tet volume, voxel volume (what the stair-step surface encloses), tets.
  struct Material
  {
    double tet_volume = 0, voxel_volume = 0;
    int64_t tets = 0;
  };
  std::map<int32_t, Material> materials;
  bool has_agreement = false;
  LabelAgreement agreement;
  SurfaceCheckReport surface_check;
  TetrahedralizeReport tetrahedralize;
  ImproveReport improve;
  /// Quality summaries of the tets before improvement (empty without improvement).
  std::vector<MetricSummary> quality_before;
  /// The surface TetGen was given.
  int64_t surface_triangles = 0, surface_points = 0;
  /// Nodes of the final mesh that are extra points or electrode centres (kept in place).
  std::vector<int64_t> pinned_nodes;
  /// TetGen blocks (TetPipelineParams::blocks): the partition used (one block: no cuts) and
  /// each block's tets, seconds and the seam faces.
  BlockPartition partition;
  BlockTetReport blocks;
  /// The improvement's parameters as the recipe ran them (its envelope from the voxel size, its
  /// pins), for a seam pass that processes run together (vtkBioMeshLabelsToTets under MPI).
  ImproveParams improve_params;
  /// The safer routes the volume was meshed again with, in order, where the asked route could
  /// not give TetGen a surface with one label per region (TetPipelineParams::fallback; empty:
  /// the asked route).
  std::vector<std::string> fallbacks;
};

/// Called after each stage with what it did (for printing progress as it happens).
using StageFn = std::function<void(const PipelineStage&)>;

/// The surface stages alone (extraction, fairing, decimation or remeshing, surface check):
/// the surface that mesh_labels() gives TetGen. Records stages and warnings in `report`;
/// `voxel_volumes`, when given, gets the volume of every label in the (resampled) voxel grid.
/// \throw InvalidInputError the labels are not meshable (a single label after selection), the
///        surface check refuses the surface (the message lists what would make TetGen fail)
template <typename T>
SurfaceMesh surface_from_labels(const LabelView<T>& labels, const TetPipelineParams& params,
  TetPipelineReport* report = nullptr, const StageFn& on_stage = {},
  std::map<int32_t, double>* voxel_volumes = nullptr, const ProgressFn& progress = {});

/// The whole recipe: conforming multi-material tets with `material` = the labels as they are.
/// Labels are read where they are (int8 to int32, no copy unless keep / resample / nets need
/// one). Time and memory are those of the stages (see each stage's header).
/// \throw InvalidInputError, TopologyError, SolverError, MemoryLimitError, CancelledError as
///        the stages do; the message names the stage.
template <typename T>
VolumeMesh mesh_labels(const LabelView<T>& labels, const TetPipelineParams& params,
  TetPipelineReport* report = nullptr, const StageFn& on_stage = {},
  const ProgressFn& progress = {});

} // namespace biomesh
