/**
 * @class   vtkBioMeshHexFromLabels
 * @brief   Label image to a conformal hexahedral mesh: one hex per (resampled) voxel of the
 *          kept labels, nodes shared between materials.
 *
 * Input: vtkImageData with an integer label array (point or cell data, chosen with
 * SetInputArrayToProcess; default the point scalars). Output: vtkUnstructuredGrid of
 * VTK_HEXAHEDRON cells with cell array `Material` (the voxel's label). Options: majority-vote
 * resampling, labels to keep, the background label and whether to mesh it. Memory: about 92
 * bytes per hex in the algorithm plus the VTK output (~100 bytes per hex).
 * @sa biomesh::hex_from_labels, vtkBioMeshHexLayerInsertion, vtkBioMeshImproveMesh
 */
#ifndef vtkBioMeshHexFromLabels_h
#define vtkBioMeshHexFromLabels_h

#include "BioMesh3DFiltersModule.h"
#include <vtkUnstructuredGridAlgorithm.h>

#include <vector>

class BIOMESH3DFILTERS_EXPORT vtkBioMeshHexFromLabels : public vtkUnstructuredGridAlgorithm
{
public:
  static vtkBioMeshHexFromLabels* New();
  vtkTypeMacro(vtkBioMeshHexFromLabels, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Majority-vote downsampling factor (1 = one hex per voxel; default 1).
  vtkSetMacro(ResampleFactor, int);
  vtkGetMacro(ResampleFactor, int);
  ///@}

  ///@{
  /// Label that is not meshed unless IncludeBackground (default 0).
  vtkSetMacro(BackgroundLabel, int);
  vtkGetMacro(BackgroundLabel, int);
  ///@}

  ///@{
  /// Mesh the background label too (default off).
  vtkSetMacro(IncludeBackground, vtkTypeBool);
  vtkGetMacro(IncludeBackground, vtkTypeBool);
  vtkBooleanMacro(IncludeBackground, vtkTypeBool);
  ///@}

  ///@{
  /// Labels to mesh (empty: every label but the background).
  void AddKeepLabel(int label);
  void RemoveAllKeepLabels();
  int GetNumberOfKeepLabels() const { return static_cast<int>(this->KeepLabels.size()); }
  ///@}

protected:
  vtkBioMeshHexFromLabels();
  ~vtkBioMeshHexFromLabels() override = default;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int ResampleFactor = 1;
  int BackgroundLabel = 0;
  vtkTypeBool IncludeBackground = 0;
  std::vector<int> KeepLabels;

private:
  vtkBioMeshHexFromLabels(const vtkBioMeshHexFromLabels&) = delete;
  void operator=(const vtkBioMeshHexFromLabels&) = delete;
};

#endif
