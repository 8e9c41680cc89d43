#pragma once
// File input/output for the command line tools: label volumes by extension or phantom spec,
// meshes written so that the ParaView users have can open them (inline binary XML).
#include <string>

#include <vtkSmartPointer.h>

class vtkAlgorithm;
class vtkDataObject;
class vtkImageData;
class vtkObject;

namespace biomesh
{
namespace io
{
/// Reads a label volume: `phantom:NAME[:NXxNYxNZ[:SXxSYxSZ]]` (NAME torso, spheres, liver;
/// e.g. phantom:torso:96 or phantom:liver:438x353x165:0.8x0.8x1.5), or a file by extension:
/// .nrrd/.nhdr, .nii/.nii.gz, .mha/.mhd, .vti, .inr/.inr.gz (INRimage-4, as CGAL ships its
/// sample volumes). Returns null with `error` set on failure.
/// Raw NRRD data is read in one block (`fast_nrrd`, default) instead of vtkNrrdReader's row by
/// row, with the same result; false uses the stock reader (for the test that compares them).
vtkSmartPointer<vtkImageData> read_label_image(
  const std::string& spec, std::string& error, bool fast_nrrd = true);

/// Writes by extension: .vtu/.vtp/.vti (XML, inline binary: this VTK cannot read back its
/// own appended-mode files), .vtk (legacy binary), .nrrd, .nii/.nii.gz and .mha for images.
bool write_data(vtkDataObject* data, const std::string& path, std::string& error);

/// Reads .vtu, .vtp, .vti or .vtk. Returns null with `error` set on failure.
vtkSmartPointer<vtkDataObject> read_data(const std::string& path, std::string& error);

/// Collects the error and warning messages of the objects it watches instead of printing
/// them, so that a command line tool can print one clear line.
class MessageCapture
{
public:
  MessageCapture();
  ~MessageCapture();
  void watch(vtkObject* obj);
  /// Errors since the last clear(), joined by "; ".
  std::string errors() const;
  std::string warnings() const;
  void clear();

private:
  struct Impl;
  Impl* impl;
};

/// File extension in lower case, with ".gz" kept as part of it (".nii.gz").
std::string extension(const std::string& path);

/// Peak resident memory of this process in MiB.
double peak_memory_mb();
} // namespace io
} // namespace biomesh
