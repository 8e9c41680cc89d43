#include "vtkBioMeshPhantomSource.h"

#include <vtkDataObject.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkUnsignedCharArray.h>

#include "phantom.h"
#include "vtkBioMeshConvert.h"

vtkStandardNewMacro(vtkBioMeshPhantomSource);

vtkBioMeshPhantomSource::vtkBioMeshPhantomSource()
{
  this->SetNumberOfInputPorts(0);
}

int vtkBioMeshPhantomSource::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  for (int a = 0; a < 3; ++a)
  {
    if (this->Dimensions[a] < 1 || !(this->Spacing[a] > 0))
    {
      vtkErrorMacro("Dimensions must be at least 1 and Spacing positive on every axis");
      return 0;
    }
  }
  int ext[6] = { 0, this->Dimensions[0] - 1, 0, this->Dimensions[1] - 1, 0,
    this->Dimensions[2] - 1 };
  outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), ext, 6);
  outInfo->Set(vtkDataObject::SPACING(), this->Spacing, 3);
  outInfo->Set(vtkDataObject::ORIGIN(), this->Origin, 3);
  vtkDataObject::SetPointDataActiveScalarInfo(outInfo, VTK_UNSIGNED_CHAR, 1);
  return 1;
}

int vtkBioMeshPhantomSource::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  biomesh::PhantomParams p;
  p.type = static_cast<biomesh::PhantomType>(this->PhantomType);
  for (int a = 0; a < 3; ++a)
  {
    p.dims[size_t(a)] = this->Dimensions[a];
    p.spacing[size_t(a)] = this->Spacing[a];
    p.origin[size_t(a)] = this->Origin[a];
  }
  p.seed = uint32_t(this->Seed);
  if (!biomesh::vtkconv::params_valid(this, p))
    return 0;
  vtkImageData* image = vtkImageData::GetData(outputVector, 0);
  biomesh::LabelVolume v;
  try
  {
    this->UpdateProgress(0.0);
    v = biomesh::make_phantom(p);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Phantom: " << e.what());
    return 0;
  }
  image->SetDimensions(this->Dimensions);
  image->SetSpacing(this->Spacing);
  image->SetOrigin(this->Origin);
  vtkNew<vtkUnsignedCharArray> labels;
  labels->SetName("Labels");
  labels->SetNumberOfValues(v.voxel_count());
  unsigned char* dst = labels->GetPointer(0);
  for (int64_t i = 0; i < v.voxel_count(); ++i)
    dst[i] = static_cast<unsigned char>(v.labels[size_t(i)]);
  image->GetPointData()->SetScalars(labels);
  this->UpdateProgress(1.0);
  return 1;
}

void vtkBioMeshPhantomSource::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "PhantomType: " << this->PhantomType << "\n";
  os << indent << "Dimensions: " << this->Dimensions[0] << " " << this->Dimensions[1] << " "
     << this->Dimensions[2] << "\n";
  os << indent << "Spacing: " << this->Spacing[0] << " " << this->Spacing[1] << " "
     << this->Spacing[2] << "\n";
  os << indent << "Origin: " << this->Origin[0] << " " << this->Origin[1] << " " << this->Origin[2]
     << "\n";
  os << indent << "Seed: " << this->Seed << "\n";
}
