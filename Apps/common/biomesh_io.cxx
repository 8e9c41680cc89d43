#include "biomesh_io.h"

#include "phantom.h"

#include <vtkAlgorithm.h>
#include <vtkByteSwap.h>
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkDataObject.h>
#include <vtkDataSetReader.h>
#include <vtkDataSetWriter.h>
#include <vtkExecutive.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkMetaImageReader.h>
#include <vtkMetaImageWriter.h>
#include <vtkNIFTIImageReader.h>
#include <vtkNIFTIImageWriter.h>
#include <vtkNew.h>
#include <vtkNrrdReader.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkStringArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLImageDataReader.h>
#include <vtkXMLImageDataWriter.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>
#include <vtkXMLWriter.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <sys/resource.h>
#include <sys/stat.h>
#include <type_traits>
#include <vector>
#include <zlib.h>

#include "vtkBioMeshPhantomSource.h"

namespace biomesh
{
namespace io
{
std::string extension(const std::string& path)
{
  std::string lower(path);
  std::transform(lower.begin(), lower.end(), lower.begin(),
    [](unsigned char c) { return char(std::tolower(c)); });
  const size_t slash = lower.find_last_of('/');
  const std::string name = slash == std::string::npos ? lower : lower.substr(slash + 1);
  for (const char* two : { ".nii.gz", ".inr.gz" })
    if (name.size() > 7 && name.compare(name.size() - 7, 7, two) == 0)
      return two;
  const size_t dot = name.find_last_of('.');
  return dot == std::string::npos ? "" : name.substr(dot);
}

namespace
{

bool file_readable(const std::string& path)
{
  std::ifstream f(path, std::ios::binary);
  return bool(f);
}

// Writes an image as NRRD (raw, little endian), the format of the paper's data sets.
bool write_nrrd(vtkImageData* image, const std::string& path, std::string& error)
{
  vtkDataArray* a = image->GetPointData()->GetScalars();
  if (!a || a->GetNumberOfComponents() != 1)
  {
    error = "NRRD export needs an image with one-component point scalars";
    return false;
  }
  const char* type = nullptr;
  switch (a->GetDataType())
  {
    case VTK_UNSIGNED_CHAR:
      type = "uint8";
      break;
    case VTK_CHAR:
    case VTK_SIGNED_CHAR:
      type = "int8";
      break;
    case VTK_SHORT:
      type = "int16";
      break;
    case VTK_UNSIGNED_SHORT:
      type = "uint16";
      break;
    case VTK_INT:
      type = "int32";
      break;
    case VTK_UNSIGNED_INT:
      type = "uint32";
      break;
    case VTK_FLOAT:
      type = "float";
      break;
    case VTK_DOUBLE:
      type = "double";
      break;
    default:
      error = std::string("NRRD export does not support ") + a->GetDataTypeAsString();
      return false;
  }
  int dims[3];
  double sp[3], org[3];
  image->GetDimensions(dims);
  image->GetSpacing(sp);
  image->GetOrigin(org);
  int ext[6];
  image->GetExtent(ext);
  for (int i = 0; i < 3; ++i)
    org[i] += ext[2 * i] * sp[i];
  std::ofstream f(path, std::ios::binary);
  if (!f)
  {
    error = "cannot open " + path + " for writing";
    return false;
  }
  f.precision(17);
  f << "NRRD0004\n# written by biomesh3d\ntype: " << type << "\ndimension: 3\nspace: "
    << "left-posterior-superior\nsizes: " << dims[0] << " " << dims[1] << " " << dims[2]
    << "\nspace directions: (" << sp[0] << ",0,0) (0," << sp[1] << ",0) (0,0," << sp[2]
    << ")\nspace origin: (" << org[0] << "," << org[1] << "," << org[2]
    << ")\nkinds: domain domain domain\nendian: little\nencoding: raw\n\n";
  f.write(static_cast<const char*>(a->GetVoidPointer(0)),
    std::streamsize(a->GetNumberOfTuples() * a->GetDataTypeSize()));
  if (!f)
  {
    error = "failed writing " + path + " (disk full?)";
    return false;
  }
  return true;
}
} // namespace

// VTK's NRRD reader reads raw data through vtkImageReader2, one row at a time with a seek
// before each (the 25 M-voxel liver: 58 k reads and 175 k seeks, 1.1 s CPU here). For the
// common case (raw encoding, one 3D data file, the whole extent, no transform or mask) this
// reader allocates the output as the stock one does and reads the block in one go; anything
// else goes to the stock code. The result is the stock reader's, value for value (tested).
class FastRawNrrdReader : public vtkNrrdReader
{
public:
  static FastRawNrrdReader* New();
  vtkTypeMacro(FastRawNrrdReader, vtkNrrdReader);

protected:
  int RequestData(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override
  {
    vtkInformation* outInfo = outputVector->GetInformationObject(0);
    int ext[6];
    outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(), ext);
    const bool simple =
      this->Encoding == ENCODING_RAW && this->FileDimensionality == 3 &&
      this->DataFiles->GetNumberOfValues() <= 1 && !this->Transform && this->FileLowerLeft &&
      this->DataMask == static_cast<vtkTypeUInt64>(~0ULL) && this->DataVOI[0] == 0 &&
      this->DataVOI[1] == 0 && this->DataVOI[2] == 0 && this->DataVOI[3] == 0 &&
      this->DataVOI[4] == 0 && this->DataVOI[5] == 0 && std::equal(ext, ext + 6, this->DataExtent);
    if (!simple)
      return this->Superclass::RequestData(request, inputVector, outputVector);
    const std::string file = this->DataFiles->GetNumberOfValues() == 1
                               ? this->DataFiles->GetValue(0)
                               : std::string(this->FileName);
    const unsigned long header =
      this->DataFiles->GetNumberOfValues() == 1 ? 0 : this->GetHeaderSize(0);
    vtkImageData* out =
      this->AllocateOutputData(outInfo->Get(vtkDataObject::DATA_OBJECT()), outInfo);
    if (!out || !out->GetPointData()->GetScalars())
    {
      vtkErrorMacro("could not allocate the image");
      return 0;
    }
    vtkDataArray* a = out->GetPointData()->GetScalars();
    a->SetName(this->ScalarArrayName);
    const size_t bytes = size_t(a->GetNumberOfValues()) * size_t(a->GetDataTypeSize());
    std::FILE* f = std::fopen(file.c_str(), "rb");
    if (!f)
    {
      vtkErrorMacro("cannot open " << file);
      return 0;
    }
    const bool ok = std::fseek(f, long(header), SEEK_SET) == 0 &&
                    std::fread(a->GetVoidPointer(0), 1, bytes, f) == bytes;
    std::fclose(f);
    if (!ok)
    {
      vtkErrorMacro("file " << file << " ends before its " << bytes << " bytes of voxels");
      return 0;
    }
    if (this->SwapBytes && a->GetDataTypeSize() > 1)
      vtkByteSwap::SwapVoidRange(
        a->GetVoidPointer(0), int(a->GetNumberOfValues()), a->GetDataTypeSize());
    return 1;
  }
};
vtkStandardNewMacro(FastRawNrrdReader);

vtkSmartPointer<vtkNrrdReader> make_nrrd_reader(bool fast)
{
  if (fast)
    return vtkSmartPointer<FastRawNrrdReader>::New();
  return vtkSmartPointer<vtkNrrdReader>::New();
}

namespace
{
// INRimage-4 (the format of CGAL's and Inria's sample volumes, e.g. Debian libcgal-demo's
// liver.inr.gz and skull_2.9.inr): a text header of 256-byte blocks from "#INRIMAGE-4#{" to
// "##}\n" with XDIM= YDIM= ZDIM= VDIM= TYPE= PIXSIZE= CPU= VX= VY= VZ= lines, then the raw
// voxels, x fastest. gzip-compressed files (.inr.gz) are read through zlib, which reads plain
// files as they are too.
vtkSmartPointer<vtkImageData> read_inr(const std::string& path, std::string& error)
{
  gzFile in = gzopen(path.c_str(), "rb");
  if (!in)
  {
    error = "cannot open '" + path + "'";
    return nullptr;
  }
  struct Closer
  {
    gzFile f;
    ~Closer() { gzclose(f); }
  } closer{ in };
  std::string header;
  char block[256];
  while (header.find("##}") == std::string::npos)
  {
    if (gzread(in, block, sizeof block) != int(sizeof block) || header.size() > 64 * 256)
    {
      error = "'" + path + "' is not an INRimage-4 file (no complete header)";
      return nullptr;
    }
    header.append(block, sizeof block);
  }
  if (header.rfind("#INRIMAGE-4#{", 0) != 0)
  {
    error = "'" + path + "' is not an INRimage-4 file (it does not start with #INRIMAGE-4#{)";
    return nullptr;
  }
  std::map<std::string, std::string> kv;
  std::istringstream lines(header);
  for (std::string line; std::getline(lines, line);)
  {
    const size_t eq = line.find('=');
    if (eq != std::string::npos)
      kv[line.substr(0, eq)] = line.substr(eq + 1);
  }
  auto num = [&](const char* key, double def) -> double
  {
    auto it = kv.find(key);
    if (it == kv.end())
      return def;
    try
    {
      return std::stod(it->second);
    }
    catch (...)
    {
      return std::nan("");
    }
  };
  const double nx = num("XDIM", -1), ny = num("YDIM", -1), nz = num("ZDIM", 1), nv = num("VDIM", 1);
  const double sx = num("VX", 1), sy = num("VY", 1), sz = num("VZ", 1);
  const std::string type = kv.count("TYPE") ? kv["TYPE"] : "";
  const int bits = int(num("PIXSIZE", 8));
  const std::string cpu = kv.count("CPU") ? kv["CPU"] : "decm";
  if (!(nx >= 1 && ny >= 1 && nz >= 1) || nx > 1e5 || ny > 1e5 || nz > 1e5)
  {
    error = "'" + path + "': bad XDIM/YDIM/ZDIM in the INR header";
    return nullptr;
  }
  if (nv != 1)
  {
    error = "'" + path + "' has " + std::to_string(int(nv)) +
            " values per voxel (VDIM); a label volume has one";
    return nullptr;
  }
  if (!(sx > 0 && sy > 0 && sz > 0) || !std::isfinite(sx + sy + sz))
  {
    error = "'" + path + "': bad VX/VY/VZ (voxel size) in the INR header";
    return nullptr;
  }
  int vtkType = -1;
  if (type == "unsigned fixed")
    vtkType = bits == 8    ? VTK_UNSIGNED_CHAR
              : bits == 16 ? VTK_UNSIGNED_SHORT
              : bits == 32 ? VTK_UNSIGNED_INT
                           : -1;
  else if (type == "signed fixed")
    vtkType = bits == 8 ? VTK_SIGNED_CHAR : bits == 16 ? VTK_SHORT : bits == 32 ? VTK_INT : -1;
  else if (type == "float")
    vtkType = bits == 32 ? VTK_FLOAT : bits == 64 ? VTK_DOUBLE : -1;
  if (vtkType < 0)
  {
    error = "'" + path + "': INR voxel type '" + type + "' with PIXSIZE " + std::to_string(bits) +
            " bits is not supported";
    return nullptr;
  }
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(int(nx), int(ny), int(nz));
  image->SetSpacing(sx, sy, sz);
  image->SetOrigin(0, 0, 0);
  image->AllocateScalars(vtkType, 1);
  vtkDataArray* a = image->GetPointData()->GetScalars();
  a->SetName("labels");
  const int64_t bytes = int64_t(nx) * int64_t(ny) * int64_t(nz) * (bits / 8);
  char* dst = static_cast<char*>(a->GetVoidPointer(0));
  for (int64_t done = 0; done < bytes;)
  {
    const unsigned chunk = unsigned(std::min<int64_t>(bytes - done, int64_t(1) << 30));
    const int got = gzread(in, dst + done, chunk);
    if (got <= 0)
    {
      error = "'" + path + "' ends after " + std::to_string(done) + " of " + std::to_string(bytes) +
              " voxel bytes";
      return nullptr;
    }
    done += got;
  }
  // CPU=decm / pc / alpha: little endian; sun / sgi: big endian.
  const bool big = cpu.find("sun") != std::string::npos || cpu.find("sgi") != std::string::npos;
  if (big && bits > 8)
  {
    if (bits == 16)
      vtkByteSwap::Swap2BERange(dst, size_t(bytes / 2));
    else if (bits == 32)
      vtkByteSwap::Swap4BERange(dst, size_t(bytes / 4));
    else
      vtkByteSwap::Swap8BERange(dst, size_t(bytes / 8));
  }
  return image;
}
} // namespace

vtkSmartPointer<vtkImageData> read_label_image(
  const std::string& spec, std::string& error, bool fast_nrrd)
{
  if (spec.rfind("phantom:", 0) == 0)
  {
    biomesh::PhantomParams pp;
    if (!biomesh::parse_phantom_spec(spec, pp, error))
      return nullptr;
    vtkNew<vtkBioMeshPhantomSource> src;
    src->SetPhantomType(int(pp.type));
    src->SetDimensions(int(pp.dims[0]), int(pp.dims[1]), int(pp.dims[2]));
    src->SetSpacing(pp.spacing[0], pp.spacing[1], pp.spacing[2]);
    MessageCapture cap;
    cap.watch(src);
    src->Update();
    if (!cap.errors().empty())
    {
      error = cap.errors();
      return nullptr;
    }
    vtkSmartPointer<vtkImageData> out = src->GetOutput();
    return out;
  }

  if (!file_readable(spec))
  {
    error = "cannot read '" + spec + "': no such file or no permission";
    return nullptr;
  }
  const std::string ext = extension(spec);
  if (ext == ".inr" || ext == ".inr.gz")
    return read_inr(spec, error);
  vtkSmartPointer<vtkAlgorithm> reader;
  if (ext == ".nrrd" || ext == ".nhdr")
  {
    vtkSmartPointer<vtkNrrdReader> r = make_nrrd_reader(fast_nrrd);
    if (!r->CanReadFile(spec.c_str()))
    {
      error = "'" + spec + "' is not a NRRD file this reader understands";
      return nullptr;
    }
    r->SetFileName(spec.c_str());
    reader = r;
  }
  else if (ext == ".nii" || ext == ".nii.gz")
  {
    auto r = vtkSmartPointer<vtkNIFTIImageReader>::New();
    r->SetFileName(spec.c_str());
    reader = r;
  }
  else if (ext == ".mha" || ext == ".mhd")
  {
    auto r = vtkSmartPointer<vtkMetaImageReader>::New();
    r->SetFileName(spec.c_str());
    reader = r;
  }
  else if (ext == ".vti")
  {
    auto r = vtkSmartPointer<vtkXMLImageDataReader>::New();
    r->SetFileName(spec.c_str());
    reader = r;
  }
  else
  {
    error = "unknown label volume format '" + ext +
            "' (use .nrrd, .nhdr, .nii, .nii.gz, .mha, .mhd, .vti, .inr or .inr.gz)";
    return nullptr;
  }
  MessageCapture cap;
  cap.watch(reader);
  reader->Update();
  vtkImageData* image = vtkImageData::SafeDownCast(reader->GetOutputDataObject(0));
  if (!cap.errors().empty() || !image || image->GetNumberOfPoints() == 0)
  {
    error = "failed to read '" + spec + "'" +
            (cap.errors().empty() ? std::string(": no voxels") : ": " + cap.errors());
    return nullptr;
  }
  vtkSmartPointer<vtkImageData> out = image;
  return out;
}

namespace
{
// Writes `data` to `path` with a new `Writer` whose messages `cap` collects, after `setup` has
// set the writer's format options; returns what Write() returns (1 for the writers whose
// Write() returns nothing: they report failures as errors only).
template <class Writer, class Setup>
int run_writer(vtkDataObject* data, const std::string& path, MessageCapture& cap, Setup&& setup)
{
  vtkNew<Writer> w;
  cap.watch(w);
  w->SetInputData(data);
  w->SetFileName(path.c_str());
  setup(w.Get());
  if constexpr (std::is_void_v<decltype(w->Write())>)
  {
    w->Write();
    return 1;
  }
  else
    return w->Write();
}

// A new `Reader` of `path`.
template <class Reader>
vtkSmartPointer<vtkAlgorithm> reader_of(const std::string& path)
{
  auto r = vtkSmartPointer<Reader>::New();
  r->SetFileName(path.c_str());
  return r;
}
} // namespace

bool write_data(vtkDataObject* data, const std::string& path, std::string& error)
{
  const std::string ext = extension(path);
  MessageCapture cap;
  int ok = 0;
  // Binary XML; zlib level 1 for meshes and surfaces: the liver's 370 k tets written in 0.23 s
  // instead of 0.49 s at VTK's default level 5, for a 5 % larger file (images keep level 5).
  const auto binary = [](vtkXMLWriter* w) { w->SetDataModeToBinary(); };
  const auto fast = [](vtkXMLWriter* w)
  {
    w->SetDataModeToBinary();
    w->SetCompressionLevel(1);
  };
  if (ext == ".vtu" && vtkUnstructuredGrid::SafeDownCast(data))
    ok = run_writer<vtkXMLUnstructuredGridWriter>(data, path, cap, fast);
  else if (ext == ".vtp" && vtkPolyData::SafeDownCast(data))
    ok = run_writer<vtkXMLPolyDataWriter>(data, path, cap, fast);
  else if (ext == ".vti" && vtkImageData::SafeDownCast(data))
    ok = run_writer<vtkXMLImageDataWriter>(data, path, cap, binary);
  else if (ext == ".vtk")
    ok = run_writer<vtkDataSetWriter>(
      data, path, cap, [](vtkDataSetWriter* w) { w->SetFileTypeToBinary(); });
  else if (ext == ".nrrd" && vtkImageData::SafeDownCast(data))
    return write_nrrd(vtkImageData::SafeDownCast(data), path, error);
  // These two report failures as errors only.
  else if ((ext == ".nii" || ext == ".nii.gz") && vtkImageData::SafeDownCast(data))
  {
    run_writer<vtkNIFTIImageWriter>(data, path, cap, [](vtkNIFTIImageWriter*) {});
    ok = cap.errors().empty();
  }
  else if ((ext == ".mha" || ext == ".mhd") && vtkImageData::SafeDownCast(data))
  {
    run_writer<vtkMetaImageWriter>(
      data, path, cap, [](vtkMetaImageWriter* w) { w->SetCompression(false); });
    ok = cap.errors().empty();
  }
  else
  {
    error = "cannot write a " + std::string(data ? data->GetClassName() : "null") + " as '" + ext +
            "' (" +
            (vtkUnstructuredGrid::SafeDownCast(data) ? "use .vtu or .vtk"
              : vtkPolyData::SafeDownCast(data)      ? "use .vtp or .vtk"
                                                     : "use .vti, .nrrd, .nii, .mha or .vtk") +
            ")";
    return false;
  }
  if (!ok || !cap.errors().empty())
  {
    error = "failed to write '" + path + "'" +
            (cap.errors().empty() ? std::string() : ": " + cap.errors());
    return false;
  }
  return true;
}

vtkSmartPointer<vtkDataObject> read_data(const std::string& path, std::string& error)
{
  if (!file_readable(path))
  {
    error = "cannot read '" + path + "': no such file or no permission";
    return nullptr;
  }
  const std::string ext = extension(path);
  vtkSmartPointer<vtkAlgorithm> reader;
  if (ext == ".vtu")
    reader = reader_of<vtkXMLUnstructuredGridReader>(path);
  else if (ext == ".vtp")
    reader = reader_of<vtkXMLPolyDataReader>(path);
  else if (ext == ".vti")
    reader = reader_of<vtkXMLImageDataReader>(path);
  else if (ext == ".vtk")
    reader = reader_of<vtkDataSetReader>(path);
  else
  {
    error = "unknown mesh format '" + ext + "' (use .vtu, .vtp, .vti or .vtk)";
    return nullptr;
  }
  MessageCapture cap;
  cap.watch(reader);
  reader->Update();
  vtkDataObject* d = reader->GetOutputDataObject(0);
  if (!cap.errors().empty() || !d)
  {
    error = "failed to read '" + path + "'" +
            (cap.errors().empty() ? std::string() : ": " + cap.errors());
    return nullptr;
  }
  vtkSmartPointer<vtkDataObject> out = d;
  return out;
}

struct MessageCapture::Impl
{
  std::vector<std::string> errors, warnings;
  vtkNew<vtkCallbackCommand> cb;
  vtkNew<vtkCallbackCommand> quiet; // swallows the executive's "returned failure" echo
  std::vector<vtkSmartPointer<vtkObject>> watched;
};

MessageCapture::MessageCapture()
  : impl(new Impl)
{
  impl->cb->SetClientData(impl);
  impl->cb->SetCallback(
    [](vtkObject*, unsigned long event, void* client, void* call)
    {
      auto* self = static_cast<Impl*>(client);
      std::string msg = call ? static_cast<const char*>(call) : "";
      // Strip VTK's "ERROR: In file, line N\nvtkClass (0x...): " prefix to the message proper.
      const size_t colon = msg.find("): ");
      if (colon != std::string::npos)
        msg = msg.substr(colon + 3);
      while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' '))
        msg.pop_back();
      (event == vtkCommand::ErrorEvent ? self->errors : self->warnings).push_back(msg);
    });
}

