/**
 * @class   vtkBioMeshFair
 * @brief   Taubin lambda|mu fairing of a multi-material surface, keeping the partition.
 *
 * Input: a triangle (or quad) surface with cell array `Materials`, e.g. a stair-step surface.
 * Sheet vertices (one material pair around them) move with their sheet neighbours,
 * junction-curve vertices along their curve, corners and pinned points stay. Weights: equal
 * (umbrella) or Desbrun's cotangent weights, recomputed each step. Triangles with two curve
 * edges get their third edge flipped first, and moves that would make triangles intersect
 * are undone, so the result stays a valid partition for TetGen.
 *
 * Output: the surface (quads split into triangles) with `Materials` and point array
 * `VertexKind` (0 sheet, 1 junction curve, 2 corner).
 * @sa biomesh::fair, vtkBioMeshDecimate
 */
#ifndef vtkBioMeshFair_h
#define vtkBioMeshFair_h

#include "BioMesh3DFiltersModule.h"
#include <vtkPolyDataAlgorithm.h>

#include <string>
#include <vector>

class BIOMESH3DFILTERS_EXPORT vtkBioMeshFair : public vtkPolyDataAlgorithm
{
public:
  static vtkBioMeshFair* New();
  vtkTypeMacro(vtkBioMeshFair, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum Weightings
  {
    UNIFORM = 0,
    COTANGENT = 1
  };

  ///@{
  /// lambda|mu step pairs (default 30).
  vtkSetMacro(NumberOfIterations, int);
  vtkGetMacro(NumberOfIterations, int);
  ///@}

  ///@{
  /// Positive step factor lambda (default 0.5).
  vtkSetMacro(Lambda, double);
  vtkGetMacro(Lambda, double);
  ///@}

  ///@{
  /// Pass band k_PB = 1/lambda + 1/mu (default 0.1), giving mu = 1 / (k_PB - 1/lambda).
  vtkSetMacro(PassBand, double);
  vtkGetMacro(PassBand, double);
  ///@}

  ///@{
  /// Explicit mu (< -lambda) overriding the pass band; 0 (default) uses the pass band.
  vtkSetMacro(Mu, double);
  vtkGetMacro(Mu, double);
  ///@}

  ///@{
  /// Edge weights (default UNIFORM).
  vtkSetMacro(Weighting, int);
  vtkGetMacro(Weighting, int);
  void SetWeightingToUniform() { this->SetWeighting(UNIFORM); }
  void SetWeightingToCotangent() { this->SetWeighting(COTANGENT); }
  ///@}

  ///@{
  /// Move junction-curve vertices along their curves (default on).
  vtkSetMacro(SmoothCurves, bool);
  vtkGetMacro(SmoothCurves, bool);
  vtkBooleanMacro(SmoothCurves, bool);
  ///@}

  ///@{
  /// Undo moves that make triangles intersect (default on).
  vtkSetMacro(PreventIntersections, bool);
  vtkGetMacro(PreventIntersections, bool);
  vtkBooleanMacro(PreventIntersections, bool);
  ///@}

  ///@{
  /// Point ids that never move.
  void AddPinnedPoint(vtkIdType id);
  void RemoveAllPinnedPoints();
  ///@}

  ///@{
  /// Name of a point array whose non-zero points never move (default: none).
  vtkSetMacro(PinnedArrayName, std::string);
  vtkGetMacro(PinnedArrayName, std::string);
  ///@}

protected:
  vtkBioMeshFair() = default;
  ~vtkBioMeshFair() override = default;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int NumberOfIterations = 30;
  double Lambda = 0.5;
  double PassBand = 0.1;
  double Mu = 0.0;
  int Weighting = UNIFORM;
  bool SmoothCurves = true;
  bool PreventIntersections = true;
  std::vector<vtkIdType> PinnedPoints;
  std::string PinnedArrayName;

private:
  vtkBioMeshFair(const vtkBioMeshFair&) = delete;
  void operator=(const vtkBioMeshFair&) = delete;
};

#endif
