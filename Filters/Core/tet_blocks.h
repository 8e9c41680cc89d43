#pragma once
// Block-decomposed tetrahedralization with conforming seams ("interface first, then freeze").
//
// The label volume is cut into blocks along voxel planes across one axis. Each block's copy of
// a material gets its own label (block_labels()), so the cut planes become interfaces between
// the two copies of a material: seams. The surface stages (stair-step, fairing, decimation,
// check) then mesh the seams once, with the curves where they meet the real interfaces treated
// as the junction curves they are. tetrahedralize_blocks() then runs TetGen on every block at
// once (on the SMP threads), each on its own part of that one surface, with the whole surface
// kept as given (-Y): the tets on both sides of a seam share its triangles face for face, and
// the blocks merge by the surface's point ids into one conforming mesh, with the original
// labels. The seams are interfaces only to TetGen: in the merged mesh they are inside one
// material, so the improvement that follows moves their nodes and flips across them freely.
#include <cstdint>
#include <vector>

#include "improve_mesh.h"
#include "label_volume.h"
#include "progress.h"
#include "surface_mesh.h"
#include "tetrahedralize.h"
#include "volume_mesh.h"

namespace biomesh
{
/// Where the blocks are cut and how their labels are numbered.
struct BlockPartition
{
  int axis = 2;              ///< the axis the cut planes are across (0 x, 1 y, 2 z)
  std::vector<int64_t> cuts; ///< first slice (along `axis`) of blocks 1..N-1, increasing
  int32_t background = 0;    ///< not relabelled: empty space is one region for every block
  int32_t min_label = 0;     ///< smallest label of the volume (background included)
  int64_t stride = 1;        ///< block b's copy of label l is l + b * stride (l != background)

  int blocks() const { return int(cuts.size()) + 1; }
  /// The block of slice s along `axis`.
  int block_of_slice(int64_t s) const;
  /// The block of a (relabelled) label; -1 for the background.
  int block_of_label(int32_t v) const;
  /// The label of the input that a (relabelled) label is a block copy of.
  int32_t original_label(int32_t v) const;
  /// Block b's copy of input label l (l itself for the background).
  int32_t block_label(int32_t l, int b) const;
};

/// Cuts the volume into (at most) `blocks` blocks across its longest axis (the one with the most
/// voxels). Each cut is placed near the plane that balances the foreground voxels, within an
/// eighth of a block, at the plane with the fewest places where an interface runs parallel to
/// it within two voxels (a cut there would leave a layer one or two voxels thin between the
/// seam and that interface); ties go to the balanced plane. Blocks are at least 4 slices thick,
/// so fewer blocks come back when the volume is thinner. Deterministic.
/// \throw InvalidInputError blocks < 1, or the block labels would not fit in int32
template <typename T>
BlockPartition plan_blocks(const LabelView<T>& labels, int blocks, int32_t background);

/// The int32 volume whose labels are the block copies of `labels`' (BlockPartition).
template <typename T>
LabelVolume block_labels(const LabelView<T>& labels, const BlockPartition& partition);

/// What tetrahedralize_blocks() did, per block and as a whole.
struct BlockTetReport
{
  std::vector<int64_t> block_tets;   ///< tets per block
  std::vector<double> block_seconds; ///< wall seconds of each block's TetGen run
  int64_t seam_faces = 0;            ///< surface triangles between two copies of a material
  /// Nodes of the merged mesh that tets of two or more blocks use (the surface points that two
  /// blocks' parts of the surface share: on the cut planes, also where blocks touch only at a
  /// point or an edge), sorted. With one block alone (`only`), that block's such nodes.
  std::vector<int64_t> seam_nodes;
  /// With one block alone: per node of its mesh, its id in the merged mesh (the surface points
  /// a face uses, in the surface's order), -1 for its inner nodes; and how many such surface
  /// points the merged mesh has (inner nodes of the blocks are numbered after them).
  std::vector<int64_t> merged_ids;
  /// With one block alone: the block on the other side of each seam node (as seam_nodes).
  std::vector<int> seam_neighbours;
  int64_t merged_surface_points = 0;
};

/// The tets of a mesh within two rings of some seed nodes (all four nodes within), as processes
/// that improve the tets along a seam together exchange them: the cells, their nodes in order
/// of first use, and per node whether it must stay (a cell outside the band uses it, or
/// `also_held` marks it).
struct MeshBand
{
  std::vector<int64_t> cells, nodes;
  std::vector<char> held;
};
MeshBand seam_band(
  const VolumeMesh& mesh, const std::vector<int64_t>& seeds, const std::vector<char>& also_held);

/// Improves a mesh from tetrahedralize_blocks() block by block on the SMP threads, each with
/// the seam nodes (BlockTetReport::seam_nodes) and `params.pinned` held, then once more on the
/// tets within two rings of the seam nodes (the seam pass, where the seam nodes move too).
/// The blocks are the consecutive cell ranges of `block_tets`. Returns the improved mesh; the
/// report is the seam pass's, with the blocks' moves, flips and insertions added and
/// inverted_after counted on the whole result. Depends on the block count, not the threads.
VolumeMesh improve_blocks(const VolumeMesh& mesh, const BlockTetReport& blocks,
  const ImproveParams& params, ImproveReport* report = nullptr, const ProgressFn& progress = {});

/// TetGen on every block of `surface` (a surface of block labels, from block_labels()) at
/// once, then the merge. Each block meshes the faces with one of its labels on a side, with
/// the labels of the other blocks taken as empty space; the whole surface stays as given
/// (keep_boundary is forced on), so the blocks share the seam triangles face for face.
/// interior_edge_factor is turned into one max_volume from the whole surface, so that every
/// block meshes its inside at the same size; per-material bounds and sizes apply to every copy
/// of their label. Electrodes and extra points are not supported (InvalidInputError).
///
/// Output: one conforming mesh whose first points are the surface's points that a face uses
/// (in their order), then each block's inner points in block order; `material` = the input
/// labels (BlockPartition::original_label). The report's regions carry the input labels.
/// Blocks run on the SMP threads when TetGen runs isolated (in child processes), one after the
/// other otherwise. Time: that of the largest block's TetGen run when there are threads for
/// all; memory: the blocks' TetGen children at once.
/// With `only` >= 0, TetGen runs on that block alone and the result is that block's mesh (its
/// surface points first, in the order its faces use them, then its inner points), with the
/// input labels; BlockTetReport::merged_ids maps its nodes to the merged numbering, so that
/// processes meshing one block each (MPI ranks) agree on the ids of the nodes they share.
/// \throw the errors of tetrahedralize(), the message prefixed with the block and its slices.
VolumeMesh tetrahedralize_blocks(const SurfaceMesh& surface, const TetrahedralizeParams& params,
  const BlockPartition& partition, TetrahedralizeReport* report = nullptr,
  BlockTetReport* block_report = nullptr, const ProgressFn& progress = {}, int only = -1);
} // namespace biomesh
