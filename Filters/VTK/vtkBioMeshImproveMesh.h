/**
 * @class   vtkBioMeshImproveMesh
 * @brief   Volumetric mesh improvement of tet and hex meshes: Laplacian, smart Laplacian,
 *          untangling, shape optimisation, and for tets topological improvement.
 *
 * Methods (Method property): LAPLACIAN moves each free node to the average of its edge
 * neighbours (fast, can invert elements); SMART_LAPLACIAN accepts that move only where the
 * worst incident quality does not drop and nothing inverts; UNTANGLE removes inverted
 * elements by minimising Knupp's untangling function; SHAPE minimises the summed inverse mean
 * ratio (never inverts, never raises the sum); FULL (default) untangles, then interleaves shape
 * optimisation with edge removal, 2-3 flips and cavity insertion (tets).
 * Boundary and interface nodes are fixed or slide on the input surface (SurfaceNodes);
 * pinned points never move; the improvement can be restricted to some materials. `Material`
 * and other cell data of surviving cells are kept; flips create cells with the `Material` of
 * the cells they replace.
 *
 * Input: vtkUnstructuredGrid of tetrahedra or hexahedra with cell array `Material` (zeros
 * assumed when absent). Output: the improved grid (tets or hexes, `Material`).
 * @sa biomesh::improve_mesh, vtkBioMeshQuality
 */
#ifndef vtkBioMeshImproveMesh_h
#define vtkBioMeshImproveMesh_h

#include "BioMesh3DFiltersModule.h"
#include <vtkUnstructuredGridAlgorithm.h>

#include <string>
#include <vector>

class BIOMESH3DFILTERS_EXPORT vtkBioMeshImproveMesh : public vtkUnstructuredGridAlgorithm
{
public:
  static vtkBioMeshImproveMesh* New();
  vtkTypeMacro(vtkBioMeshImproveMesh, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum Methods
  {
    LAPLACIAN = 0,
    SMART_LAPLACIAN = 1,
    UNTANGLE = 2,
    SHAPE = 3,
    FULL = 4
  };

  ///@{
  /// The method (default FULL).
  vtkSetMacro(Method, int);
  vtkGetMacro(Method, int);
  ///@}

  ///@{
  /// Sweeps (default 20).
  vtkSetMacro(NumberOfIterations, int);
  vtkGetMacro(NumberOfIterations, int);
  ///@}

  ///@{
  /// Flips and insertion for tets in the FULL method (default on).
  vtkSetMacro(Topological, bool);
  vtkGetMacro(Topological, bool);
  vtkBooleanMacro(Topological, bool);
  ///@}

  ///@{
  /// Boundary and interface nodes: 0 fixed, 1 slide on the input surface (default 1).
  vtkSetMacro(SurfaceNodes, int);
  vtkGetMacro(SurfaceNodes, int);
  ///@}

  ///@{
  /// Surface nodes whose faces turn by more than this many degrees stay fixed (default 25).
  vtkSetMacro(CreaseAngle, double);
  vtkGetMacro(CreaseAngle, double);
  ///@}

  ///@{
  /// Point ids that never move.
  void AddPinnedPoint(vtkIdType id);
  void RemoveAllPinnedPoints();
  ///@}

  ///@{
  /// Name of a point array whose non-zero points never move (default none).
  vtkSetMacro(PinnedArrayName, std::string);
  vtkGetMacro(PinnedArrayName, std::string);
  ///@}

  ///@{
  /// Improve only cells of these materials (default: all).
  void AddMaterial(int label);
  void RemoveAllMaterials();
  ///@}

protected:
  vtkBioMeshImproveMesh() = default;
  ~vtkBioMeshImproveMesh() override = default;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int Method = FULL;
  int NumberOfIterations = 20;
  bool Topological = true;
  int SurfaceNodes = 1;
  double CreaseAngle = 10.0;
  std::vector<vtkIdType> PinnedPoints;
  std::string PinnedArrayName;
  std::vector<int> Materials;

private:
  vtkBioMeshImproveMesh(const vtkBioMeshImproveMesh&) = delete;
  void operator=(const vtkBioMeshImproveMesh&) = delete;
};

#endif
