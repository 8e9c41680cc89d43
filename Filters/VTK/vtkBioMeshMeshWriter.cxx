#include "vtkBioMeshMeshWriter.h"

#include <vtkCellData.h>
#include <vtkInformation.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <cctype>
#include <set>

#include "mesh_export.h"
#include "vtkBioMeshConvert.h"

vtkStandardNewMacro(vtkBioMeshMeshWriter);
vtkStandardNewMacro(vtkBioMeshGmshWriter);
vtkStandardNewMacro(vtkBioMeshAbaqusWriter);
vtkStandardNewMacro(vtkBioMeshMeditWriter);
vtkStandardNewMacro(vtkBioMeshTetGenWriter);
vtkStandardNewMacro(vtkBioMeshMaterialSurfacesWriter);
vtkStandardNewMacro(vtkBioMeshExodusWriter);

vtkBioMeshMeshWriter::vtkBioMeshMeshWriter() = default;

vtkBioMeshMeshWriter::~vtkBioMeshMeshWriter()
{
  this->SetFileName(nullptr);
}

void vtkBioMeshMeshWriter::AddSplitInterface(int a, int b)
{
  this->SplitInterfaces.push_back(a);
  this->SplitInterfaces.push_back(b);
  this->Modified();
}

void vtkBioMeshMeshWriter::RemoveAllSplitInterfaces()
{
  if (!this->SplitInterfaces.empty())
  {
    this->SplitInterfaces.clear();
    this->Modified();
  }
}

int vtkBioMeshMeshWriter::FormatForFileName(const std::string& name)
{
  std::string lower(name);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  auto ends = [&](const char* e) {
    const std::string s(e);
    return lower.size() >= s.size() && lower.compare(lower.size() - s.size(), s.size(), s) == 0;
  };
  if (ends(".msh"))
    return GMSH;
  if (ends(".inp"))
    return ABAQUS;
  if (ends(".mesh"))
    return MEDIT;
  if (ends(".node") || ends(".ele"))
    return TETGEN;
  if (ends(".stl") || ends(".off"))
    return SURFACES;
  if (ends(".exo") || ends(".e") || ends(".ex2") || ends(".g"))
    return EXODUS;
  return AUTO;
}

int vtkBioMeshMeshWriter::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkUnstructuredGrid");
  return 1;
}

void vtkBioMeshMeshWriter::WriteData()
{
  vtkUnstructuredGrid* input = vtkUnstructuredGrid::SafeDownCast(this->GetInput());
  if (!this->FileName || !*this->FileName)
  {
    vtkErrorMacro("Mesh writer: no file name given");
    this->SetErrorCode(1);
    return;
  }
  const std::string path = this->FileName;
  const int format = this->Format == AUTO ? FormatForFileName(path) : this->Format;
  if (format == AUTO)
  {
    vtkErrorMacro("Mesh writer: unknown format for '" << path
                                                      << "' (use .msh, .inp, .mesh, .node, .exo, .stl or .off)");
    this->SetErrorCode(1);
    return;
  }
  biomesh::VolumeMesh mesh;
  std::string error;
  if (!biomesh::vtkconv::dataset_to_volume(input, mesh, true, error))
  {
    vtkErrorMacro("Mesh writer: " << error);
    this->SetErrorCode(1);
    return;
  }
  try
  {
    if (!this->SplitInterfaces.empty())
    {
      std::vector<std::pair<int32_t, int32_t>> pairs;
      for (size_t i = 0; i + 1 < this->SplitInterfaces.size(); i += 2)
        pairs.emplace_back(this->SplitInterfaces[i], this->SplitInterfaces[i + 1]);
      biomesh::split_interface_nodes(mesh, pairs);
    }
    biomesh::ExportOptions o;
    o.msh_version = this->MshVersion;
    switch (format)
    {
      case GMSH:
        biomesh::write_gmsh(mesh, path, o);
        break;
      case ABAQUS:
        biomesh::write_abaqus(mesh, path, o);
        break;
      case MEDIT:
        biomesh::write_medit(mesh, path, o);
        break;
      case TETGEN:
        biomesh::write_tetgen(mesh, path, o);
        break;
      case SURFACES:
      {
        const size_t dot = path.find_last_of('.');
        const std::string base = path.substr(0, dot), ext = path.substr(dot);
        std::set<int32_t> labels(mesh.material.begin(), mesh.material.end());
        for (int32_t l : labels)
          biomesh::write_surface(biomesh::material_surface(mesh, l),
            base + "_" + biomesh::material_name(l, o) + ext);
        break;
      }
      case EXODUS:
        biomesh::write_exodus(mesh, path, o);
        break;
    }
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Mesh writer: " << e.what());
    this->SetErrorCode(1);
  }
}

void vtkBioMeshMeshWriter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "Format: " << this->Format << "\n";
  os << indent << "MshVersion: " << this->MshVersion << "\n";
}
