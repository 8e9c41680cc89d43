#include "vtkBioMeshTetrahedralize.h"

#include <vtkCellData.h>
#include <vtkDataSet.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkLogger.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointSet.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkUnstructuredGrid.h>

#include "tetrahedralize.h"
#include "vtkBioMeshConvert.h"

vtkStandardNewMacro(vtkBioMeshTetrahedralize);

vtkBioMeshTetrahedralize::vtkBioMeshTetrahedralize()
{
  this->SetNumberOfInputPorts(2);
}

void vtkBioMeshTetrahedralize::SetMaterialMaxVolume(int label, double volume)
{
  auto it = this->MaterialMaxVolumes.find(label);
  if (it == this->MaterialMaxVolumes.end() || it->second != volume)
  {
    this->MaterialMaxVolumes[label] = volume;
    this->Modified();
  }
}

void vtkBioMeshTetrahedralize::RemoveAllMaterialMaxVolumes()
{
  if (!this->MaterialMaxVolumes.empty())
  {
    this->MaterialMaxVolumes.clear();
    this->Modified();
  }
}

void vtkBioMeshTetrahedralize::AddExtraPoint(double x, double y, double z)
{
  this->ExtraPoints.insert(this->ExtraPoints.end(), { x, y, z });
  this->Modified();
}

void vtkBioMeshTetrahedralize::AddElectrode(
  double x, double y, double z, double radius, double size)
{
  this->Electrodes.insert(this->Electrodes.end(), { x, y, z, radius, size });
  this->Modified();
}

void vtkBioMeshTetrahedralize::SetMaterialSize(int label, double size)
{
  this->MaterialSizes[label] = size;
  this->Modified();
}

void vtkBioMeshTetrahedralize::RemoveAllMaterialSizes()
{
  if (!this->MaterialSizes.empty())
  {
    this->MaterialSizes.clear();
    this->Modified();
  }
}

void vtkBioMeshTetrahedralize::RemoveAllElectrodes()
{
  if (!this->Electrodes.empty())
  {
    this->Electrodes.clear();
    this->Modified();
  }
}

void vtkBioMeshTetrahedralize::RemoveAllExtraPoints()
{
  if (!this->ExtraPoints.empty())
  {
    this->ExtraPoints.clear();
    this->Modified();
  }
}

int vtkBioMeshTetrahedralize::FillInputPortInformation(int port, vtkInformation* info)
{
  if (port == 0)
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  }
  else
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPointSet");
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  }
  return 1;
}

