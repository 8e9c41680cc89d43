#include "vtkBioMeshImproveMesh.h"

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkLogger.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>

#include "improve_mesh.h"
#include "vtkBioMeshConvert.h"

vtkStandardNewMacro(vtkBioMeshImproveMesh);

void vtkBioMeshImproveMesh::AddPinnedPoint(vtkIdType id)
{
  this->PinnedPoints.push_back(id);
  this->Modified();
}

void vtkBioMeshImproveMesh::RemoveAllPinnedPoints()
{
  if (!this->PinnedPoints.empty())
  {
    this->PinnedPoints.clear();
    this->Modified();
  }
}

void vtkBioMeshImproveMesh::AddMaterial(int label)
{
  this->Materials.push_back(label);
  this->Modified();
}

void vtkBioMeshImproveMesh::RemoveAllMaterials()
{
  if (!this->Materials.empty())
  {
    this->Materials.clear();
    this->Modified();
  }
}

int vtkBioMeshImproveMesh::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  biomesh::ImproveParams p;
  p.method = static_cast<biomesh::ImproveMethod>(this->Method);
  p.iterations = this->NumberOfIterations;
  p.topological = this->Topological;
  p.surface_nodes = static_cast<biomesh::SurfaceNodes>(this->SurfaceNodes);
  p.crease_angle = this->CreaseAngle;
  p.materials.assign(this->Materials.begin(), this->Materials.end());
  if (!biomesh::vtkconv::params_valid(this, p))
    return 0;
  vtkUnstructuredGrid* input = vtkUnstructuredGrid::GetData(inputVector[0], 0);
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector, 0);
  biomesh::VolumeMesh mesh;
  std::string error;
  if (!biomesh::vtkconv::dataset_to_volume(input, mesh, false, error))
  {
    vtkErrorMacro("Improve mesh: " << error);
    return 0;
  }
  for (vtkIdType id : this->PinnedPoints)
  {
    if (id < 0 || id >= input->GetNumberOfPoints())
    {
      vtkErrorMacro("Improve mesh: pinned point id " << id << " is out of range");
      return 0;
    }
    p.pinned.push_back(id);
  }
  if (!this->PinnedArrayName.empty())
  {
    vtkDataArray* a = input->GetPointData()->GetArray(this->PinnedArrayName.c_str());
    if (!a)
    {
      vtkErrorMacro("Improve mesh: the pinned-point array '"
                    << this->PinnedArrayName << "' is not a point array of the input");
      return 0;
    }
    for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
      if (a->GetComponent(i, 0) != 0)
        p.pinned.push_back(i);
  }
  biomesh::ImproveReport report;
  biomesh::VolumeMesh out;
  try
  {
    out = biomesh::improve_mesh(mesh, p, &report, biomesh::vtkconv::progress_of(this, 0.0, 0.95));
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Improve mesh: " << e.what());
    return 0;
  }
  vtkLog(INFO, "improve mesh: mean ratio min "
                 << report.min_quality_before << " -> " << report.min_quality_after << ", mean "
                 << report.mean_quality_before << " -> " << report.mean_quality_after
                 << "; inverted " << report.inverted_before << " -> " << report.inverted_after
                 << "; " << report.edge_removals << " edge removals, " << report.flips23
                 << " 2-3 flips, " << report.insertions << " insertions (" << report.edge_splits
                 << " edge splits)");
  if (report.inverted_after > 0)
  {
    vtkWarningMacro("Improve mesh: " << report.inverted_after << " cells are still inverted");
  }
  biomesh::vtkconv::volume_to_ugrid(out, output);
  // Point data is kept when the points are (no insertion); the geometry changed anyway.
  if (out.point_count() == mesh.point_count())
  {
    for (int i = 0; i < input->GetPointData()->GetNumberOfArrays(); ++i)
      output->GetPointData()->AddArray(input->GetPointData()->GetAbstractArray(i));
  }
  this->UpdateProgress(1.0);
  return 1;
}

void vtkBioMeshImproveMesh::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Method: " << this->Method << "\n";
  os << indent << "NumberOfIterations: " << this->NumberOfIterations << "\n";
  os << indent << "Topological: " << this->Topological << "\n";
  os << indent << "SurfaceNodes: " << this->SurfaceNodes << "\n";
  os << indent << "CreaseAngle: " << this->CreaseAngle << "\n";
}
