/**
 * @class   vtkBioMeshStairStepSurface
 * @brief   Label image to the exact multi-material voxel boundary surface.
 *
 * Every face between two voxels of different labels appears exactly once (voxels outside the
 * image count as background), as two triangles or one quad, with merged points at the voxel
 * corners. Output cell array `Materials` (int, 2 components): the labels on the two sides,
 * smaller first; each face's normal points from the first into the second. The result is a
 * partition of space: every material's boundary is closed and consistently oriented; edges
 * are non-manifold where three or more materials meet (junction curves) and where voxels of
 * a material touch only along an edge.
 *
 * The labels come from the input array to process 0 (default: the point scalars), of any
 * integer type; floating-point arrays are accepted when every value is a whole number.
 * Options: background label, labels to keep (others merged into the background), integer
 * resampling by majority vote, triangles or quads. Multithreaded with vtkSMPTools.
 *
 * @warning An image with a non-identity direction matrix is meshed in index space and the
 * points are then mapped through the direction matrix.
 * @sa biomesh::stair_step_surface, vtkBioMeshTetrahedralize
 */
#ifndef vtkBioMeshStairStepSurface_h
#define vtkBioMeshStairStepSurface_h

#include "BioMesh3DFiltersModule.h"
#include <vtkPolyDataAlgorithm.h>

#include <vector>

class BIOMESH3DFILTERS_EXPORT vtkBioMeshStairStepSurface : public vtkPolyDataAlgorithm
{
public:
  static vtkBioMeshStairStepSurface* New();
  vtkTypeMacro(vtkBioMeshStairStepSurface, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Label of empty space, also assumed outside the image (default 0).
  vtkSetMacro(BackgroundLabel, int);
  vtkGetMacro(BackgroundLabel, int);
  ///@}

  ///@{
  /// Labels to keep; all others are merged into the background. None (default): keep all.
  void AddKeepLabel(int label);
  void RemoveAllKeepLabels();
  int GetNumberOfKeepLabels() const { return static_cast<int>(this->KeepLabels.size()); }
  ///@}

  ///@{
  /// Integer downsampling factor with majority vote, applied first (default 1: none).
  vtkSetMacro(ResampleFactor, int);
  vtkGetMacro(ResampleFactor, int);
  ///@}

  ///@{
  /// Output triangles (default on) or quads.
  vtkSetMacro(OutputTriangles, bool);
  vtkGetMacro(OutputTriangles, bool);
  vtkBooleanMacro(OutputTriangles, bool);
  ///@}

  ///@{
  /// Anisotropic voxels: cut each voxel face into near-square pieces: 0 off, 1 on, 2 auto
  /// (default; see biomesh::StairStepParams::square_faces).
  vtkSetMacro(SquareFaces, int);
  vtkGetMacro(SquareFaces, int);
  ///@}

protected:
  vtkBioMeshStairStepSurface();
  ~vtkBioMeshStairStepSurface() override = default;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int BackgroundLabel = 0;
  std::vector<int> KeepLabels;
  int ResampleFactor = 1;
  bool OutputTriangles = true;
  int SquareFaces = 2;

private:
  vtkBioMeshStairStepSurface(const vtkBioMeshStairStepSurface&) = delete;
  void operator=(const vtkBioMeshStairStepSurface&) = delete;
};

#endif
