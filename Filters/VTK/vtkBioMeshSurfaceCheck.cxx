#include "vtkBioMeshSurfaceCheck.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkIdTypeArray.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkLogger.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkTable.h>
#include <vtkUnsignedCharArray.h>

#include <map>

#include "surface_check.h"
#include "vtkBioMeshConvert.h"

vtkStandardNewMacro(vtkBioMeshSurfaceCheck);

vtkBioMeshSurfaceCheck::vtkBioMeshSurfaceCheck()
{
  this->SetNumberOfOutputPorts(3);
}

int vtkBioMeshSurfaceCheck::FillOutputPortInformation(int port, vtkInformation* info)
{
  if (port == 1)
  {
    info->Set(vtkDataObject::DATA_TYPE_NAME(), "vtkTable");
    return 1;
  }
  return this->Superclass::FillOutputPortInformation(port, info);
}

int vtkBioMeshSurfaceCheck::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPolyData* input = vtkPolyData::GetData(inputVector[0], 0);
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  vtkTable* table = vtkTable::GetData(outputVector, 1);
  vtkPolyData* edges = vtkPolyData::GetData(outputVector, 2);
  this->TetGenReady = false;
  biomesh::SurfaceCheckParams p;
  p.intersections = this->CheckIntersections;
  if (!biomesh::vtkconv::params_valid(this, p))
    return 0;
  biomesh::SurfaceMesh s;
  std::string error;
  if (!biomesh::vtkconv::polydata_to_surface(input, s, error))
  {
    vtkErrorMacro("Surface check: " << error);
    return 0;
  }
  biomesh::SurfaceCheckReport r;
  try
  {
    r = biomesh::check_surface(s, p, biomesh::vtkconv::progress_of(this, 0.0, 0.9));
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Surface check: " << e.what());
    return 0;
  }
  this->TetGenReady = r.tetgen_ready();
  biomesh::vtkconv::surface_to_polydata(s, output);
  const int64_t nf = s.face_count();
  auto flags = [&](const char* name)
  {
    vtkNew<vtkUnsignedCharArray> a;
    a->SetName(name);
    a->SetNumberOfValues(nf);
    a->FillValue(0);
    output->GetCellData()->AddArray(a);
    return a.Get();
  };
  vtkNew<vtkIntArray> inter;
  inter->SetName("Intersections");
  inter->SetNumberOfValues(nf);
  inter->FillValue(0);
  output->GetCellData()->AddArray(inter);
  for (const auto& pr : r.intersecting_pairs)
  {
    inter->SetValue(pr.first, inter->GetValue(pr.first) + 1);
    inter->SetValue(pr.second, inter->GetValue(pr.second) + 1);
  }
  auto* degenerate = flags("Degenerate");
  for (int64_t f : r.degenerate_faces)
    degenerate->SetValue(f, 1);
  auto* duplicate = flags("Duplicate");
  for (int64_t f : r.duplicate_faces)
    duplicate->SetValue(f, 1);
  // Faces touching the listed edges.
  std::map<std::pair<int64_t, int64_t>, int> edgeKind;
  for (const auto& e : r.open_edges)
    edgeKind[e] = 1;
  for (const auto& e : r.bad_nonmanifold_edges)
    edgeKind[e] = 2;
  for (const auto& e : r.diagonal_edges)
    edgeKind.emplace(e, 3);
  for (const auto& e : r.folded_edges)
    edgeKind.emplace(e, 4);
  auto* open = flags("OpenEdge");
  auto* bad = flags("BadNonManifold");
  auto* diag = flags("DiagonalContact");
  auto* folded = flags("Folded");
  for (int64_t f = 0; f < nf; ++f)
  {
    for (int i = 0; i < 3; ++i)
    {
      int64_t a = s.faces[size_t(3 * f + i)], b = s.faces[size_t(3 * f + (i + 1) % 3)];
      if (a > b)
        std::swap(a, b);
      auto it = edgeKind.find({ a, b });
      if (it == edgeKind.end())
        continue;
      (it->second == 1    ? open
        : it->second == 2 ? bad
        : it->second == 3 ? diag
                          : folded)
        ->SetValue(f, 1);
      if (it->second == 2)
        open->SetValue(f, 1);
    }
  }
  auto* problem = flags("Problem");
  for (int64_t f = 0; f < nf; ++f)
    problem->SetValue(f, inter->GetValue(f) > 0 || degenerate->GetValue(f) ||
                           duplicate->GetValue(f) || open->GetValue(f) || bad->GetValue(f) ||
                           folded->GetValue(f));
  output->GetCellData()->SetActiveScalars("Problem");

  // Summary table.
  vtkNew<vtkStringArray> check;
  check->SetName("Check");
  vtkNew<vtkIdTypeArray> count;
  count->SetName("Count");
  vtkNew<vtkUnsignedCharArray> blocks;
  blocks->SetName("BlocksTetGen");
  for (const biomesh::SurfaceCheckRow& row : biomesh::summary_rows(r))
  {
    check->InsertNextValue(row.check);
    count->InsertNextValue(row.count);
    blocks->InsertNextValue(row.blocks_tetgen ? 1 : 0);
  }
  table->Initialize();
  table->AddColumn(check);
  table->AddColumn(count);
  table->AddColumn(blocks);

  // Problem edges as lines.
  vtkNew<vtkCellArray> lines;
  vtkNew<vtkIntArray> kind;
  kind->SetName("EdgeProblem");
  for (const auto& kv : edgeKind)
  {
    const vtkIdType ids[2] = { kv.first.first, kv.first.second };
    lines->InsertNextCell(2, ids);
    kind->InsertNextValue(kv.second);
  }
  edges->Initialize();
  edges->SetPoints(output->GetPoints());
  edges->SetLines(lines);
  edges->GetCellData()->AddArray(kind);
  vtkLog(
    INFO, "surface check: " << r.intersecting_pairs.size() << " intersecting pairs, "
                            << r.open_edges.size() << " open edges, " << r.degenerate_faces.size()
                            << " degenerate, " << r.duplicate_faces.size() << " duplicate, "
                            << r.folded_edges.size() << " folded edges; smallest material wedge "
                            << r.smallest_material_wedge
                            << " degrees; TetGen-ready: " << (this->TetGenReady ? "yes" : "no"));
  this->UpdateProgress(1.0);
  return 1;
}

void vtkBioMeshSurfaceCheck::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "CheckIntersections: " << this->CheckIntersections << "\n";
  os << indent << "TetGenReady: " << this->TetGenReady << "\n";
}
