#include "vtkBioMeshHexFromLabels.h"

#include <vtkDataArray.h>
#include <vtkDataObject.h>
#include <vtkDataSetAttributes.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkLogger.h>
#include <vtkObjectFactory.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>

#include "hex_from_labels.h"
#include "vtkBioMeshConvert.h"

vtkStandardNewMacro(vtkBioMeshHexFromLabels);

vtkBioMeshHexFromLabels::vtkBioMeshHexFromLabels()
{
  this->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, vtkDataSetAttributes::SCALARS);
}

void vtkBioMeshHexFromLabels::AddKeepLabel(int label)
{
  if (std::find(this->KeepLabels.begin(), this->KeepLabels.end(), label) == this->KeepLabels.end())
  {
    this->KeepLabels.push_back(label);
    this->Modified();
  }
}

void vtkBioMeshHexFromLabels::RemoveAllKeepLabels()
{
  if (!this->KeepLabels.empty())
  {
    this->KeepLabels.clear();
    this->Modified();
  }
}

int vtkBioMeshHexFromLabels::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  return 1;
}

int vtkBioMeshHexFromLabels::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  biomesh::HexFromLabelsParams p;
  p.resample = this->ResampleFactor;
  p.background = this->BackgroundLabel;
  p.include_background = this->IncludeBackground;
  p.keep.assign(this->KeepLabels.begin(), this->KeepLabels.end());
  if (!biomesh::vtkconv::params_valid(this, p))
    return 0;
  vtkImageData* image = vtkImageData::GetData(inputVector[0], 0);
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector, 0);
  if (!image)
  {
    vtkErrorMacro("Hex from labels: the input is not an image");
    return 0;
  }
  if (!biomesh::vtkconv::image_is_axis_aligned(image))
  {
    vtkErrorMacro("Hex from labels: the image has a rotated direction matrix; resample it to "
                  "axis-aligned first");
    return 0;
  }
  int association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
  vtkDataArray* array = biomesh::vtkconv::label_array(
    image, this->GetInputArrayToProcess(0, inputVector, association), association);
  biomesh::LabelVolume labels;
  std::string error;
  if (!biomesh::vtkconv::image_to_labels(
        image, array, association == vtkDataObject::FIELD_ASSOCIATION_CELLS, labels, error))
  {
    vtkErrorMacro("Hex from labels: " << error);
    return 0;
  }
  this->UpdateProgress(0.1);
  biomesh::HexFromLabelsReport rep;
  try
  {
    const biomesh::VolumeMesh m =
      biomesh::hex_from_labels(labels, p, &rep, biomesh::vtkconv::progress_of(this, 0.1, 0.8));
    labels = biomesh::LabelVolume(); // free the labels before the output is built
    biomesh::vtkconv::volume_to_ugrid(m, output);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Hex from labels: " << e.what());
    return 0;
  }
  vtkLog(INFO, "hex from labels: " << rep.hexes << " hexes, " << rep.nodes << " nodes on a "
                                   << rep.dims[0] << "x" << rep.dims[1] << "x" << rep.dims[2]
                                   << " grid");
  this->UpdateProgress(1.0);
  return 1;
}

void vtkBioMeshHexFromLabels::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ResampleFactor: " << this->ResampleFactor << "\n";
  os << indent << "BackgroundLabel: " << this->BackgroundLabel << "\n";
  os << indent << "IncludeBackground: " << this->IncludeBackground << "\n";
}
