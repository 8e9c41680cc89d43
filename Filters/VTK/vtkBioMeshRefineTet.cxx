#include "vtkBioMeshRefineTet.h"

#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkLogger.h>
#include <vtkObjectFactory.h>
#include <vtkUnstructuredGrid.h>

#include "tet_refine.h"
#include "vtkBioMeshConvert.h"

vtkStandardNewMacro(vtkBioMeshRefineTet);

int vtkBioMeshRefineTet::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  biomesh::TetRefineParams p;
  p.near = this->Spheres;
  p.levels = this->NumberOfLevels;
  if (!biomesh::vtkconv::params_valid(this, p))
    return 0;
  vtkUnstructuredGrid* input = vtkUnstructuredGrid::GetData(inputVector[0], 0);
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector, 0);
  biomesh::VolumeMesh mesh;
  if (!this->ReadInput(inputVector, mesh, p.marked, p.materials, "Refine tet"))
    return 0;
  biomesh::TetRefineReport rep;
  biomesh::VolumeMesh out;
  std::vector<int64_t> parent;
  try
  {
    out =
      biomesh::refine_tets(mesh, p, &rep, biomesh::vtkconv::progress_of(this, 0.0, 0.95), &parent);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Refine tet: " << e.what());
    return 0;
  }
  vtkLog(INFO, "refine tet: " << rep.cells_in << " -> " << rep.cells_out << " tets, " << rep.marked
                              << " marked, " << rep.bisections << " edge bisections");
  biomesh::vtkconv::volume_to_ugrid(out, output);
  biomesh::vtkconv::copy_cell_data_from_parents(input, parent, output);
  this->UpdateProgress(1.0);
  return 1;
}
