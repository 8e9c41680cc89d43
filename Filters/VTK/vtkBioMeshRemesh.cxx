#include "vtkBioMeshRemesh.h"

#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkLogger.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

#include "remesh.h"
#include "vtkBioMeshConvert.h"

vtkStandardNewMacro(vtkBioMeshRemesh);

void vtkBioMeshRemesh::AddPinnedPoint(vtkIdType id)
{
  biomesh::vtkconv::add_to_list(this, this->PinnedPoints, id);
}

void vtkBioMeshRemesh::RemoveAllPinnedPoints()
{
  biomesh::vtkconv::clear_list(this, this->PinnedPoints);
}

int vtkBioMeshRemesh::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  biomesh::RemeshParams p;
  p.target_edge = this->TargetEdgeLength;
  p.adaptivity = this->Adaptivity;
  p.min_edge = this->MinimumEdgeLength;
  p.max_edge = this->MaximumEdgeLength;
  p.iterations = this->NumberOfIterations;
  vtkPolyData* input = vtkPolyData::GetData(inputVector[0], 0);
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  biomesh::SurfaceMesh s;
  if (!biomesh::vtkconv::pinned_surface_input(
        this, "Remesh", p, input, this->PinnedPoints, this->PinnedArrayName, s))
    return 0;
  biomesh::RemeshReport rep;
  biomesh::SurfaceMesh out;
  try
  {
    out = biomesh::remesh(s, p, &rep, biomesh::vtkconv::progress_of(this, 0.0, 0.95));
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Remesh: " << e.what());
    return 0;
  }
  vtkLog(INFO, "remesh: " << rep.faces_in << " -> " << rep.faces_out << " triangles (" << rep.splits
                          << " splits, " << rep.collapses << " collapses, " << rep.flips
                          << " flips; " << rep.locked_vertices
                          << " vertices frozen against intersections) in " << rep.seconds << " s");
  biomesh::vtkconv::surface_to_polydata(out, output);
  biomesh::vtkconv::add_vertex_kinds(out, output);
  this->UpdateProgress(1.0);
  return 1;
}

void vtkBioMeshRemesh::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "TargetEdgeLength: " << this->TargetEdgeLength << "\n";
  os << indent << "Adaptivity: " << this->Adaptivity << "\n";
  os << indent << "MinimumEdgeLength: " << this->MinimumEdgeLength << "\n";
  os << indent << "MaximumEdgeLength: " << this->MaximumEdgeLength << "\n";
  os << indent << "NumberOfIterations: " << this->NumberOfIterations << "\n";
  os << indent << "PinnedPoints: " << this->PinnedPoints.size() << "\n";
  os << indent << "PinnedArrayName: " << this->PinnedArrayName << "\n";
}
