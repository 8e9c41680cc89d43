/**
 * @class   vtkBioMeshEditSurface
 * @brief   Hand-editing tools for multi-material surfaces (the paper's repair of last resort).
 *
 * In this order: delete cells by id; add triangles by point-id triples, each with its two
 * material labels; merge points closer than a tolerance (faces that collapse are dropped);
 * drop degenerate and duplicate triangles; orient every material's boundary consistently
 * (normals from the smaller label into the larger); drop points no face uses. Each step can
 * be switched off. Keeps `Materials`.
 * @sa biomesh::delete_faces, biomesh::orient_consistently, vtkBioMeshFillHoles
 */
#ifndef vtkBioMeshEditSurface_h
#define vtkBioMeshEditSurface_h

#include "BioMesh3DFiltersModule.h"
#include <vtkPolyDataAlgorithm.h>

#include <vector>

class BIOMESH3DFILTERS_EXPORT vtkBioMeshEditSurface : public vtkPolyDataAlgorithm
{
public:
  static vtkBioMeshEditSurface* New();
  vtkTypeMacro(vtkBioMeshEditSurface, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Cells (triangles, after splitting quads) to delete.
  void AddDeleteCell(vtkIdType id);
  void RemoveAllDeleteCells();
  ///@}

  ///@{
  /// Triangles to add: point ids a, b, c and the material labels on either side.
  void AddTriangle(vtkIdType a, vtkIdType b, vtkIdType c, int low, int high);
  void RemoveAllTriangles();
  ///@}

  ///@{
  /// Merge points closer than MergeTolerance (default on, tolerance 0: exact duplicates).
  vtkSetMacro(MergePoints, bool);
  vtkGetMacro(MergePoints, bool);
  vtkBooleanMacro(MergePoints, bool);
  vtkSetMacro(MergeTolerance, double);
  vtkGetMacro(MergeTolerance, double);
  ///@}

  ///@{
  /// Drop degenerate and duplicate triangles (default on).
  vtkSetMacro(RemoveDegenerate, bool);
  vtkGetMacro(RemoveDegenerate, bool);
  vtkBooleanMacro(RemoveDegenerate, bool);
  ///@}

  ///@{
  /// Orient each material's boundary consistently (default on).
  vtkSetMacro(Orient, bool);
  vtkGetMacro(Orient, bool);
  vtkBooleanMacro(Orient, bool);
  ///@}

  ///@{
  /// Drop points no triangle uses (default on).
  vtkSetMacro(RemoveUnusedPoints, bool);
  vtkGetMacro(RemoveUnusedPoints, bool);
  vtkBooleanMacro(RemoveUnusedPoints, bool);
  ///@}

protected:
  vtkBioMeshEditSurface() = default;
  ~vtkBioMeshEditSurface() override = default;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  std::vector<vtkIdType> DeleteCells;
  std::vector<vtkIdType> Triangles;   // 3 per triangle
  std::vector<int> TriangleMaterials; // 2 per triangle
  bool MergePoints = true;
  double MergeTolerance = 0.0;
  bool RemoveDegenerate = true;
  bool Orient = true;
  bool RemoveUnusedPoints = true;

private:
  vtkBioMeshEditSurface(const vtkBioMeshEditSurface&) = delete;
  void operator=(const vtkBioMeshEditSurface&) = delete;
};

#endif
