#include "vtkBioMeshRefineBase.h"

#include <vtkDataSet.h>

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

bool vtkBioMeshRefineBase::ReadMarks(vtkDataSet* input, std::vector<uint8_t>& marks, const char* who)
{
  marks.clear();
  if (this->MarkArrayName.empty())
    return true;
  std::string error;
  if (!biomesh::vtkconv::cell_marks(input, this->MarkArrayName, marks, error))
  {
    vtkErrorMacro(<< who << ": " << error);
    return false;
  }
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
