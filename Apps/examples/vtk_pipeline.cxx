// A plain VTK program using the BioMesh3D filters: no ParaView library is linked, only the
// BioMesh3DFilters library and VTK's own modules.
//
//   biomesh3d_vtk_example [OUT.vtu] [N]
//
// Makes an N^3 torso phantom (default 48), extracts its stair-step surface, meshes it with
// TetGen, computes quality and writes the tets (inline binary .vtu), then reads the file
// back and checks that the cell count and materials survived.
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkSMPTools.h>
#include <vtkTable.h>
#include <vtkUnstructuredGrid.h>
#include <vtkVariant.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "vtkBioMeshPhantomSource.h"
#include "vtkBioMeshQuality.h"
#include "vtkBioMeshStairStepSurface.h"
#include "vtkBioMeshTetrahedralize.h"

int main(int argc, char* argv[])
{
  const std::string out = argc > 1 ? argv[1] : "torso_example.vtu";
  const int n = argc > 2 ? std::atoi(argv[2]) : 48;
  vtkSMPTools::SetBackend("STDThread");

  vtkNew<vtkBioMeshPhantomSource> phantom;
  phantom->SetPhantomTypeToTorso();
  phantom->SetDimensions(n, n, n);

  vtkNew<vtkBioMeshStairStepSurface> surface;
  surface->SetInputConnection(phantom->GetOutputPort());

  vtkNew<vtkBioMeshTetrahedralize> tets;
  tets->SetInputConnection(surface->GetOutputPort());
  tets->SetRadiusEdgeRatio(1.414);

  vtkNew<vtkBioMeshQuality> quality;
  quality->SetInputConnection(tets->GetOutputPort());

  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  writer->SetInputConnection(quality->GetOutputPort(0));
  writer->SetFileName(out.c_str());
  writer->SetDataModeToBinary(); // appended mode does not read back in this VTK
  if (!writer->Write())
  {
    std::fprintf(stderr, "pipeline failed\n");
    return 1;
  }
  vtkUnstructuredGrid* mesh = tets->GetOutput();
  vtkTable* table = vtkTable::SafeDownCast(quality->GetOutputDataObject(1));
  std::printf("%lld tets, %lld points\n", (long long)mesh->GetNumberOfCells(),
    (long long)mesh->GetNumberOfPoints());
  for (vtkIdType r = 0; r < table->GetNumberOfRows(); ++r)
  {
    if (table->GetValueByName(r, "Material").ToString() != "all")
      continue;
    std::printf("%-18s min %-10.4g avg %-10.4g max %-10.4g\n",
      table->GetValueByName(r, "Metric").ToString().c_str(),
      table->GetValueByName(r, "Minimum").ToDouble(),
      table->GetValueByName(r, "Average").ToDouble(),
      table->GetValueByName(r, "Maximum").ToDouble());
  }

  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName(out.c_str());
  reader->Update();
  vtkUnstructuredGrid* back = reader->GetOutput();
  vtkDataArray* mat = back->GetCellData()->GetArray("Material");
  if (back->GetNumberOfCells() != mesh->GetNumberOfCells() || !mat)
  {
    std::fprintf(stderr, "read-back of %s failed\n", out.c_str());
    return 1;
  }
  std::printf("wrote and read back %s\n", out.c_str());
  return 0;
}
