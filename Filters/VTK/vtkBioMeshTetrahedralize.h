/**
 * @class   vtkBioMeshTetrahedralize
 * @brief   Multi-material surface to a conforming tetrahedral mesh with TetGen 1.5.
 *
 * Input 0: a surface of triangles or quads with cell array `Materials` (2 labels per face),
 * such as vtkBioMeshStairStepSurface's output. Optional input 1: points to insert as mesh
 * nodes (e.g. electrode positions), in addition to the ExtraPoints property.
 *
 * Output: a vtkUnstructuredGrid of tetrahedra with int cell array `Material` holding the
 * original label values. Regions are found automatically (one TetGen region seed per
 * connected component of each material; enclosed background pockets stay empty); see
 * biomesh::tetrahedralize. TetGen runs in a child process by default, so its failures (it
 * aborts on some invalid inputs) come back as an error naming the problem faces and their
 * location instead of taking the application down.
 *
 * TetGen is AGPL-3.0 licensed; see the project README for what that means for you.
 * @sa vtkBioMeshStairStepSurface, vtkBioMeshQuality
 */
#ifndef vtkBioMeshTetrahedralize_h
#define vtkBioMeshTetrahedralize_h

#include "BioMesh3DFiltersModule.h"
#include <vtkUnstructuredGridAlgorithm.h>

#include <map>
#include <vector>

class BIOMESH3DFILTERS_EXPORT vtkBioMeshTetrahedralize : public vtkUnstructuredGridAlgorithm
{
public:
  static vtkBioMeshTetrahedralize* New();
  vtkTypeMacro(vtkBioMeshTetrahedralize, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Radius-edge ratio bound (TetGen -q), default 1.414; 0 disables quality refinement.
  vtkSetMacro(RadiusEdgeRatio, double);
  vtkGetMacro(RadiusEdgeRatio, double);
  ///@}

  ///@{
  /// Minimum dihedral angle bound in degrees (TetGen -q.../angle), default 0 (TetGen's own).
  vtkSetMacro(MinDihedralAngle, double);
  vtkGetMacro(MinDihedralAngle, double);
  ///@}

  ///@{
  /// Maximum tet volume for all materials (TetGen -a), default 0: no bound.
  vtkSetMacro(MaxVolume, double);
  vtkGetMacro(MaxVolume, double);
  ///@}

  ///@{
  /// Maximum tet volume of one material, overriding MaxVolume for it.
  void SetMaterialMaxVolume(int label, double volume);
  void RemoveAllMaterialMaxVolumes();
  ///@}

  ///@{
  /// Keep the input surface unsplit (TetGen -Y), default off.
  vtkSetMacro(KeepBoundary, bool);
  vtkGetMacro(KeepBoundary, bool);
  vtkBooleanMacro(KeepBoundary, bool);
  ///@}

  ///@{
  /// Label of empty space (default 0).
  vtkSetMacro(BackgroundLabel, int);
  vtkGetMacro(BackgroundLabel, int);
  ///@}

  ///@{
  /// Extra points to insert as mesh nodes (TetGen -i).
  void AddExtraPoint(double x, double y, double z);
  void RemoveAllExtraPoints();
  ///@}

  ///@{
  /// When MaxVolume is 0: bound the tets' volume by a regular tet of this factor times the
  /// surface's mean edge length, so that the inside is meshed at the surface's resolution
  /// (default 0: TetGen grades freely; `biomesh3d tet` uses 1.6 on decimated and remeshed
  /// surfaces, whose triangles are much larger than a voxel).
  vtkSetMacro(InteriorEdgeFactor, double);
  vtkGetMacro(InteriorEdgeFactor, double);
  ///@}

  ///@{
  /// Seed the inside with a body-centred cubic lattice of points wherever one global volume
  /// bound (MaxVolume or the one InteriorEdgeFactor gives) sets the size and no per-material
  /// sizes or bounds are set (default on): TetGen then refines only the layer along the
  /// surface; faster, and better-shaped tets (see biomesh::TetrahedralizeParams).
  vtkSetMacro(InteriorLattice, bool);
  vtkGetMacro(InteriorLattice, bool);
  vtkBooleanMacro(InteriorLattice, bool);
  ///@}

  ///@{
  /// Lattice cube edge as a multiple of the edge of the regular tet of the volume bound
  /// (default 0.95), and the distance kept from every face as a multiple of that edge
  /// (default 0.8).
  vtkSetMacro(LatticeSpacing, double);
  vtkGetMacro(LatticeSpacing, double);
  vtkSetMacro(LatticeClearance, double);
  vtkGetMacro(LatticeClearance, double);
  ///@}

  ///@{
  /// Electrodes: a position (inserted as a mesh node), a radius and a target edge length;
  /// every tet with a node in the sphere gets edges no longer than the size, and the size
  /// grows outward by Gradation.
  void AddElectrode(double x, double y, double z, double radius, double size);
  void RemoveAllElectrodes();
  ///@}

  ///@{
  /// Target edge length of one material's tets (graded into its neighbours by Gradation).
  void SetMaterialSize(int label, double size);
  void RemoveAllMaterialSizes();
  ///@}

  ///@{
  /// Growth of the electrode and material sizes away from where they are set: the sizing
  /// field grows by (Gradation - 1) per unit of distance over its own size (default 1.3).
  vtkSetMacro(Gradation, double);
  vtkGetMacro(Gradation, double);
  ///@}

  ///@{
  /// Run TetGen in a child process (default on). Off runs it in this process, where an
  /// invalid input can abort the whole application.
  vtkSetMacro(RunInChildProcess, bool);
  vtkGetMacro(RunInChildProcess, bool);
  vtkBooleanMacro(RunInChildProcess, bool);
  ///@}

  ///@{
  /// Wall-clock limit per TetGen run in seconds (default 0: none; child process only).
  vtkSetMacro(TimeLimit, double);
  vtkGetMacro(TimeLimit, double);
  ///@}

  ///@{
  /// Memory limit of the TetGen child in MiB (default 0: none).
  vtkSetMacro(MemoryLimitMB, double);
  vtkGetMacro(MemoryLimitMB, double);
  ///@}

protected:
  vtkBioMeshTetrahedralize();
  ~vtkBioMeshTetrahedralize() override = default;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  double RadiusEdgeRatio = 1.414;
  double MinDihedralAngle = 0.0;
  double MaxVolume = 0.0;
  std::map<int, double> MaterialMaxVolumes;
  bool KeepBoundary = false;
  int BackgroundLabel = 0;
  std::vector<double> ExtraPoints;
  std::vector<double> Electrodes; // 5 per electrode
  std::map<int, double> MaterialSizes;
  double Gradation = 1.3;
  double InteriorEdgeFactor = 0.0;
  bool InteriorLattice = true;
  double LatticeSpacing = 0.95;
  double LatticeClearance = 0.8;
  bool RunInChildProcess = true;
  double TimeLimit = 0.0;
  double MemoryLimitMB = 0.0;

private:
  vtkBioMeshTetrahedralize(const vtkBioMeshTetrahedralize&) = delete;
  void operator=(const vtkBioMeshTetrahedralize&) = delete;
};

#endif
