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
  biomesh::vtkconv::add_to_list(this, this->KeepLabels, label, true);
}

void vtkBioMeshStairStepSurface::RemoveAllKeepLabels()
{
  biomesh::vtkconv::clear_list(this, this->KeepLabels);
}

int vtkBioMeshStairStepSurface::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  return 1;
}

int vtkBioMeshStairStepSurface::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  biomesh::StairStepParams p;
  p.background = this->BackgroundLabel;
  p.keep.assign(this->KeepLabels.begin(), this->KeepLabels.end());
  p.resample = this->ResampleFactor;
  p.triangles = this->OutputTriangles;
  p.square_faces = static_cast<biomesh::SquareFaces>(this->SquareFaces);
  if (!biomesh::vtkconv::params_valid(this, p))
    return 0;
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  int association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
  vtkDataArray* selected = this->GetInputArrayToProcess(0, inputVector, association);
  vtkImageData* image = nullptr;
  vtkDataArray* array = nullptr;
  bool cellData = false;
  if (!biomesh::vtkconv::label_image_input(
        this, "Stair-step surface", inputVector, selected, association, image, array, cellData))
    return 0;
  std::string error;
  biomesh::SurfaceMesh surface;
  const biomesh::ProgressFn progress = biomesh::vtkconv::progress_of(this, 0, 0.9);
  try
  {
    vtkNew<vtkTimerLog> timer;
    timer->StartTimer();
    // Labels of up to 32 bits are read where they are; other types are converted first.
    int64_t voxels = 0;
    if (!biomesh::vtkconv::with_label_view(
          image, array, cellData,
          [&](const auto& view)
          {
            voxels = view.voxel_count();
            surface = biomesh::stair_step_surface(view, p, progress);
          },
          error))
    {
      vtkErrorMacro("Stair-step surface: " << error);
      return 0;
    }
    timer->StopTimer();
    vtkLog(INFO, "stair-step surface: " << voxels << " voxels -> " << surface.face_count()
                                        << " faces, " << surface.point_count() << " points in "
                                        << timer->GetElapsedTime() << " s");
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Stair-step surface: " << e.what());
    return 0;
  }
  biomesh::vtkconv::label_surface_output(
    this, "Stair-step surface", surface, image, this->ResampleFactor, output);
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
