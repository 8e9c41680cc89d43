#include "vtkBioMeshRefineBase.h"

#include <vtkDataSet.h>
#include <vtkInformationVector.h>
#include <vtkUnstructuredGrid.h>

#include "vtkBioMeshConvert.h"

void vtkBioMeshRefineBase::AddMaterial(int label)
{
  this->Materials.push_back(label);
  this->Modified();
}

void vtkBioMeshRefineBase::RemoveAllMaterials()
{
  if (!this->Materials.empty())
  {
    this->Materials.clear();
    this->Modified();
  }
}

void vtkBioMeshRefineBase::AddSphere(double x, double y, double z, double radius)
{
  this->Spheres.push_back({ x, y, z, radius });
  this->Modified();
}

void vtkBioMeshRefineBase::RemoveAllSpheres()
{
  if (!this->Spheres.empty())
  {
    this->Spheres.clear();
    this->Modified();
  }
}

bool vtkBioMeshRefineBase::ReadInput(vtkInformationVector** inputVector, biomesh::VolumeMesh& mesh,
  std::vector<uint8_t>& marks, std::vector<int32_t>& materials, const char* who)
{
  vtkUnstructuredGrid* input = vtkUnstructuredGrid::GetData(inputVector[0], 0);
  std::string error;
  if (!biomesh::vtkconv::dataset_to_volume(input, mesh, false, error))
  {
    vtkErrorMacro(<< who << ": " << error);
    return false;
  }
  marks.clear();
  if (!this->MarkArrayName.empty() &&
      !biomesh::vtkconv::cell_marks(input, this->MarkArrayName, marks, error))
  {
    vtkErrorMacro(<< who << ": " << error);
    return false;
  }
  materials.assign(this->Materials.begin(), this->Materials.end());
  return true;
}

void vtkBioMeshRefineBase::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "MarkArrayName: " << this->MarkArrayName << "\n";
  os << indent << "Materials: " << this->Materials.size() << "\n";
  os << indent << "Spheres: " << this->Spheres.size() << "\n";
  os << indent << "NumberOfLevels: " << this->NumberOfLevels << "\n";
}
