/**
 * @class   vtkBioMeshLabelsToTets
 * @brief   The whole default tet recipe in one filter: label image in, conforming tets out.
 *
 * Runs biomesh::mesh_labels(), the recipe `biomesh3d tet` and pvpython's
 * biomesh3d.mesh_labels() run too, with the same defaults (taken from
 * biomesh::TetPipelineParams), so the three give the same mesh: stair-step surface (or surface
 * nets), fairing, topology-preserving decimation (or remeshing), surface check, TetGen with the
 * surface kept after decimation and an interior lattice, volumes and voxel agreement, mesh
 * improvement. The step-by-step filters (Stair-Step Surface, Fair, Decimate, Tetrahedralize,
 * Improve Mesh) remain for users who want to see or change each stage.
 *
 * Input: a vtkImageData with integer labels (point or cell scalars; int8 to int32 read in
 * place, other types converted; whole-number floats accepted).
 * Output 0: tets with int cell array `Material` (the labels as they are) and, with
 * QualityArrays on (default), Verdict's per-cell metrics; field data `LabelAgreement` (fraction
 * of voxel centres in a tet of their label), `MaterialLabels`, `MaterialTetVolume`,
 * `MaterialVoxelVolume`, `RegionLabels`.
 * Output 1: the quality table (Metric, Material, Cells, Minimum, Average, Maximum).
 * Output 2: the scaled-Jacobian histogram (bar chart).
 * Output 3: the report: one row per stage (Stage, Seconds, Counts).
 * Output 4: the quality table before improvement (empty without improvement).
 *
 * Out-of-range values are refused with an error naming the property and its range (never
 * clamped). Settings marked "-1: the recipe's choice" follow the recipe (see
 * biomesh::resolve_policy). TetGen is AGPL-3.0 licensed; see the project README.
 * @sa biomesh::mesh_labels, vtkBioMeshTetrahedralize, vtkBioMeshQuality
 */
#ifndef vtkBioMeshLabelsToTets_h
#define vtkBioMeshLabelsToTets_h

#include "BioMesh3DFiltersModule.h"
#include <vtkUnstructuredGridAlgorithm.h>

#include <map>
#include <vector>

#ifndef __VTK_WRAP__
#include <functional>
#include <memory>
#include <string>
#include <utility>
namespace biomesh
{
struct TetPipelineParams;
struct TetPipelineReport;
}
#endif

