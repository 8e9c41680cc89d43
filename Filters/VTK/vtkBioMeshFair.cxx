#include "vtkBioMeshFair.h"

#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkLogger.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

#include "fair.h"
#include "vtkBioMeshConvert.h"

vtkStandardNewMacro(vtkBioMeshFair);

void vtkBioMeshFair::AddPinnedPoint(vtkIdType id)
{
  biomesh::vtkconv::add_to_list(this, this->PinnedPoints, id);
}

void vtkBioMeshFair::RemoveAllPinnedPoints()
{
  biomesh::vtkconv::clear_list(this, this->PinnedPoints);
}

int vtkBioMeshFair::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  biomesh::FairParams p;
  p.iterations = this->NumberOfIterations;
  p.lambda = this->Lambda;
  p.pass_band = this->PassBand;
  p.mu = this->Mu;
  p.weighting = static_cast<biomesh::FairWeighting>(this->Weighting);
  p.smooth_curves = this->SmoothCurves;
  p.prevent_intersections = this->PreventIntersections;
  vtkPolyData* input = vtkPolyData::GetData(inputVector[0], 0);
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  biomesh::SurfaceMesh s;
  if (!biomesh::vtkconv::pinned_surface_input(
        this, "Fair", p, input, this->PinnedPoints, this->PinnedArrayName, s))
    return 0;
  biomesh::FairReport report;
  biomesh::SurfaceMesh out;
  try
  {
    out = biomesh::fair(s, p, &report, biomesh::vtkconv::progress_of(this, 0.0, 0.95));
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Fair: " << e.what());
    return 0;
  }
  vtkLog(INFO, "fair: " << report.sheet_vertices << " sheet, " << report.curve_vertices
                        << " curve, " << report.corners << " corner vertices; " << report.ear_flips
                        << " ear flips; " << report.reverted_vertices << " moves undone, "
                        << report.resmoothed_vertices << " of them smoothed again by averaging; "
                        << report.kept_bubbles << " small closed components kept unfaired");
  const int64_t left = report.reverted_vertices - report.resmoothed_vertices;
  if (left > 0)
  {
    vtkWarningMacro("Fair: " << left
                             << " vertices were put back where they were, because moving them "
                                "made triangles intersect (thin structures)");
  }
  biomesh::vtkconv::surface_to_polydata(out, output);
  biomesh::vtkconv::pass_voxel_spacing(input, output);
  biomesh::vtkconv::add_vertex_kinds(out, output);
  this->UpdateProgress(1.0);
  return 1;
}

void vtkBioMeshFair::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfIterations: " << this->NumberOfIterations << "\n";
  os << indent << "Lambda: " << this->Lambda << "\n";
  os << indent << "PassBand: " << this->PassBand << "\n";
  os << indent << "Mu: " << this->Mu << "\n";
  os << indent << "Weighting: " << this->Weighting << "\n";
  os << indent << "SmoothCurves: " << this->SmoothCurves << "\n";
  os << indent << "PreventIntersections: " << this->PreventIntersections << "\n";
  os << indent << "PinnedPoints: " << this->PinnedPoints.size() << "\n";
  os << indent << "PinnedArrayName: " << this->PinnedArrayName << "\n";
}
