/**
 * @class   vtkBioMeshDecimate
 * @brief   Topology-preserving quadric decimation of a multi-material surface.
 *
 * Garland-Heckbert edge collapses ordered by quadric error, on the whole non-manifold
 * partition: corners stay, curve vertices collapse only along their junction curve, sheet
 * vertices within their sheet to the volume-preserving quadric optimum. A collapse is refused
 * when it would change topology (link condition, no new non-manifold edge, sheets and curves
 * never merged), flip or turn a normal too far, create a triangle below the minimum angle,
 * create an intersection, or exceed the error bound. Edge flips and a small-angle clean-up
 * follow. `Materials` is kept on every face.
 *
 * Output: the decimated triangle surface with `Materials` and point array `VertexKind`.
 * @sa biomesh::decimate, vtkBioMeshFair, vtkQuadricDecimation
 */
#ifndef vtkBioMeshDecimate_h
#define vtkBioMeshDecimate_h

#include "BioMesh3DFiltersModule.h"
#include <vtkPolyDataAlgorithm.h>

#include <string>
#include <vector>

class BIOMESH3DFILTERS_EXPORT vtkBioMeshDecimate : public vtkPolyDataAlgorithm
{
public:
  static vtkBioMeshDecimate* New();
  vtkTypeMacro(vtkBioMeshDecimate, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Fraction of triangles to remove (default 0.9).
  vtkSetMacro(TargetReduction, double);
  vtkGetMacro(TargetReduction, double);
  ///@}

  ///@{
  /// Largest quadric error as a distance in surface units; 0 (default): twice the median
  /// edge length; negative: unbounded.
  vtkSetMacro(MaximumError, double);
  vtkGetMacro(MaximumError, double);
  ///@}

  ///@{
  /// Minimum triangle angle in degrees a collapse may create (default 15).
  vtkSetMacro(MinimumAngle, double);
  vtkGetMacro(MinimumAngle, double);
  ///@}

  ///@{
  /// Last clean-up: triangles with an angle below this (degrees) are flipped or collapsed
  /// away (default 22; 0 = off).
  vtkSetMacro(FinishAngle, double);
  vtkGetMacro(FinishAngle, double);
  ///@}

  ///@{
  /// Blocks decimated in parallel, then their seams (DecimateParams::blocks): 0 (default) 1 under
  /// 100,000 triangles, else 2 per 800,000 begun, at most 8; 1 serial. The result depends on it,
  /// not on the threads.
  vtkSetMacro(Blocks, int);
  vtkGetMacro(Blocks, int);
  ///@}

  ///@{
  /// Longest edge a collapse may create, as a multiple of the median input edge (one voxel on
  /// stair-step surfaces); 0 (default) = no bound.
  vtkSetMacro(MaximumEdge, double);
  vtkGetMacro(MaximumEdge, double);
  /// Thickness sizing: no collapse lengthens an edge beyond this multiple of the local
  /// thickness of the layer (the distance to the nearest facing sheet); 0 off. Default 2.
  vtkSetMacro(ThicknessFactor, double);
  vtkGetMacro(ThicknessFactor, double);
  ///@}

  ///@{
  /// Largest normal change of a face in one collapse, degrees (default 60).
  vtkSetMacro(MaximumNormalChange, double);
  vtkGetMacro(MaximumNormalChange, double);
  ///@}

  ///@{
  /// Volume-preserving placement (default on).
  vtkSetMacro(PreserveVolume, bool);
  vtkGetMacro(PreserveVolume, bool);
  vtkBooleanMacro(PreserveVolume, bool);
  ///@}

  ///@{
  /// Keep the boundary of an open surface fixed (default on).
  vtkSetMacro(PreserveBoundary, bool);
  vtkGetMacro(PreserveBoundary, bool);
  vtkBooleanMacro(PreserveBoundary, bool);
  ///@}

  ///@{
  /// Refuse collapses that create intersections (default on).
  vtkSetMacro(PreventIntersections, bool);
  vtkGetMacro(PreventIntersections, bool);
  vtkBooleanMacro(PreventIntersections, bool);
  ///@}

  ///@{
  /// Flip edges afterwards to raise small angles (default on).
  vtkSetMacro(FlipEdges, bool);
  vtkGetMacro(FlipEdges, bool);
  vtkBooleanMacro(FlipEdges, bool);
  ///@}

  ///@{
  /// Point ids that are never removed or moved.
  void AddPinnedPoint(vtkIdType id);
  void RemoveAllPinnedPoints();
  ///@}

  ///@{
  /// Name of a point array whose non-zero points are kept (default: none).
  vtkSetMacro(PinnedArrayName, std::string);
  vtkGetMacro(PinnedArrayName, std::string);
  ///@}

protected:
  vtkBioMeshDecimate() = default;
  ~vtkBioMeshDecimate() override = default;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  double TargetReduction = 0.9;
  double MaximumError = 0.0;
  double MinimumAngle = 15.0;
  double FinishAngle = 22.0;
  int Blocks = 0;
  double MaximumEdge = 0.0;
  double ThicknessFactor = 2.0;
  double MaximumNormalChange = 60.0;
  bool PreserveVolume = true;
  bool PreserveBoundary = true;
  bool PreventIntersections = true;
  bool FlipEdges = true;
  std::vector<vtkIdType> PinnedPoints;
  std::string PinnedArrayName;

private:
  vtkBioMeshDecimate(const vtkBioMeshDecimate&) = delete;
  void operator=(const vtkBioMeshDecimate&) = delete;
};

#endif
