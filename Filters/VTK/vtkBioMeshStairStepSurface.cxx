#include "vtkBioMeshStairStepSurface.h"

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDataObject.h>
#include <vtkDataSetAttributes.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkLogger.h>
#include <vtkMatrix3x3.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkTimerLog.h>

#include <algorithm>
#include <array>
#include <type_traits>

#include "stair_step_surface.h"
#include "vtkBioMeshConvert.h"

vtkStandardNewMacro(vtkBioMeshStairStepSurface);

vtkBioMeshStairStepSurface::vtkBioMeshStairStepSurface()
{
  // Default label array: the active point scalars.
  this->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, vtkDataSetAttributes::SCALARS);
}

void vtkBioMeshStairStepSurface::AddKeepLabel(int label)
{
  if (std::find(this->KeepLabels.begin(), this->KeepLabels.end(), label) == this->KeepLabels.end())
  {
    this->KeepLabels.push_back(label);
    this->Modified();
  }
}

void vtkBioMeshStairStepSurface::RemoveAllKeepLabels()
{
  if (!this->KeepLabels.empty())
  {
    this->KeepLabels.clear();
    this->Modified();
  }
}

int vtkBioMeshStairStepSurface::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  return 1;
}

int vtkBioMeshStairStepSurface::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkImageData* image = vtkImageData::GetData(inputVector[0], 0);
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  if (!image)
  {
    vtkErrorMacro("Stair-step surface: the input is not an image");
    return 0;
  }
  int association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
  vtkDataArray* array = this->GetInputArrayToProcess(0, inputVector, association);
  array = biomesh::vtkconv::label_array(image, array, association);
  std::array<int64_t, 3> dims;
  std::array<double, 3> spacing, origin;
  std::string error;
  const bool cellData = association == vtkDataObject::FIELD_ASSOCIATION_CELLS;
  if (!biomesh::vtkconv::image_geometry(image, array, cellData, dims, spacing, origin, error))
  {
    vtkErrorMacro("Stair-step surface: " << error);
    return 0;
  }
  biomesh::StairStepParams p;
  p.background = this->BackgroundLabel;
  p.keep.assign(this->KeepLabels.begin(), this->KeepLabels.end());
  p.resample = this->ResampleFactor;
  p.triangles = this->OutputTriangles;
  biomesh::SurfaceMesh surface;
  const biomesh::ProgressFn progress = biomesh::vtkconv::progress_of(this, 0, 0.9);
  // Labels of up to 32 bits are read where they are; other types are converted first.
  auto inPlace = [&](auto* typed)
  {
    using T = std::remove_const_t<std::remove_pointer_t<decltype(typed)>>;
    biomesh::LabelView<T> view;
    view.labels = typed;
    view.dims = dims;
    view.spacing = spacing;
    view.origin = origin;
    surface = biomesh::stair_step_surface(view, p, progress);
  };
  try
  {
    vtkNew<vtkTimerLog> timer;
    timer->StartTimer();
    void* raw = array->GetVoidPointer(0);
    switch (array->GetDataType())
    {
      case VTK_CHAR:
      case VTK_SIGNED_CHAR:
        inPlace(static_cast<const int8_t*>(raw));
        break;
      case VTK_UNSIGNED_CHAR:
        inPlace(static_cast<const uint8_t*>(raw));
        break;
      case VTK_SHORT:
        inPlace(static_cast<const int16_t*>(raw));
        break;
      case VTK_UNSIGNED_SHORT:
        inPlace(static_cast<const uint16_t*>(raw));
        break;
      case VTK_INT:
        inPlace(static_cast<const int32_t*>(raw));
        break;
      default:
      {
        biomesh::LabelVolume volume;
        if (!biomesh::vtkconv::image_to_labels(image, array, cellData, volume, error))
        {
          vtkErrorMacro("Stair-step surface: " << error);
          return 0;
        }
        surface = biomesh::stair_step_surface(volume, p, progress);
      }
    }
    timer->StopTimer();
    vtkLog(INFO, "stair-step surface: " << dims[0] * dims[1] * dims[2] << " voxels -> "
                                        << surface.face_count() << " faces, "
                                        << surface.point_count() << " points in "
                                        << timer->GetElapsedTime() << " s");
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Stair-step surface: " << e.what());
    return 0;
  }
  if (surface.face_count() == 0)
  {
    vtkWarningMacro("Stair-step surface: the image holds a single label after filtering "
                    "(nothing but background or one material filling everything), so there "
                    "is no interface; the output is empty");
  }
  biomesh::vtkconv::surface_to_polydata(surface, output);
  biomesh::vtkconv::apply_image_direction(image, output);
  this->UpdateProgress(1.0);
  return 1;
}

void vtkBioMeshStairStepSurface::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "BackgroundLabel: " << this->BackgroundLabel << "\n";
  os << indent << "KeepLabels:";
  for (int l : this->KeepLabels)
    os << " " << l;
  os << "\n" << indent << "ResampleFactor: " << this->ResampleFactor << "\n";
  os << indent << "OutputTriangles: " << this->OutputTriangles << "\n";
}
