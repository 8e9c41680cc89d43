/**
 * @class   vtkBioMeshRefineHex
 * @brief   Conformal refinement of marked hexahedra: convex 27:1 templates or node-based
 *          recursive dicing, chosen by the BioMesh3D paper's rule.
 *
 * The marked cells (and the nodes in the spheres) mark nodes. Scheme CONVEX grows the marked
 * nodes until every hex's marked corners form a template configuration (none, a corner, an
 * edge, a face, all), then splits every hex by its template: fully marked hexes 27:1, the
 * templates around them make the transition (Schneiders-style 3-refinement). Scheme NODE
 * applies the one-node template (a hex splits into 4 around a marked corner) recursively at
 * every marked corner: no growth, so a sparse wire-like mark stays sparse. AUTOMATIC (default)
 * takes CONVEX when the grown node set is less than twice the marked one, else NODE. No
 * hanging nodes either way. `Material` and every other cell array are carried to the children;
 * Smooth runs the mesh improvement (untangle, shape) afterwards with boundary and interface
 * nodes sliding on their surfaces.
 *
 * Input: vtkUnstructuredGrid of hexahedra (or voxels) with cell array `Material`.
 * Output: the refined hexes.
 * @sa biomesh::refine_hexes, vtkBioMeshRefineTet, vtkBioMeshImproveMesh
 */
#ifndef vtkBioMeshRefineHex_h
#define vtkBioMeshRefineHex_h

#include "vtkBioMeshRefineBase.h"

class BIOMESH3DFILTERS_EXPORT vtkBioMeshRefineHex : public vtkBioMeshRefineBase
{
public:
  static vtkBioMeshRefineHex* New();
  vtkTypeMacro(vtkBioMeshRefineHex, vtkBioMeshRefineBase);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum Schemes
  {
    AUTOMATIC = 0,
    CONVEX = 1,
    NODE = 2
  };

  ///@{
  /// The scheme (default AUTOMATIC).
  vtkSetMacro(Scheme, int);
  vtkGetMacro(Scheme, int);
  ///@}

  ///@{
  /// Improve the refined mesh afterwards (default off).
  vtkSetMacro(Smooth, bool);
  vtkGetMacro(Smooth, bool);
  vtkBooleanMacro(Smooth, bool);
  ///@}

  /// The scheme the last run used (CONVEX or NODE).
  vtkGetMacro(SchemeUsed, int);

protected:
  vtkBioMeshRefineHex() = default;
  ~vtkBioMeshRefineHex() override = default;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int Scheme = AUTOMATIC;
  bool Smooth = false;
  int SchemeUsed = CONVEX;

private:
  vtkBioMeshRefineHex(const vtkBioMeshRefineHex&) = delete;
  void operator=(const vtkBioMeshRefineHex&) = delete;
};

#endif
