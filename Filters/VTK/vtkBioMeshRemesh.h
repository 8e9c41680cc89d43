/**
 * @class   vtkBioMeshRemesh
 * @brief   Adaptive isotropic remeshing of a multi-material surface, partition kept.
 *
 * Botsch-Kobbelt remeshing (split edges longer than 4/3 of the target, collapse those shorter
 * than 4/5, flip towards valence 6, tangential relaxation, projection back onto the input)
 * applied to every sheet of a surface with the cell array `Materials`, while every junction
 * curve is resampled as a curve (its vertices stay on the input curve) and corners stay. With
 * Adaptivity > 0 the local target follows the curvature (Dunyach et al.). Each pass is checked
 * for intersections and redone with the offending vertices frozen, so the output is
 * intersection free when the input is, and keeps every material closed and consistently
 * oriented, each sheet's topology and `Materials`.
 * @sa biomesh::remesh, vtkBioMeshSurfaceNets, vtkBioMeshTetrahedralize
 */
#ifndef vtkBioMeshRemesh_h
#define vtkBioMeshRemesh_h

#include "BioMesh3DFiltersModule.h"
#include <vtkPolyDataAlgorithm.h>

#include <string>
#include <vector>

class BIOMESH3DFILTERS_EXPORT vtkBioMeshRemesh : public vtkPolyDataAlgorithm
{
public:
  static vtkBioMeshRemesh* New();
  vtkTypeMacro(vtkBioMeshRemesh, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Target edge length in input units (default 2).
  vtkSetMacro(TargetEdgeLength, double);
  vtkGetMacro(TargetEdgeLength, double);
  ///@}
  ///@{
  /// Curvature adaptivity: 0 (default) uniform, > 0 the approximation tolerance as a fraction
  /// of the target edge length.
  vtkSetMacro(Adaptivity, double);
  vtkGetMacro(Adaptivity, double);
  ///@}
  ///@{
  /// Bounds of the local target in adaptive mode; 0 (default): target/4 and target*4.
  vtkSetMacro(MinimumEdgeLength, double);
  vtkGetMacro(MinimumEdgeLength, double);
  vtkSetMacro(MaximumEdgeLength, double);
  vtkGetMacro(MaximumEdgeLength, double);
  ///@}
  ///@{
  /// Rounds of split / collapse / flip / relax (default 8).
  vtkSetMacro(NumberOfIterations, int);
  vtkGetMacro(NumberOfIterations, int);
  ///@}
  ///@{
  /// Points that survive unmoved: ids, or a point array (non-zero = pinned).
  void AddPinnedPoint(vtkIdType id);
  void RemoveAllPinnedPoints();
  vtkSetMacro(PinnedArrayName, std::string);
  vtkGetMacro(PinnedArrayName, std::string);
  ///@}

protected:
  vtkBioMeshRemesh() = default;
  ~vtkBioMeshRemesh() override = default;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  double TargetEdgeLength = 2.0;
  double Adaptivity = 0.0;
  double MinimumEdgeLength = 0.0;
  double MaximumEdgeLength = 0.0;
  int NumberOfIterations = 8;
  std::vector<vtkIdType> PinnedPoints;
  std::string PinnedArrayName;

private:
  vtkBioMeshRemesh(const vtkBioMeshRemesh&) = delete;
  void operator=(const vtkBioMeshRemesh&) = delete;
};

#endif
