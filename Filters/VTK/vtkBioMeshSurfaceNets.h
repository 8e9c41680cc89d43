/**
 * @class   vtkBioMeshSurfaceNets
 * @brief   Label image to a smooth multi-material surface (constrained surface nets).
 *
 * Frisken's constrained elastic surface nets for many labels at once: one vertex per voxel
 * corner where labels differ, one quad (two triangles) per voxel face between two labels, the
 * vertices relaxed towards their neighbours (Taubin lambda|mu steps) while each stays inside
 * its cell of the dual grid (half a voxel around its corner). Junction-curve vertices relax
 * along their curve, corners stay. The result has the combinatorics of the stair-step surface,
 * so it is the same partition of space: every material closed and consistently oriented, every
 * interface once (cell array `Materials`: the two labels, smaller first), junction curves
 * shared. Relaxation is undone around any triangles that would intersect, so the output can
 * go straight to BioMesh Tetrahedralize. Multithreaded with vtkSMPTools; deterministic.
 *
 * Labels as in vtkBioMeshStairStepSurface (input array 0, any integer type).
 * @sa biomesh::surface_nets, vtkBioMeshStairStepSurface
 */
#ifndef vtkBioMeshSurfaceNets_h
#define vtkBioMeshSurfaceNets_h

#include "BioMesh3DFiltersModule.h"
#include <vtkPolyDataAlgorithm.h>

#include <vector>

class BIOMESH3DFILTERS_EXPORT vtkBioMeshSurfaceNets : public vtkPolyDataAlgorithm
{
public:
  static vtkBioMeshSurfaceNets* New();
  vtkTypeMacro(vtkBioMeshSurfaceNets, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Label of empty space, also assumed outside the image (default 0).
  vtkSetMacro(BackgroundLabel, int);
  vtkGetMacro(BackgroundLabel, int);
  ///@}
  ///@{
  /// Labels to keep; all others are merged into the background. None (default): keep all.
  void AddKeepLabel(int label);
  void RemoveAllKeepLabels();
  int GetNumberOfKeepLabels() const { return static_cast<int>(this->KeepLabels.size()); }
  ///@}
  ///@{
  /// Integer downsampling factor with majority vote, applied first (default 1: none).
  vtkSetMacro(ResampleFactor, int);
  vtkGetMacro(ResampleFactor, int);
  ///@}
  ///@{
  /// Relaxation sweeps (default 64).
  vtkSetMacro(NumberOfIterations, int);
  vtkGetMacro(NumberOfIterations, int);
  ///@}
  ///@{
  /// Relaxation factor in (0, 1] (default 0.5).
  vtkSetMacro(RelaxationFactor, double);
  vtkGetMacro(RelaxationFactor, double);
  ///@}
  ///@{
  /// Taubin's inflating step after each relaxation step, against shrinkage (default on).
  vtkSetMacro(Taubin, bool);
  vtkGetMacro(Taubin, bool);
  vtkBooleanMacro(Taubin, bool);
  ///@}
  ///@{
  /// Half-width, in voxels, of the box each vertex stays in around its corner (default 0.5).
  vtkSetMacro(Constraint, double);
  vtkGetMacro(Constraint, double);
  ///@}
  ///@{
  /// Relax junction-curve vertices along their curves (default on).
  vtkSetMacro(SmoothCurves, bool);
  vtkGetMacro(SmoothCurves, bool);
  vtkBooleanMacro(SmoothCurves, bool);
  ///@}
  ///@{
  /// Output triangles (default on) or the relaxed quads.
  vtkSetMacro(OutputTriangles, bool);
  vtkGetMacro(OutputTriangles, bool);
  vtkBooleanMacro(OutputTriangles, bool);
  ///@}

protected:
  vtkBioMeshSurfaceNets();
  ~vtkBioMeshSurfaceNets() override = default;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int BackgroundLabel = 0;
  std::vector<int> KeepLabels;
  int ResampleFactor = 1;
  int NumberOfIterations = 64;
  double RelaxationFactor = 0.5;
  bool Taubin = true;
  double Constraint = 0.5;
  bool SmoothCurves = true;
  bool OutputTriangles = true;

private:
  vtkBioMeshSurfaceNets(const vtkBioMeshSurfaceNets&) = delete;
  void operator=(const vtkBioMeshSurfaceNets&) = delete;
};

#endif
