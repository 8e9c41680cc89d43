#include "vtkBioMeshSurfaceNets.h"

#include <vtkDataArray.h>
#include <vtkDataObject.h>
#include <vtkDataSetAttributes.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkLogger.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>
#include <vtkTimerLog.h>

#include <algorithm>
#include <array>

#include "surface_nets.h"
#include "vtkBioMeshConvert.h"

vtkStandardNewMacro(vtkBioMeshSurfaceNets);

vtkBioMeshSurfaceNets::vtkBioMeshSurfaceNets()
{
  this->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, vtkDataSetAttributes::SCALARS);
}

void vtkBioMeshSurfaceNets::AddKeepLabel(int label)
{
  biomesh::vtkconv::add_to_list(this, this->KeepLabels, label, true);
}

void vtkBioMeshSurfaceNets::RemoveAllKeepLabels()
{
  biomesh::vtkconv::clear_list(this, this->KeepLabels);
}

int vtkBioMeshSurfaceNets::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  return 1;
}

int vtkBioMeshSurfaceNets::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  biomesh::SurfaceNetsParams p;
  p.background = this->BackgroundLabel;
  p.keep.assign(this->KeepLabels.begin(), this->KeepLabels.end());
  p.resample = this->ResampleFactor;
  p.iterations = this->NumberOfIterations;
  p.relaxation = this->RelaxationFactor;
  p.taubin = this->Taubin;
  p.constraint = this->Constraint;
  p.smooth_curves = this->SmoothCurves;
  p.triangles = this->OutputTriangles;
  if (!biomesh::vtkconv::params_valid(this, p))
    return 0;
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  int association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
  vtkDataArray* selected = this->GetInputArrayToProcess(0, inputVector, association);
  vtkImageData* image = nullptr;
  vtkDataArray* array = nullptr;
  bool cellData = false;
  if (!biomesh::vtkconv::label_image_input(
        this, "Surface nets", inputVector, selected, association, image, array, cellData))
    return 0;
  biomesh::LabelVolume volume;
  std::string error;
  if (!biomesh::vtkconv::image_to_labels(image, array, cellData, volume, error))
  {
    vtkErrorMacro("Surface nets: " << error);
    return 0;
  }
  biomesh::SurfaceMesh surface;
  biomesh::SurfaceNetsReport rep;
  try
  {
    vtkNew<vtkTimerLog> timer;
    timer->StartTimer();
    surface = biomesh::surface_nets(volume, p, &rep, biomesh::vtkconv::progress_of(this, 0, 0.95));
    timer->StopTimer();
    vtkLog(INFO, "surface nets: " << volume.voxel_count() << " voxels -> " << surface.face_count()
                                  << " faces, " << surface.point_count() << " points ("
                                  << rep.curve_vertices << " on junction curves, " << rep.corners
                                  << " corners, " << rep.reverted_vertices
                                  << " relaxations undone against intersections) in "
                                  << timer->GetElapsedTime() << " s");
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Surface nets: " << e.what());
    return 0;
  }
  biomesh::vtkconv::label_surface_output(
    this, "Surface nets", surface, image, this->ResampleFactor, output);
  this->UpdateProgress(1.0);
  return 1;
}

void vtkBioMeshSurfaceNets::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "BackgroundLabel: " << this->BackgroundLabel << "\n";
  os << indent << "KeepLabels:";
  for (int l : this->KeepLabels)
    os << " " << l;
  os << "\n" << indent << "ResampleFactor: " << this->ResampleFactor << "\n";
  os << indent << "NumberOfIterations: " << this->NumberOfIterations << "\n";
  os << indent << "RelaxationFactor: " << this->RelaxationFactor << "\n";
  os << indent << "Taubin: " << this->Taubin << "\n";
  os << indent << "Constraint: " << this->Constraint << "\n";
  os << indent << "SmoothCurves: " << this->SmoothCurves << "\n";
  os << indent << "OutputTriangles: " << this->OutputTriangles << "\n";
}
