/**
 * @class   vtkBioMeshRefineBase
 * @brief   What the refinement filters share: which cells to refine (a cell array, materials,
 *          spheres) and how many levels.
 *
 * A cell is marked when its value in the cell array MarkArrayName is non-zero, when its
 * Material is one of Materials, or when it lies in one of the spheres (a node or its centre
 * inside). Marks that select nothing (a sphere outside the mesh, a material it does not
 * have, an all-zero array) fail with a message giving the mesh's bounds and materials.
 * @sa vtkBioMeshRefineTet, vtkBioMeshRefineHex
 */
#ifndef vtkBioMeshRefineBase_h
#define vtkBioMeshRefineBase_h

#include "BioMesh3DFiltersModule.h"
#include <vtkUnstructuredGridAlgorithm.h>

#include <array>
#include <string>
#include <vector>

class vtkDataSet;
namespace biomesh
{
struct VolumeMesh;
}

class BIOMESH3DFILTERS_EXPORT vtkBioMeshRefineBase : public vtkUnstructuredGridAlgorithm
{
public:
  vtkTypeMacro(vtkBioMeshRefineBase, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Name of a cell array whose non-zero cells are refined (default none).
  vtkSetMacro(MarkArrayName, std::string);
  vtkGetMacro(MarkArrayName, std::string);
  ///@}

  ///@{
  /// Refine the cells of these materials (default none).
  void AddMaterial(int label);
  void RemoveAllMaterials();
  ///@}

  ///@{
  /// Refine around these spheres (centre and radius; default none).
  void AddSphere(double x, double y, double z, double radius);
  void RemoveAllSpheres();
  ///@}

  ///@{
  /// Refinement levels (default 1).
  vtkSetMacro(NumberOfLevels, int);
  vtkGetMacro(NumberOfLevels, int);
  ///@}

protected:
  vtkBioMeshRefineBase() = default;
  ~vtkBioMeshRefineBase() override = default;

  /// Reads the input mesh, the cell marks from MarkArrayName and the materials; false (error
  /// reported, prefixed by `who`) when the input is not a tet or hex mesh or the array is missing.
  bool ReadInput(vtkInformationVector** inputVector, biomesh::VolumeMesh& mesh,
    std::vector<uint8_t>& marks, std::vector<int32_t>& materials, const char* who);

  std::string MarkArrayName;
  std::vector<int> Materials;
  std::vector<std::array<double, 4>> Spheres;
  int NumberOfLevels = 1;

private:
  vtkBioMeshRefineBase(const vtkBioMeshRefineBase&) = delete;
  void operator=(const vtkBioMeshRefineBase&) = delete;
};

#endif
