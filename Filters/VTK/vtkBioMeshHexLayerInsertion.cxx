#include "vtkBioMeshHexLayerInsertion.h"

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDataSet.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkLogger.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>

#include "hex_layer_insertion.h"
#include "vtkBioMeshConvert.h"

vtkStandardNewMacro(vtkBioMeshHexLayerInsertion);

vtkBioMeshHexLayerInsertion::vtkBioMeshHexLayerInsertion()
{
  this->SetNumberOfInputPorts(2);
}

void vtkBioMeshHexLayerInsertion::SetSurfaceData(vtkPolyData* surface)
{
  this->SetInputData(1, surface);
}

int vtkBioMeshHexLayerInsertion::FillInputPortInformation(int port, vtkInformation* info)
{
  if (port == 0)
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
  else
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1); // checked in RequestData, with a message
  }
  return 1;
}

int vtkBioMeshHexLayerInsertion::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  biomesh::LayerInsertionParams p;
  p.intersected = static_cast<biomesh::HexSide>(this->IntersectedSide);
  p.side1_label = this->Side1Label;
  p.side2_label = this->Side2Label;
  p.keep = static_cast<biomesh::KeepSides>(this->Keep);
  p.materials = static_cast<biomesh::LayerMaterials>(this->Materials);
  p.offset = this->Offset;
  p.improve = this->Improve;
  p.iterations = this->NumberOfIterations;
  p.rings = this->Rings;
  p.check_intersections = this->CheckIntersections;
  if (!biomesh::vtkconv::params_valid(this, p))
    return 0;
  vtkDataSet* input = vtkDataSet::GetData(inputVector[0], 0);
  vtkPolyData* surface = vtkPolyData::GetData(inputVector[1], 0);
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector, 0);
  if (!surface)
  {
    vtkErrorMacro("Hex layer insertion: no surface on input 1 (connect a triangle surface)");
    return 0;
  }
  biomesh::VolumeMesh hexes;
  biomesh::SurfaceMesh tris;
  std::string error;
  if (!biomesh::vtkconv::dataset_to_volume(input, hexes, false, error))
  {
    vtkErrorMacro("Hex layer insertion: " << error);
    return 0;
  }
  if (hexes.verts_per_cell != 8)
  {
    vtkErrorMacro("Hex layer insertion: input 0 must be a mesh of hexahedra, it has tetrahedra");
    return 0;
  }
  // The nodes an earlier insertion put on its surface stay there.
  if (vtkDataArray* earlier = input->GetPointData()->GetArray("OnSurface"))
  {
    if (earlier->GetNumberOfTuples() != input->GetNumberOfPoints())
    {
      vtkErrorMacro("Hex layer insertion: the input's OnSurface array has "
                    << earlier->GetNumberOfTuples() << " values for " << input->GetNumberOfPoints()
                    << " points");
      return 0;
    }
    for (vtkIdType i = 0; i < earlier->GetNumberOfTuples(); ++i)
      if (earlier->GetComponent(i, 0) != 0)
        p.earlier_surface_nodes.push_back(int64_t(i));
  }
  if (!biomesh::vtkconv::polydata_to_triangles(surface, tris, error))
  {
    vtkErrorMacro("Hex layer insertion: " << error);
    return 0;
  }
  biomesh::LayerInsertionReport rep;
  biomesh::LayerInsertionResult r;
  this->NeckNodes = 0;
  this->MaxNeckOffset = this->NeckRadius = 0;
  try
  {
    r = biomesh::insert_hex_layers(
      hexes, tris, p, &rep, biomesh::vtkconv::progress_of(this, 0.0, 0.95));
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Hex layer insertion: " << e.what());
    return 0;
  }
  this->NeckNodes = vtkIdType(rep.neck_nodes);
  this->MaxNeckOffset = rep.max_neck_offset;
  this->NeckRadius = rep.neck_radius;
  biomesh::vtkconv::volume_to_ugrid(r.mesh, output);
  vtkNew<vtkUnsignedCharArray> side;
  side->SetName("Side");
  side->SetNumberOfValues(vtkIdType(r.side.size()));
  for (size_t i = 0; i < r.side.size(); ++i)
    side->SetValue(vtkIdType(i), r.side[i]);
  output->GetCellData()->AddArray(side);
  vtkNew<vtkUnsignedCharArray> on;
  on->SetName("OnSurface");
  on->SetNumberOfValues(vtkIdType(r.on_surface.size()));
  for (size_t i = 0; i < r.on_surface.size(); ++i)
    on->SetValue(vtkIdType(i), r.on_surface[i]);
  output->GetPointData()->AddArray(on);
  vtkLog(INFO, "hex layer insertion: "
                 << rep.intersected << " hexes cut, " << rep.manifold_fixes
                 << " moved for a manifold interface, " << rep.interface_quads
                 << " interface quads -> " << 2 * rep.interface_quads << " new hexes; "
                 << rep.inverted_before_improvement << " inverted before improvement, "
                 << rep.improve.sweeps << " sweeps (" << rep.improve.free_nodes << " free, "
                 << rep.improve.sliding_nodes << " sliding nodes), mean ratio min "
                 << rep.improve.min_quality_after << ", scaled Jacobian min "
                 << rep.min_scaled_jacobian << " after " << rep.worst_cell_moves
                 << " worst-cell moves; " << rep.pinch_edges << " non-manifold edges, "
                 << rep.pinch_vertices << " vertices: " << rep.neck_nodes
                 << " surface nodes on necks of radius " << rep.neck_radius << " (at most "
                 << rep.max_neck_offset << " off the surface); seconds: check " << rep.seconds_check
                 << ", mark " << rep.seconds_mark << ", sides " << rep.seconds_sides
                 << ", manifold " << rep.seconds_manifold << ", layers " << rep.seconds_layers
                 << ", improve " << rep.seconds_improve << ", worst cells "
                 << rep.seconds_worst_cells);
  if (rep.inverted_after > 0)
    vtkWarningMacro(
      "Hex layer insertion: "
      << rep.inverted_after
      << " hexes are inverted (improvement is off; turn it on or apply BioMesh Improve Mesh)");
  this->UpdateProgress(1.0);
  return 1;
}

void vtkBioMeshHexLayerInsertion::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "IntersectedSide: " << this->IntersectedSide << "\n";
  os << indent << "Side1Label: " << this->Side1Label << "\n";
  os << indent << "Side2Label: " << this->Side2Label << "\n";
  os << indent << "Keep: " << this->Keep << "\n";
  os << indent << "Materials: " << this->Materials << "\n";
  os << indent << "Offset: " << this->Offset << "\n";
  os << indent << "Improve: " << this->Improve << "\n";
  os << indent << "NumberOfIterations: " << this->NumberOfIterations << "\n";
  os << indent << "Rings: " << this->Rings << "\n";
  os << indent << "CheckIntersections: " << this->CheckIntersections << "\n";
}