class BIOMESH3DFILTERS_EXPORT vtkBioMeshLabelsToTets : public vtkUnstructuredGridAlgorithm
{
public:
  static vtkBioMeshLabelsToTets* New();
  vtkTypeMacro(vtkBioMeshLabelsToTets, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Labels: the background (not meshed), the labels to keep (others merge into the
  /// background; none: all) and the majority-vote resampling factor (1-64).
  vtkSetMacro(BackgroundLabel, int);
  vtkGetMacro(BackgroundLabel, int);
  void AddKeepLabel(int label);
  void RemoveAllKeepLabels();
  vtkSetMacro(ResampleFactor, int);
  vtkGetMacro(ResampleFactor, int);
  ///@}

  ///@{
  /// Surface: Extraction 0 stair-step (default), 1 surface nets; NetsIterations; SquareFaces
  /// (anisotropic voxels' faces cut into near-square pieces: 0 off, 1 on, 2 auto, the default);
  /// Fair and Decimate -1 (the recipe: fair stair-step surfaces, decimate unless remeshing), 0 off,
  /// 1 on; FairIterations; Remesh with RemeshEdge / RemeshMaxEdge (voxels) and RemeshAdaptivity;
  /// TargetReduction, DecimateMinimumAngle, DecimateFinishAngle, DecimateMaximumEdge (voxels),
  /// DecimateThicknessFactor; MinimumWedgeAngle: the smallest material wedge fairing and decimation
  /// may leave (degrees).
  vtkSetMacro(Extraction, int);
  vtkGetMacro(Extraction, int);
  vtkSetMacro(NetsIterations, int);
  vtkGetMacro(NetsIterations, int);
  vtkSetMacro(SquareFaces, int);
  vtkGetMacro(SquareFaces, int);
  vtkSetMacro(Fair, int);
  vtkGetMacro(Fair, int);
  vtkSetMacro(FairIterations, int);
  vtkGetMacro(FairIterations, int);
  vtkSetMacro(Remesh, bool);
  vtkGetMacro(Remesh, bool);
  vtkBooleanMacro(Remesh, bool);
  vtkSetMacro(RemeshEdge, double);
  vtkGetMacro(RemeshEdge, double);
  vtkSetMacro(RemeshMaxEdge, double);
  vtkGetMacro(RemeshMaxEdge, double);
  vtkSetMacro(RemeshAdaptivity, double);
  vtkGetMacro(RemeshAdaptivity, double);
  vtkSetMacro(Decimate, int);
  vtkGetMacro(Decimate, int);
  vtkSetMacro(TargetReduction, double);
  vtkGetMacro(TargetReduction, double);
  vtkSetMacro(DecimateMinimumAngle, double);
  vtkGetMacro(DecimateMinimumAngle, double);
  vtkSetMacro(DecimateFinishAngle, double);
  vtkGetMacro(DecimateFinishAngle, double);
  /// Blocks the decimation runs in parallel (DecimateParams::blocks; 0 automatic, 1 serial).
  vtkSetMacro(DecimateBlocks, int);
  vtkGetMacro(DecimateBlocks, int);
  vtkSetMacro(DecimateMaximumEdge, double);
  vtkGetMacro(DecimateMaximumEdge, double);
  vtkSetMacro(DecimateThicknessFactor, double);
  vtkGetMacro(DecimateThicknessFactor, double);
  vtkSetMacro(MinimumWedgeAngle, double);
  vtkGetMacro(MinimumWedgeAngle, double);
  ///@}

  ///@{
  /// TetGen: RadiusEdgeRatio (0: no quality refinement), MinDihedralAngle, MaxVolume (0: none),
  /// KeepBoundary -1 (the recipe: keep a decimated surface) / 0 / 1, InteriorEdgeFactor (-1: the
  /// recipe's 1.6 on decimated or remeshed surfaces; 0 off), InteriorLattice, LatticeSpacing,
  /// LatticeClearance, TimeLimit (seconds, 0 none), Blocks (TetGen in that many blocks at once
  /// with shared seams, merged into one mesh; 1: one run).
  vtkSetMacro(Blocks, int);
  vtkGetMacro(Blocks, int);
  vtkSetMacro(RadiusEdgeRatio, double);
  vtkGetMacro(RadiusEdgeRatio, double);
  vtkSetMacro(MinDihedralAngle, double);
  vtkGetMacro(MinDihedralAngle, double);
  vtkSetMacro(MaxVolume, double);
  vtkGetMacro(MaxVolume, double);
  vtkSetMacro(KeepBoundary, int);
  vtkGetMacro(KeepBoundary, int);
  vtkSetMacro(InteriorEdgeFactor, double);
  vtkGetMacro(InteriorEdgeFactor, double);
  vtkSetMacro(InteriorLattice, bool);
  vtkGetMacro(InteriorLattice, bool);
  vtkBooleanMacro(InteriorLattice, bool);
  vtkSetMacro(LatticeSpacing, double);
  vtkGetMacro(LatticeSpacing, double);
  vtkSetMacro(LatticeClearance, double);
  vtkGetMacro(LatticeClearance, double);
  vtkSetMacro(TimeLimit, double);
  vtkGetMacro(TimeLimit, double);
  ///@}

  ///@{
  /// Extra mesh nodes, electrodes (x y z radius size) and per-material sizes, as in
  /// vtkBioMeshTetrahedralize; Gradation of the sizes.
  void AddExtraPoint(double x, double y, double z);
  void RemoveAllExtraPoints();
  void AddElectrode(double x, double y, double z, double radius, double size);
  void RemoveAllElectrodes();
  void SetMaterialSize(int label, double size);
  void RemoveAllMaterialSizes();
  vtkSetMacro(Gradation, double);
  vtkGetMacro(Gradation, double);
  ///@}

  ///@{
  /// Voxel-centre label agreement (default on); mesh improvement (default on) with its method
  /// (biomesh::ImproveMethod: 0 Laplacian ... 4 full), iterations, sliding surface nodes and
  /// crease angle; the envelope (voxels) within which the worst-cell passes may move surface
  /// nodes off the surface (biomesh::TetPipelineParams::envelope).
  vtkSetMacro(LabelAgreement, bool);
  vtkGetMacro(LabelAgreement, bool);
  vtkBooleanMacro(LabelAgreement, bool);
  vtkSetMacro(Improve, bool);
  vtkGetMacro(Improve, bool);
  vtkBooleanMacro(Improve, bool);
  vtkSetMacro(ImproveMethod, int);
  vtkGetMacro(ImproveMethod, int);
  vtkSetMacro(ImproveIterations, int);
  vtkGetMacro(ImproveIterations, int);
  vtkSetMacro(SlideSurfaceNodes, bool);
  vtkGetMacro(SlideSurfaceNodes, bool);
  vtkBooleanMacro(SlideSurfaceNodes, bool);
  vtkSetMacro(CreaseAngle, double);
  vtkGetMacro(CreaseAngle, double);
  vtkSetMacro(Envelope, double);
  vtkGetMacro(Envelope, double);
  /// Where the asked route cannot give TetGen a surface with one label per region, mesh again by
  /// the next safer route (TetPipelineParams::fallback). Default on.
  vtkSetMacro(Fallback, bool);
  vtkGetMacro(Fallback, bool);
  vtkBooleanMacro(Fallback, bool);
  ///@}

  ///@{
  /// Per-cell Verdict metrics on the output (default on; the tables are made either way) and
  /// the histogram's bins.
  vtkSetMacro(QualityArrays, bool);
  vtkGetMacro(QualityArrays, bool);
  vtkBooleanMacro(QualityArrays, bool);
  vtkSetMacro(HistogramBins, int);
  vtkGetMacro(HistogramBins, int);
  ///@}

#ifndef __VTK_WRAP__
  /// The parameters the properties above make (what RequestData runs), and the properties
  /// from parameters (the command line's way in).
  biomesh::TetPipelineParams MakeParams() const;
  void SetParams(const biomesh::TetPipelineParams& p);
  /// What the last run measured (stages, volumes, agreement, stage reports).
  const biomesh::TetPipelineReport& GetReport() const;
  /// Called after each stage (name, wall seconds, counts), e.g. to print progress.
  using StageCallback = std::function<void(
    const std::string&, double, const std::vector<std::pair<std::string, double>>&)>;
  void SetStageCallback(StageCallback cb)
  {
    this->OnStage = std::move(cb);
  }
#endif

protected:
  vtkBioMeshLabelsToTets();
  ~vtkBioMeshLabelsToTets() override;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int FillOutputPortInformation(int port, vtkInformation* info) override;
  /// Pieces (the ranks of a pvbatch or pvserver): each piece meshes one block of the whole
  /// volume (TetPipelineParams::only_block), so every piece asks for the whole image.
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int BackgroundLabel;
  std::vector<int> KeepLabels;
  int ResampleFactor;
  int Extraction;
  int NetsIterations;
  int SquareFaces;
  int Fair;
  int FairIterations;
  bool Remesh;
  double RemeshEdge, RemeshMaxEdge, RemeshAdaptivity;
  int Decimate;
  double TargetReduction, DecimateMinimumAngle, DecimateFinishAngle, DecimateMaximumEdge;
  double DecimateThicknessFactor;
  int DecimateBlocks;
  double MinimumWedgeAngle;
  double RadiusEdgeRatio, MinDihedralAngle, MaxVolume;
  int KeepBoundary;
  double InteriorEdgeFactor;
  int Blocks;
  bool InteriorLattice;
  double LatticeSpacing, LatticeClearance, TimeLimit;
  std::vector<double> ExtraPoints, Electrodes;
  std::map<int, double> MaterialSizes;
  double Gradation;
  bool LabelAgreement;
  bool Improve;
  int ImproveMethod, ImproveIterations;
  bool SlideSurfaceNodes;
  double CreaseAngle;
  double Envelope;
  bool Fallback;
  bool QualityArrays;
  int HistogramBins;

private:
  vtkBioMeshLabelsToTets(const vtkBioMeshLabelsToTets&) = delete;
  void operator=(const vtkBioMeshLabelsToTets&) = delete;
#ifndef __VTK_WRAP__
  std::unique_ptr<biomesh::TetPipelineReport> Report;
  StageCallback OnStage;
#endif
};

#endif
