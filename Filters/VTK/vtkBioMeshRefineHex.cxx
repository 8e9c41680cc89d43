#include "vtkBioMeshRefineHex.h"

#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkLogger.h>
#include <vtkObjectFactory.h>
#include <vtkUnstructuredGrid.h>

#include "hex_refine.h"
#include "improve_mesh.h"
#include "vtkBioMeshConvert.h"

vtkStandardNewMacro(vtkBioMeshRefineHex);

int vtkBioMeshRefineHex::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  biomesh::HexRefineParams p;
  p.near = this->Spheres;
  p.levels = this->NumberOfLevels;
  p.scheme = static_cast<biomesh::HexRefineScheme>(this->Scheme);
  if (!biomesh::vtkconv::params_valid(this, p))
    return 0;
  vtkUnstructuredGrid* input = vtkUnstructuredGrid::GetData(inputVector[0], 0);
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector, 0);
  biomesh::VolumeMesh mesh;
  if (!this->ReadInput(inputVector, mesh, p.marked, p.materials, "Refine hex"))
    return 0;
  biomesh::HexRefineReport rep;
  biomesh::HexRefineResult res;
  try
  {
    res = biomesh::refine_hexes(
      mesh, p, &rep, biomesh::vtkconv::progress_of(this, 0.0, this->Smooth ? 0.5 : 0.95));
    if (this->Smooth)
    {
      biomesh::ImproveParams ip;
      ip.topological = false;
      biomesh::ImproveReport ir;
      res.mesh =
        biomesh::improve_mesh(res.mesh, ip, &ir, biomesh::vtkconv::progress_of(this, 0.5, 0.95));
      if (ir.inverted_after > 0)
        vtkWarningMacro(
          "Refine hex: " << ir.inverted_after << " hexes are inverted after smoothing");
    }
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Refine hex: " << e.what());
    return 0;
  }
  this->SchemeUsed = int(rep.used);
  vtkLog(INFO,
    "refine hex: " << rep.cells_in << " -> " << rep.cells_out << " hexes, " << rep.marked_nodes
                   << " marked nodes (" << rep.grown_nodes << " after convex growth), scheme "
                   << (rep.used == biomesh::HexRefineScheme::Convex ? "convex" : "node"));
  biomesh::vtkconv::volume_to_ugrid(res.mesh, output);
  biomesh::vtkconv::copy_cell_data_from_parents(input, res.parent, output);
  this->UpdateProgress(1.0);
  return 1;
}

void vtkBioMeshRefineHex::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Scheme: " << this->Scheme << "\n";
  os << indent << "Smooth: " << this->Smooth << "\n";
}
