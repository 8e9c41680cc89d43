#include "vtkBioMeshEllipsoidSource.h"

#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

#include "ellipsoid.h"
#include "vtkBioMeshConvert.h"

vtkStandardNewMacro(vtkBioMeshEllipsoidSource);

vtkBioMeshEllipsoidSource::vtkBioMeshEllipsoidSource()
{
  this->SetNumberOfInputPorts(0);
}

int vtkBioMeshEllipsoidSource::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  biomesh::EllipsoidParams p;
  p.centre = { this->Center[0], this->Center[1], this->Center[2] };
  p.radii = { this->Radii[0], this->Radii[1], this->Radii[2] };
  p.amplitude = this->BumpAmplitude;
  p.frequency = this->BumpFrequency;
  p.subdivisions = this->Subdivisions;
  p.inside = this->InsideLabel;
  p.outside = this->OutsideLabel;
  if (!biomesh::vtkconv::params_valid(this, p))
    return 0;
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  try
  {
    const biomesh::SurfaceMesh s = biomesh::bumpy_ellipsoid(p);
    biomesh::vtkconv::surface_to_polydata(s, output);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Ellipsoid source: " << e.what());
    return 0;
  }
  return 1;
}

void vtkBioMeshEllipsoidSource::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Center: " << this->Center[0] << " " << this->Center[1] << " " << this->Center[2]
     << "\n";
  os << indent << "Radii: " << this->Radii[0] << " " << this->Radii[1] << " " << this->Radii[2]
     << "\n";
  os << indent << "BumpAmplitude: " << this->BumpAmplitude << "\n";
  os << indent << "BumpFrequency: " << this->BumpFrequency << "\n";
  os << indent << "Subdivisions: " << this->Subdivisions << "\n";
  os << indent << "InsideLabel: " << this->InsideLabel << "\n";
  os << indent << "OutsideLabel: " << this->OutsideLabel << "\n";
}
