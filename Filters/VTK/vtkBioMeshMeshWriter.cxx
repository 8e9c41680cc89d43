#include "vtkBioMeshMeshWriter.h"

#include <vtkCellData.h>
#include <vtkInformation.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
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
  std::transform(lower.begin(), lower.end(), lower.begin(),
    [](unsigned char c) { return char(std::tolower(c)); });
  auto ends = [&](const char* e)
  {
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
  if (ends(".stl") || ends(".off") || ends(".vtp"))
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
  // The formats are the writer's own (Core has one function per format).
  constexpr biomesh::ParamRange formats = biomesh::ranges::closed("Format", AUTO, EXODUS);
  biomesh::ExportOptions o;
  o.msh_version = this->MshVersion;
  if (!biomesh::vtkconv::value_valid(this, "Mesh writer", formats, this->Format) ||
      !biomesh::vtkconv::params_valid(this, o))
  {
    this->SetErrorCode(1);
    return;
  }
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
    vtkErrorMacro("Mesh writer: unknown format for '"
                  << path << "' (use .msh, .inp, .mesh, .node, .exo, .stl, .off or .vtp)");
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
        const std::string base = path.substr(0, dot);
        std::string ext = path.substr(dot);
        std::transform(ext.begin(), ext.end(), ext.begin(),
          [](unsigned char c) { return char(std::tolower(c)); });
        auto write = [&](const biomesh::SurfaceMesh& s, const std::string& file)
        {
          if (ext != ".vtp")
          {
            biomesh::write_surface(s, file);
            return;
          }
          {
            // Fail with the system's reason before VTK's writer prints its own error.
            std::FILE* probe = std::fopen(file.c_str(), "wb");
            if (!probe)
              throw std::runtime_error(
                "cannot open '" + file + "' for writing: " + std::strerror(errno));
            std::fclose(probe);
          }
          vtkNew<vtkPolyData> pd;
          biomesh::vtkconv::surface_to_polydata(s, pd);
          vtkNew<vtkXMLPolyDataWriter> w;
          w->SetInputData(pd);
          w->SetFileName(file.c_str());
          w->SetDataModeToBinary(); // appended data does not read back in this VTK
          if (!w->Write())
            throw std::runtime_error("cannot write '" + file + "'");
        };
        if (this->PerInterface)
        {
          std::set<std::pair<int32_t, int32_t>> groups;
          for (const biomesh::MeshFace& f : biomesh::mesh_faces(mesh))
            groups.emplace(f.lo, f.hi);
          for (const auto& g : groups)
            write(biomesh::interface_surface(mesh, g.first, g.second),
              base + "_" + biomesh::pair_name(g.first, g.second, o) + ext);
        }
        else
        {
          std::set<int32_t> labels(mesh.material.begin(), mesh.material.end());
          for (int32_t l : labels)
            write(
              biomesh::material_surface(mesh, l), base + "_" + biomesh::material_name(l, o) + ext);
        }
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
  os << indent << "PerInterface: " << this->PerInterface << "\n";
}
