/**
 * @class   vtkBioMeshSurfaceCheck
 * @brief   Finds what would make TetGen fail, before TetGen runs, and shows where.
 *
 * Input: a triangle (or quad) surface with cell array `Materials`.
 * Output 0: the surface with cell arrays Intersections (number of other triangles each one
 * intersects), Degenerate, Duplicate, OpenEdge (touches an edge where a material's boundary
 * is open: a hole), BadNonManifold (touches a non-manifold edge that is not a valid junction),
 * DiagonalContact (touches an edge where a material meets itself diagonally; TetGen copes),
 * Folded (touches an edge where two consecutive faces around it are less than 1 degree apart:
 * a material or the background squeezed flat, which TetGen fails on) and Problem (any of the
 * blocking ones), all 0/1 except Intersections.
 * Output 1: a summary table: Check, Count, BlocksTetGen.
 * Output 2: the problem edges as lines with cell array EdgeProblem (1 open, 2 bad
 * non-manifold, 3 diagonal contact, 4 folded), to show them over the surface.
 * @sa biomesh::check_surface
 */
#ifndef vtkBioMeshSurfaceCheck_h
#define vtkBioMeshSurfaceCheck_h

#include "BioMesh3DFiltersModule.h"
#include <vtkPolyDataAlgorithm.h>

class BIOMESH3DFILTERS_EXPORT vtkBioMeshSurfaceCheck : public vtkPolyDataAlgorithm
{
public:
  static vtkBioMeshSurfaceCheck* New();
  vtkTypeMacro(vtkBioMeshSurfaceCheck, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Look for intersecting triangles (default on).
  vtkSetMacro(CheckIntersections, bool);
  vtkGetMacro(CheckIntersections, bool);
  vtkBooleanMacro(CheckIntersections, bool);
  ///@}

  /// True if the last run found nothing that blocks TetGen.
  vtkGetMacro(TetGenReady, bool);

protected:
  vtkBioMeshSurfaceCheck();
  ~vtkBioMeshSurfaceCheck() override = default;

  int FillOutputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  bool CheckIntersections = true;
  bool TetGenReady = false;

private:
  vtkBioMeshSurfaceCheck(const vtkBioMeshSurfaceCheck&) = delete;
  void operator=(const vtkBioMeshSurfaceCheck&) = delete;
};

#endif