MessageCapture::~MessageCapture()
{
  for (auto& o : impl->watched)
  {
    o->RemoveObserver(impl->cb);
    o->RemoveObserver(impl->quiet);
  }
  delete impl;
}

void MessageCapture::watch(vtkObject* obj)
{
  obj->AddObserver(vtkCommand::ErrorEvent, impl->cb);
  obj->AddObserver(vtkCommand::WarningEvent, impl->cb);
  impl->watched.emplace_back(obj);
  if (auto* alg = vtkAlgorithm::SafeDownCast(obj))
  {
    impl->quiet->SetCallback([](vtkObject*, unsigned long, void*, void*) {});
    alg->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, impl->quiet);
    impl->watched.emplace_back(alg->GetExecutive());
  }
}

static std::string join(const std::vector<std::string>& v)
{
  std::string s;
  for (const auto& m : v)
    s += (s.empty() ? "" : "; ") + m;
  return s;
}

std::string MessageCapture::errors() const
{
  return join(impl->errors);
}

std::string MessageCapture::warnings() const
{
  return join(impl->warnings);
}

void MessageCapture::clear()
{
  impl->errors.clear();
  impl->warnings.clear();
}

double peak_memory_mb()
{
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return double(ru.ru_maxrss) / 1024.0;
}
} // namespace io
} // namespace biomesh
