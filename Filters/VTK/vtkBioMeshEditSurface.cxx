#include "vtkBioMeshEditSurface.h"

#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkLogger.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

#include "surface_edit.h"
#include "vtkBioMeshConvert.h"

vtkStandardNewMacro(vtkBioMeshEditSurface);

void vtkBioMeshEditSurface::AddDeleteCell(vtkIdType id)
{
  biomesh::vtkconv::add_to_list(this, this->DeleteCells, id);
}

void vtkBioMeshEditSurface::RemoveAllDeleteCells()
{
  biomesh::vtkconv::clear_list(this, this->DeleteCells);
}

void vtkBioMeshEditSurface::AddTriangle(vtkIdType a, vtkIdType b, vtkIdType c, int low, int high)
{
  this->Triangles.insert(this->Triangles.end(), { a, b, c });
  this->TriangleMaterials.insert(this->TriangleMaterials.end(), { low, high });
  this->Modified();
}

void vtkBioMeshEditSurface::RemoveAllTriangles()
{
  if (!this->Triangles.empty())
  {
    this->Triangles.clear();
    this->TriangleMaterials.clear();
    this->Modified();
  }
}

int vtkBioMeshEditSurface::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPolyData* input = vtkPolyData::GetData(inputVector[0], 0);
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  biomesh::SurfaceMesh s;
  const char* const who = "Edit surface";
  if (!biomesh::vtkconv::surface_input(
        this, who,
        [&] { biomesh::check_range(who, biomesh::kMergeTolerance, this->MergeTolerance); }, input,
        s))
    return 0;
  biomesh::EditReport r;
  try
  {
    if (!this->DeleteCells.empty())
      s = biomesh::delete_faces(
        s, std::vector<int64_t>(this->DeleteCells.begin(), this->DeleteCells.end()), &r);
    this->UpdateProgress(0.15);
    if (!this->Triangles.empty())
      s = biomesh::add_triangles(s,
        std::vector<int64_t>(this->Triangles.begin(), this->Triangles.end()),
        std::vector<int32_t>(this->TriangleMaterials.begin(), this->TriangleMaterials.end()), &r);
    this->UpdateProgress(0.3);
    if (this->MergePoints)
      s = biomesh::merge_duplicate_points(s, this->MergeTolerance, &r);
    this->UpdateProgress(0.5);
    if (this->RemoveDegenerate)
      s = biomesh::remove_degenerate_faces(s, 1e-12, &r);
    this->UpdateProgress(0.6);
    if (this->Orient)
      s = biomesh::orient_consistently(s, &r);
    this->UpdateProgress(0.9);
    if (this->RemoveUnusedPoints)
      s = biomesh::remove_unused_points(s, &r);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Edit surface: " << e.what());
    return 0;
  }
  vtkLog(INFO, "edit surface: " << r.faces_removed << " faces removed, " << r.faces_added
                                << " added, " << r.points_merged << " points merged, "
                                << r.faces_flipped << " faces flipped");
  biomesh::vtkconv::surface_to_polydata(s, output);
  biomesh::vtkconv::pass_voxel_spacing(input, output);
  this->UpdateProgress(1.0);
  return 1;
}

void vtkBioMeshEditSurface::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "DeleteCells: " << this->DeleteCells.size() << "\n";
  os << indent << "Triangles: " << this->Triangles.size() / 3 << "\n";
  os << indent << "MergePoints: " << this->MergePoints << " (tolerance " << this->MergeTolerance
     << ")\n";
  os << indent << "RemoveDegenerate: " << this->RemoveDegenerate << "\n";
  os << indent << "Orient: " << this->Orient << "\n";
  os << indent << "RemoveUnusedPoints: " << this->RemoveUnusedPoints << "\n";
}
