/**
 * @class   vtkBioMeshQuality
 * @brief   Verdict element quality of tetrahedra and hexahedra, per cell, per material.
 *
 * Output 0: the input mesh with cell arrays ScaledJacobian, AspectRatio, Shape, Volume,
 * MinDihedralAngle and MaxDihedralAngle (degrees). Tets: Verdict's scaled Jacobian, aspect
 * ratio and shape; dihedral angles from face normals (this VTK's vtkMeshQuality tet minimum
 * angle is not the minimum dihedral angle). Hexes: Verdict's scaled Jacobian, maximum aspect
 * Frobenius as aspect ratio, shape; dihedral angles between the mean planes of adjacent faces.
 * Other cell types get NaN and are left out of the tables.
 *
 * Output 1: a table with one row per metric and group (all cells, then each `Material`
 * label): Metric, Material, Cells, Minimum, Average, Maximum (the form of the BioMesh3D
 * paper's quality tables).
 *
 * Output 2: a histogram of the scaled Jacobian: bin_extents (bin centres), bin_extents_start,
 * bin_extents_end, All, and one column per material ("Material 3"). The bin columns follow
 * ParaView's Histogram filter naming, so a bar chart view puts the centres on the x axis and
 * shows only the counts. The range is [0, 1], or [-1, 1] when cells are inverted.
 * @sa biomesh::tet_metrics, biomesh::hex_metrics
 */
#ifndef vtkBioMeshQuality_h
#define vtkBioMeshQuality_h

#include "BioMesh3DFiltersModule.h"
#include <vtkUnstructuredGridAlgorithm.h>

class BIOMESH3DFILTERS_EXPORT vtkBioMeshQuality : public vtkUnstructuredGridAlgorithm
{
public:
  static vtkBioMeshQuality* New();
  vtkTypeMacro(vtkBioMeshQuality, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Bins of the scaled-Jacobian histogram (default 20).
  vtkSetMacro(HistogramBins, int);
  vtkGetMacro(HistogramBins, int);
  ///@}

protected:
  vtkBioMeshQuality();
  ~vtkBioMeshQuality() override = default;

  int FillOutputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int HistogramBins = 20;

private:
  vtkBioMeshQuality(const vtkBioMeshQuality&) = delete;
  void operator=(const vtkBioMeshQuality&) = delete;
};

#endif
