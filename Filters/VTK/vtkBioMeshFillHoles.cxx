#include "vtkBioMeshFillHoles.h"

#include <vtkCellData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkLogger.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>
#include <vtkUnsignedCharArray.h>

#include "fill_holes.h"
#include "vtkBioMeshConvert.h"

vtkStandardNewMacro(vtkBioMeshFillHoles);

int vtkBioMeshFillHoles::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  biomesh::FillHolesParams p;
  p.max_hole_edges = this->MaximumHoleEdges;
  p.refine = this->Refine;
  p.fair_patch = this->FairPatch;
  if (!biomesh::vtkconv::params_valid(this, p))
    return 0;
  vtkPolyData* input = vtkPolyData::GetData(inputVector[0], 0);
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  this->HolesFilled = this->HolesLeft = 0;
  biomesh::SurfaceMesh s;
  std::string error;
  if (!biomesh::vtkconv::polydata_to_surface(input, s, error))
  {
    vtkErrorMacro("Fill holes: " << error);
    return 0;
  }
  biomesh::FillHolesReport r;
  biomesh::SurfaceMesh out;
  try
  {
    out = biomesh::fill_holes(s, p, &r, biomesh::vtkconv::progress_of(this, 0.0, 0.95));
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Fill holes: " << e.what());
    return 0;
  }
  this->HolesFilled = int(r.loops_filled);
  this->HolesLeft = int(r.loops_too_large + r.loops_not_closed + r.loops_rejected);
  vtkLog(INFO, "fill holes: " << r.loops_found << " loops, " << r.loops_filled << " filled, "
                              << r.faces_added << " faces and " << r.points_added
                              << " points added");
  if (this->HolesLeft > 0)
  {
    vtkWarningMacro("Fill holes: " << this->HolesLeft << " holes left open (" << r.loops_too_large
                                   << " larger than " << p.max_hole_edges << " edges, "
                                   << r.loops_not_closed << " not closed loops, "
                                   << r.loops_rejected << " whose filling would duplicate faces)");
  }
  biomesh::vtkconv::surface_to_polydata(out, output);
  biomesh::vtkconv::pass_voxel_spacing(input, output);
  vtkNew<vtkUnsignedCharArray> patch;
  patch->SetName("Patch");
  patch->SetNumberOfValues(out.face_count());
  for (int64_t f = 0; f < out.face_count(); ++f)
    patch->SetValue(f, f >= s.face_count() ? 1 : 0);
  output->GetCellData()->AddArray(patch);
  this->UpdateProgress(1.0);
  return 1;
}

void vtkBioMeshFillHoles::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "MaximumHoleEdges: " << this->MaximumHoleEdges << "\n";
  os << indent << "Refine: " << this->Refine << "\n";
  os << indent << "FairPatch: " << this->FairPatch << "\n";
}