int vtkBioMeshTetrahedralize::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  // MemoryLimitMB is converted to bytes below: checked first, in the unit the user gave.
  if (!biomesh::vtkconv::value_valid(
        this, "Tetrahedralize", biomesh::TetrahedralizeParams::MemoryLimitMB, this->MemoryLimitMB))
    return 0;
  biomesh::TetrahedralizeParams p;
  p.radius_edge_ratio = this->RadiusEdgeRatio;
  p.min_dihedral = this->MinDihedralAngle;
  p.max_volume = this->MaxVolume;
  p.interior_edge_factor = this->InteriorEdgeFactor;
  p.interior_lattice = this->InteriorLattice;
  p.lattice_spacing = this->LatticeSpacing;
  p.lattice_clearance = this->LatticeClearance;
  for (const auto& kv : this->MaterialMaxVolumes)
    p.max_volume_per_material[kv.first] = kv.second;
  p.keep_boundary = this->KeepBoundary;
  p.background = this->BackgroundLabel;
  p.extra_points = this->ExtraPoints;
  for (size_t e = 0; e + 4 < this->Electrodes.size(); e += 5)
    p.electrodes.push_back({ this->Electrodes[e], this->Electrodes[e + 1], this->Electrodes[e + 2],
      this->Electrodes[e + 3], this->Electrodes[e + 4] });
  p.gradation = this->Gradation;
  for (const auto& kv : this->MaterialSizes)
    p.size_per_material[kv.first] = kv.second;
  if (inputVector[1]->GetNumberOfInformationObjects() > 0)
  {
    if (vtkPointSet* extra = vtkPointSet::GetData(inputVector[1], 0))
    {
      for (vtkIdType i = 0; i < extra->GetNumberOfPoints(); ++i)
      {
        double x[3];
        extra->GetPoint(i, x);
        p.extra_points.insert(p.extra_points.end(), x, x + 3);
      }
    }
  }
  p.isolate = this->RunInChildProcess;
  p.time_limit = this->TimeLimit;
  p.memory_limit = int64_t(this->MemoryLimitMB * 1024.0 * 1024.0);
  if (!biomesh::vtkconv::params_valid(this, p))
    return 0;
  vtkPolyData* input = vtkPolyData::GetData(inputVector[0], 0);
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector, 0);
  biomesh::SurfaceMesh surface;
  std::string error;
  if (!biomesh::vtkconv::polydata_to_surface(input, surface, error))
  {
    vtkErrorMacro("Tetrahedralize: " << error);
    return 0;
  }

  biomesh::VolumeMesh mesh;
  biomesh::TetrahedralizeReport report;
  try
  {
    mesh =
      biomesh::tetrahedralize(surface, p, &report, biomesh::vtkconv::progress_of(this, 0.0, 0.95));
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Tetrahedralize: " << e.what());
    return 0;
  }
  vtkLog(INFO, "tetrahedralize: " << surface.face_count() << " triangles, " << report.regions.size()
                                  << " regions, " << report.holes << " holes -> "
                                  << mesh.cell_count() << " tets (" << report.lattice_points
                                  << " interior lattice points; TetGen -" << report.switches << ", "
                                  << report.seconds_mesh << " s)");
  biomesh::vtkconv::volume_to_ugrid(mesh, output);

  // The regions TetGen was given, for users who want to see where the seeds went.
  vtkNew<vtkIntArray> regionLabels;
  regionLabels->SetName("RegionLabels");
  vtkNew<vtkDoubleArray> regionSeeds;
  regionSeeds->SetName("RegionSeeds");
  regionSeeds->SetNumberOfComponents(3);
  for (const auto& r : report.regions)
  {
    regionLabels->InsertNextValue(r.label);
    regionSeeds->InsertNextTuple(r.seed);
  }
  output->GetFieldData()->AddArray(regionLabels);
  output->GetFieldData()->AddArray(regionSeeds);
  // The interior lattice: points given to TetGen and their cube edge (0 0: none).
  vtkNew<vtkDoubleArray> lattice;
  lattice->SetName("InteriorLattice");
  lattice->SetNumberOfComponents(2);
  lattice->SetComponentName(0, "Points");
  lattice->SetComponentName(1, "Spacing");
  const double lv[2] = { double(report.lattice_points), report.lattice_spacing };
  lattice->InsertNextTuple(lv);
  output->GetFieldData()->AddArray(lattice);
  if (!p.electrodes.empty())
  {
    // Tets with a node in an electrode sphere, their longest edge / size, bisection rounds
    // after TetGen, tets of a uniform mesh of the smallest electrode size.
    vtkNew<vtkDoubleArray> es;
    es->SetName("ElectrodeSizing");
    es->SetNumberOfComponents(4);
    es->SetComponentName(0, "Tets");
    es->SetComponentName(1, "MaxEdgeOverSize");
    es->SetComponentName(2, "BisectionRounds");
    es->SetComponentName(3, "UniformEquivalentTets");
    const double v[4] = { double(report.electrode_tets), report.electrode_max_edge_ratio,
      double(report.electrode_bisection_rounds), report.uniform_equivalent_tets };
    es->InsertNextTuple(v);
    output->GetFieldData()->AddArray(es);
  }
  this->UpdateProgress(1.0);
  return 1;
}

void vtkBioMeshTetrahedralize::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "RadiusEdgeRatio: " << this->RadiusEdgeRatio << "\n";
  os << indent << "MinDihedralAngle: " << this->MinDihedralAngle << "\n";
  os << indent << "MaxVolume: " << this->MaxVolume << "\n";
  os << indent << "InteriorEdgeFactor: " << this->InteriorEdgeFactor << "\n";
  os << indent << "InteriorLattice: " << this->InteriorLattice << "\n";
  os << indent << "LatticeSpacing: " << this->LatticeSpacing << "\n";
  os << indent << "LatticeClearance: " << this->LatticeClearance << "\n";
  os << indent << "KeepBoundary: " << this->KeepBoundary << "\n";
  os << indent << "BackgroundLabel: " << this->BackgroundLabel << "\n";
  os << indent << "ExtraPoints: " << this->ExtraPoints.size() / 3 << "\n";
  os << indent << "Electrodes: " << this->Electrodes.size() / 5 << "\n";
  os << indent << "Gradation: " << this->Gradation << "\n";
  os << indent << "RunInChildProcess: " << this->RunInChildProcess << "\n";
  os << indent << "TimeLimit: " << this->TimeLimit << "\n";
  os << indent << "MemoryLimitMB: " << this->MemoryLimitMB << "\n";
}
