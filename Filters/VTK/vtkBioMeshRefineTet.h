/**
 * @class   vtkBioMeshRefineTet
 * @brief   Conforming refinement of marked tetrahedra by longest-edge bisection with
 *          propagation (Rivara): no hanging nodes, interfaces and volumes kept exactly.
 *
 * Each level halves the longest edge of every marked tet: its pieces are bisected across their
 * longest edges until none is longer than half the tet's longest edge; neighbours are split as
 * far as conformity needs. New nodes are edge midpoints, so material interfaces and the boundary
 * do not move. `Material` and every other cell array are carried to the children.
 *
 * Input: vtkUnstructuredGrid of tetrahedra with cell array `Material` (zeros when absent).
 * Output: the refined tets.
 * @sa biomesh::refine_tets, vtkBioMeshRefineHex
 */
#ifndef vtkBioMeshRefineTet_h
#define vtkBioMeshRefineTet_h

#include "vtkBioMeshRefineBase.h"

class BIOMESH3DFILTERS_EXPORT vtkBioMeshRefineTet : public vtkBioMeshRefineBase
{
public:
  static vtkBioMeshRefineTet* New();
  vtkTypeMacro(vtkBioMeshRefineTet, vtkBioMeshRefineBase);

protected:
  vtkBioMeshRefineTet() = default;
  ~vtkBioMeshRefineTet() override = default;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkBioMeshRefineTet(const vtkBioMeshRefineTet&) = delete;
  void operator=(const vtkBioMeshRefineTet&) = delete;
};

#endif
