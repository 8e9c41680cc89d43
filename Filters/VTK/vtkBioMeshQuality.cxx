#include "vtkBioMeshQuality.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkIdList.h>
#include <vtkIdTypeArray.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPoints.h>
#include <vtkStringArray.h>
#include <vtkTable.h>
#include <vtkUnstructuredGrid.h>

#include <cmath>
#include <limits>
#include <map>

#include "parallel.h"
#include "quality.h"
#include "vtkBioMeshConvert.h"

vtkStandardNewMacro(vtkBioMeshQuality);

vtkBioMeshQuality::vtkBioMeshQuality()
{
  this->SetNumberOfOutputPorts(3);
}

int vtkBioMeshQuality::FillOutputPortInformation(int port, vtkInformation* info)
{
  if (port == 0)
  {
    return this->Superclass::FillOutputPortInformation(port, info);
  }
  info->Set(vtkDataObject::DATA_TYPE_NAME(), "vtkTable");
  return 1;
}

int vtkBioMeshQuality::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  if (!biomesh::vtkconv::value_valid(this, "Quality", biomesh::kHistogramBins, this->HistogramBins))
    return 0;
  vtkUnstructuredGrid* input = vtkUnstructuredGrid::GetData(inputVector[0], 0);
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector, 0);
  vtkTable* table = vtkTable::GetData(outputVector, 1);
  vtkTable* hist = vtkTable::GetData(outputVector, 2);
  if (!input || input->GetNumberOfCells() == 0)
  {
    vtkErrorMacro("Quality: the input mesh has no cells");
    return 0;
  }
  output->ShallowCopy(input);
  const vtkIdType nc = input->GetNumberOfCells();
  vtkDataArray* matArray = input->GetCellData()->GetArray("Material");

  // Gather supported cells (tets, hexes) in cell order.
  std::vector<vtkIdType> cells;
  cells.reserve(size_t(nc));
  vtkIdType unsupported = 0;
  for (vtkIdType c = 0; c < nc; ++c)
  {
    const int t = input->GetCellType(c);
    if (t == VTK_TETRA || t == VTK_HEXAHEDRON)
      cells.push_back(c);
    else
      ++unsupported;
  }
  if (cells.empty())
  {
    vtkErrorMacro("Quality: the mesh has no tetrahedra or hexahedra (cell 0 has type "
                  << input->GetCellType(0) << ")");
    return 0;
  }
  if (unsupported)
  {
    vtkWarningMacro("Quality: " << unsupported
                                << " cells are neither tetrahedra nor hexahedra; their metrics "
                                   "are NaN and they are left out of the tables");
  }
  this->UpdateProgress(0.05);

  std::vector<biomesh::CellMetrics> metrics(cells.size());
  vtkPoints* pts = input->GetPoints();
  // Double points and 64-bit cell storage (what the BioMesh filters and the XML reader give)
  // are read in place; anything else through the generic accessors (thread-safe with a
  // per-chunk id list). The values are the same either way.
  vtkDoubleArray* dpts = vtkDoubleArray::FastDownCast(pts->GetData());
  vtkCellArray* ca = input->GetCells();
  const bool direct = dpts && dpts->GetNumberOfComponents() == 3 && ca && ca->IsStorage64Bit();
  const double* P = direct ? dpts->GetPointer(0) : nullptr;
  const vtkTypeInt64* off = direct ? ca->GetOffsetsArray64()->GetPointer(0) : nullptr;
  const vtkTypeInt64* con = direct ? ca->GetConnectivityArray64()->GetPointer(0) : nullptr;
  try
  {
    biomesh::parallel_for(int64_t(cells.size()), 8192,
      [&](int64_t b, int64_t e)
      {
        vtkNew<vtkIdList> ids;
        double p[8][3];
        for (int64_t k = b; k < e; ++k)
        {
          vtkIdType n = 0;
          if (direct)
          {
            const vtkIdType c = cells[size_t(k)];
            n = vtkIdType(off[c + 1] - off[c]);
            for (vtkIdType i = 0; i < n && i < 8; ++i)
            {
              const double* x = P + 3 * con[off[c] + i];
              p[i][0] = x[0];
              p[i][1] = x[1];
              p[i][2] = x[2];
            }
          }
          else
          {
            input->GetCellPoints(cells[size_t(k)], ids);
            n = ids->GetNumberOfIds();
            for (vtkIdType i = 0; i < n && i < 8; ++i)
              pts->GetPoint(ids->GetId(i), p[i]);
          }
          metrics[size_t(k)] = n == 4 ? biomesh::tet_metrics(p) : biomesh::hex_metrics(p);
        }
      });
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Quality: " << e.what());
    return 0;
  }
  this->UpdateProgress(0.85);

  const auto& names = biomesh::metric_names();
  for (int i = 0; i < int(names.size()); ++i)
  {
    vtkNew<vtkDoubleArray> a;
    a->SetName(names[size_t(i)].c_str());
    a->SetNumberOfTuples(nc);
    a->FillValue(std::numeric_limits<double>::quiet_NaN());
    for (size_t k = 0; k < cells.size(); ++k)
      a->SetValue(cells[k], biomesh::metric_value(metrics[k], i));
    output->GetCellData()->AddArray(a);
  }

  std::vector<int32_t> material;
  if (matArray)
  {
    material.resize(cells.size());
    for (size_t k = 0; k < cells.size(); ++k)
      material[k] = int32_t(std::lround(matArray->GetComponent(cells[k], 0)));
  }
  const auto summary = biomesh::summarize_quality(metrics, material);
  biomesh::vtkconv::quality_table(summary, table);

  // Scaled-Jacobian histogram, overall and per material.
  std::vector<double> sj(metrics.size());
  double lowest = 1;
  for (size_t k = 0; k < metrics.size(); ++k)
  {
    sj[k] = metrics[k].scaled_jacobian;
    lowest = std::min(lowest, sj[k]);
  }
  const double lo = lowest < 0 ? -1.0 : 0.0, hi = 1.0;
  const int bins = this->HistogramBins;
  vtkNew<vtkDoubleArray> bStart, bEnd, bCenter;
  bStart->SetName("bin_extents_start");
  bEnd->SetName("bin_extents_end");
  bCenter->SetName("bin_extents");
  for (int b = 0; b < bins; ++b)
  {
    const double s = lo + (hi - lo) * b / bins, e = lo + (hi - lo) * (b + 1) / bins;
    bStart->InsertNextValue(s);
    bEnd->InsertNextValue(e);
    bCenter->InsertNextValue(0.5 * (s + e));
  }
  hist->Initialize();
  hist->AddColumn(bStart);
  hist->AddColumn(bEnd);
  hist->AddColumn(bCenter);
  auto addCounts = [&](const char* name, const std::vector<double>& values)
  {
    const auto h = biomesh::histogram(values, bins, lo, hi);
    vtkNew<vtkIdTypeArray> col;
    col->SetName(name);
    for (int64_t v : h)
      col->InsertNextValue(v);
    hist->AddColumn(col);
  };
  addCounts("All", sj);
  if (!material.empty())
  {
    std::map<int32_t, std::vector<double>> per;
    for (size_t k = 0; k < sj.size(); ++k)
      per[material[k]].push_back(sj[k]);
    for (const auto& kv : per)
      addCounts(("Material " + std::to_string(kv.first)).c_str(), kv.second);
  }
  this->UpdateProgress(1.0);
  return 1;
}

void vtkBioMeshQuality::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "HistogramBins: " << this->HistogramBins << "\n";
}
