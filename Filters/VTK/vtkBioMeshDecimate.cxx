#include "vtkBioMeshDecimate.h"

#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkLogger.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

#include "decimate.h"
#include "vtkBioMeshConvert.h"

vtkStandardNewMacro(vtkBioMeshDecimate);

void vtkBioMeshDecimate::AddPinnedPoint(vtkIdType id)
{
  biomesh::vtkconv::add_to_list(this, this->PinnedPoints, id);
}

void vtkBioMeshDecimate::RemoveAllPinnedPoints()
{
  biomesh::vtkconv::clear_list(this, this->PinnedPoints);
}

int vtkBioMeshDecimate::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  biomesh::DecimateParams p;
  p.target_reduction = this->TargetReduction;
  p.max_error = this->MaximumError;
  p.min_angle = this->MinimumAngle;
  p.finish_angle = this->FinishAngle;
  p.blocks = this->Blocks;
  p.max_edge = this->MaximumEdge;
  p.thickness_factor = this->ThicknessFactor;
  p.max_normal_change = this->MaximumNormalChange;
  p.preserve_volume = this->PreserveVolume;
  p.preserve_boundary = this->PreserveBoundary;
  p.prevent_intersections = this->PreventIntersections;
  p.flip_edges = this->FlipEdges;
  vtkPolyData* input = vtkPolyData::GetData(inputVector[0], 0);
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  p.voxel_spacing = biomesh::vtkconv::voxel_spacing_of(input);
  biomesh::SurfaceMesh s;
  if (!biomesh::vtkconv::pinned_surface_input(
        this, "Decimate", p, input, this->PinnedPoints, this->PinnedArrayName, s))
    return 0;
  biomesh::DecimateReport report;
  biomesh::SurfaceMesh out;
  try
  {
    out = biomesh::decimate(s, p, &report, biomesh::vtkconv::progress_of(this, 0.0, 0.95));
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Decimate: " << e.what());
    return 0;
  }
  vtkLog(INFO, "decimate: " << report.input_faces << " -> " << report.output_faces << " triangles, "
                            << report.collapses << " collapses, " << report.flips
                            << " flips; refused: topology " << report.rejected_topology
                            << ", normal " << report.rejected_normal << ", angle "
                            << report.rejected_angle << ", intersection "
                            << report.rejected_intersection);
  if (report.small_angle_faces > 0)
  {
    vtkWarningMacro("Decimate: " << report.small_angle_faces << " triangles remain below "
                                 << p.min_angle << " degrees (between vertices that cannot move)");
  }
  biomesh::vtkconv::surface_to_polydata(out, output);
  biomesh::vtkconv::pass_voxel_spacing(input, output);
  biomesh::vtkconv::add_vertex_kinds(out, output);
  this->UpdateProgress(1.0);
  return 1;
}

void vtkBioMeshDecimate::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "TargetReduction: " << this->TargetReduction << "\n";
  os << indent << "MaximumError: " << this->MaximumError << "\n";
  os << indent << "MinimumAngle: " << this->MinimumAngle << "\n";
  os << indent << "FinishAngle: " << this->FinishAngle << "\n";
  os << indent << "Blocks: " << this->Blocks << "\n";
  os << indent << "MaximumEdge: " << this->MaximumEdge << "\n";
  os << indent << "ThicknessFactor: " << this->ThicknessFactor << "\n";
  os << indent << "MaximumNormalChange: " << this->MaximumNormalChange << "\n";
  os << indent << "PreserveVolume: " << this->PreserveVolume << "\n";
  os << indent << "PreserveBoundary: " << this->PreserveBoundary << "\n";
  os << indent << "PreventIntersections: " << this->PreventIntersections << "\n";
  os << indent << "FlipEdges: " << this->FlipEdges << "\n";
}
