/**
 * @class   vtkBioMeshMeshWriter
 * @brief   Writes tet and hex meshes with their materials, boundaries and interfaces in the
 *          formats solvers read.
 *
 * Formats: Gmsh MSH 4.1 (or 2.2) with a physical volume per material and a physical surface
 * per interface pair and per outer boundary part, named after the labels; Abaqus .inp with
 * *ELSET per material and *NSET / *SURFACE per boundary and interface; Medit .mesh with
 * material references on cells and group references on boundary faces; TetGen .node/.ele/.face
 * with region attributes and boundary markers (tets); Exodus II (through vtkExodusIIWriter)
 * (through VTK's bundled exodusII library) with one named element block per material and a side
 * set and node set per boundary / interface group; and one closed triangulated surface per
 * material (binary STL, OFF or VTP, file name BASE_material_<label>.stl), or one per interface,
 * for boundary-element methods.
 * AUTO picks the format from the file name's extension. Interfaces listed in SplitInterfaces
 * get separate nodes on either side (contact, jump conditions).
 *
 * The subclasses vtkBioMeshGmshWriter, vtkBioMeshAbaqusWriter, ... fix the format, so that
 * ParaView's Save Data offers each by its extension.
 * @sa biomesh::write_gmsh
 */
#ifndef vtkBioMeshMeshWriter_h
#define vtkBioMeshMeshWriter_h

#include "BioMesh3DFiltersModule.h"
#include <vtkWriter.h>

#include <string>
#include <vector>

class BIOMESH3DFILTERS_EXPORT vtkBioMeshMeshWriter : public vtkWriter
{
public:
  static vtkBioMeshMeshWriter* New();
  vtkTypeMacro(vtkBioMeshMeshWriter, vtkWriter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum Formats
  {
    AUTO = -1,
    GMSH = 0,
    ABAQUS = 1,
    MEDIT = 2,
    TETGEN = 3,
    SURFACES = 4,
    EXODUS = 5
  };

  ///@{
  /// Output file (for SURFACES the base name of the per-material files).
  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);
  ///@}

  ///@{
  /// Format (default AUTO: from the extension).
  vtkSetMacro(Format, int);
  vtkGetMacro(Format, int);
  ///@}

  ///@{
  /// Gmsh format version: 4.1 (default) or 2.2; the writer refuses any other value
  /// (ExportOptions::validate()).
  vtkSetMacro(MshVersion, double);
  vtkGetMacro(MshVersion, double);
  ///@}

  ///@{
  /// SURFACES format: one surface per interface and per outer boundary part
  /// (BASE_interface_material_1_material_2.stl, BASE_boundary_material_1.stl) instead of one
  /// closed surface per material (default off).
  vtkSetMacro(PerInterface, vtkTypeBool);
  vtkGetMacro(PerInterface, vtkTypeBool);
  vtkBooleanMacro(PerInterface, vtkTypeBool);
  ///@}

  ///@{
  /// Interfaces (pairs of labels) whose nodes are split.
  void AddSplitInterface(int a, int b);
  void RemoveAllSplitInterfaces();
  ///@}

  /// Format for a file name's extension, or AUTO if unknown.
  static int FormatForFileName(const std::string& name);

protected:
  vtkBioMeshMeshWriter();
  ~vtkBioMeshMeshWriter() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  void WriteData() override;

  char* FileName = nullptr;
  int Format = AUTO;
  double MshVersion = 4.1;
  vtkTypeBool PerInterface = 0;
  std::vector<int> SplitInterfaces;

private:
  vtkBioMeshMeshWriter(const vtkBioMeshMeshWriter&) = delete;
  void operator=(const vtkBioMeshMeshWriter&) = delete;
};

/// Gmsh MSH writer (4.1 by default, 2.2 with SetMshVersion(2.2)).
class BIOMESH3DFILTERS_EXPORT vtkBioMeshGmshWriter : public vtkBioMeshMeshWriter
{
public:
  static vtkBioMeshGmshWriter* New();
  vtkTypeMacro(vtkBioMeshGmshWriter, vtkBioMeshMeshWriter);

protected:
  vtkBioMeshGmshWriter() { this->Format = GMSH; }
};

/// Abaqus .inp writer.
class BIOMESH3DFILTERS_EXPORT vtkBioMeshAbaqusWriter : public vtkBioMeshMeshWriter
{
public:
  static vtkBioMeshAbaqusWriter* New();
  vtkTypeMacro(vtkBioMeshAbaqusWriter, vtkBioMeshMeshWriter);

protected:
  vtkBioMeshAbaqusWriter() { this->Format = ABAQUS; }
};

/// Medit .mesh writer.
class BIOMESH3DFILTERS_EXPORT vtkBioMeshMeditWriter : public vtkBioMeshMeshWriter
{
public:
  static vtkBioMeshMeditWriter* New();
  vtkTypeMacro(vtkBioMeshMeditWriter, vtkBioMeshMeshWriter);

protected:
  vtkBioMeshMeditWriter() { this->Format = MEDIT; }
};

/// TetGen .node/.ele/.face writer.
class BIOMESH3DFILTERS_EXPORT vtkBioMeshTetGenWriter : public vtkBioMeshMeshWriter
{
public:
  static vtkBioMeshTetGenWriter* New();
  vtkTypeMacro(vtkBioMeshTetGenWriter, vtkBioMeshMeshWriter);

protected:
  vtkBioMeshTetGenWriter() { this->Format = TETGEN; }
};

/// Per-material closed surfaces (STL, OFF or VTP by extension), or per-interface surfaces.
class BIOMESH3DFILTERS_EXPORT vtkBioMeshMaterialSurfacesWriter : public vtkBioMeshMeshWriter
{
public:
  static vtkBioMeshMaterialSurfacesWriter* New();
  vtkTypeMacro(vtkBioMeshMaterialSurfacesWriter, vtkBioMeshMeshWriter);

protected:
  vtkBioMeshMaterialSurfacesWriter() { this->Format = SURFACES; }
};

/// Exodus II writer: element blocks per material, side and node sets per boundary / interface.
class BIOMESH3DFILTERS_EXPORT vtkBioMeshExodusWriter : public vtkBioMeshMeshWriter
{
public:
  static vtkBioMeshExodusWriter* New();
  vtkTypeMacro(vtkBioMeshExodusWriter, vtkBioMeshMeshWriter);

protected:
  vtkBioMeshExodusWriter() { this->Format = EXODUS; }
};

#endif
