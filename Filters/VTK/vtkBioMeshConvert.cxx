#include "vtkBioMeshConvert.h"

#include <vtkAbstractArray.h>
#include <vtkAlgorithm.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkDataObject.h>
#include <vtkDataSet.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkIdTypeArray.h>
#include <vtkImageData.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkMatrix3x3.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkTable.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "parallel.h"
#include "surface_features.h"

namespace biomesh
{
namespace vtkconv
{
namespace
{
// Converts any scalar type to int32 labels, in parallel chunks; fails (with the first bad
// voxel, in voxel order) on values that are not whole or do not fit in 32 bits.
template <typename T>
bool copy_labels(const T* src, int64_t n, int32_t* dst, std::string& error)
{
  const int64_t grain = 1 << 18;
  const int64_t chunks = (n + grain - 1) / grain;
  std::vector<int64_t> firstBad(size_t(std::max<int64_t>(chunks, 1)), -1);
  parallel_for(n, grain,
    [&](int64_t b, int64_t e)
    {
      for (int64_t i = b; i < e; ++i)
      {
        const T v = src[i];
        bool ok = true;
        if constexpr (std::is_floating_point<T>::value)
        {
          ok = v == std::floor(v) && v >= T(std::numeric_limits<int32_t>::min()) &&
               v <= T(std::numeric_limits<int32_t>::max());
        }
        else if constexpr (sizeof(T) >= 4)
        {
          ok = !(v > T(std::numeric_limits<int32_t>::max()) ||
                 (std::is_signed<T>::value && v < T(std::numeric_limits<int32_t>::min())));
        }
        if (!ok)
        {
          firstBad[size_t(b / grain)] = i;
          return;
        }
        dst[i] = int32_t(v);
      }
    });
  for (int64_t bad : firstBad)
  {
    if (bad >= 0)
    {
      std::ostringstream s;
      if constexpr (std::is_floating_point<T>::value)
        s << "label array holds non-integer value " << double(src[bad]) << " at voxel " << bad
          << "; labels must be whole numbers (is this a segmentation?)";
      else
        s << "label value " << (long long)src[bad] << " at voxel " << bad
          << " does not fit in 32 bits";
      error = s.str();
      return false;
    }
  }
  return true;
}
} // namespace

vtkDataArray* label_array(vtkImageData* image, vtkDataArray* selected, int& association)
{
  if (selected)
    return selected;
  association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
  vtkDataArray* array = image->GetPointData()->GetScalars();
  if (!array)
  {
    vtkDataArray* only = nullptr;
    int candidates = 0;
    for (int i = 0; i < image->GetPointData()->GetNumberOfArrays(); ++i)
    {
      vtkDataArray* a = image->GetPointData()->GetArray(i);
      if (a && a->GetNumberOfComponents() == 1)
      {
        only = a;
        ++candidates;
      }
    }
    array = candidates == 1 ? only : nullptr;
  }
  if (!array && image->GetCellData()->GetScalars())
  {
    array = image->GetCellData()->GetScalars();
    association = vtkDataObject::FIELD_ASSOCIATION_CELLS;
  }
  return array;
}

bool image_is_axis_aligned(vtkImageData* image)
{
  vtkMatrix3x3* d = image->GetDirectionMatrix();
  if (!d)
    return true;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (std::abs(d->GetElement(i, j) - (i == j ? 1.0 : 0.0)) > 1e-12)
        return false;
  return true;
}

void image_direction(vtkImageData* image, std::array<double, 9>& d)
{
  d = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
  if (vtkMatrix3x3* m = image->GetDirectionMatrix())
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        d[size_t(3 * i + j)] = m->GetElement(i, j);
}

void apply_image_direction(vtkImageData* image, vtkPolyData* pd)
{
  if (image_is_axis_aligned(image) || !pd->GetPoints())
    return;
  vtkMatrix3x3* d = image->GetDirectionMatrix();
  double org[3];
  image->GetOrigin(org);
  vtkPoints* pts = pd->GetPoints();
  for (vtkIdType i = 0; i < pts->GetNumberOfPoints(); ++i)
  {
    double x[3], r[3];
    pts->GetPoint(i, x);
    for (int a = 0; a < 3; ++a)
      x[a] -= org[a];
    d->MultiplyPoint(x, r);
    for (int a = 0; a < 3; ++a)
      r[a] += org[a];
    pts->SetPoint(i, r);
  }
}

bool image_geometry(vtkImageData* image, vtkDataArray* array, bool cellData,
  std::array<int64_t, 3>& dims, std::array<double, 3>& spacing, std::array<double, 3>& origin,
  std::string& error)
{
  if (!image)
  {
    error = "no input image";
    return false;
  }
  if (!array)
  {
    error = "the input image has no label array (point or cell scalars)";
    return false;
  }
  if (array->GetNumberOfComponents() != 1)
  {
    error = "the label array '" + std::string(array->GetName() ? array->GetName() : "") + "' has " +
            std::to_string(array->GetNumberOfComponents()) + " components; a label volume has one";
    return false;
  }
  int ext[6];
  image->GetExtent(ext);
  double sp[3], org[3];
  image->GetSpacing(sp);
  image->GetOrigin(org);
  for (int a = 0; a < 3; ++a)
  {
    if (sp[a] < 0)
    {
      error = "negative image spacing is not supported";
      return false;
    }
    int64_t n = int64_t(ext[2 * a + 1]) - ext[2 * a] + 1;
    if (cellData)
      n = std::max<int64_t>(n - 1, 1);
    dims[size_t(a)] = ext[2 * a + 1] < ext[2 * a] ? 0 : n;
    spacing[size_t(a)] = sp[a];
    // Voxel centre of index 0, in the image's (axis-aligned) frame.
    origin[size_t(a)] = org[a] + (ext[2 * a] + (cellData ? 0.5 : 0.0)) * sp[a];
  }
  const int64_t n = dims[0] * dims[1] * dims[2];
  if (n <= 0 || image->GetNumberOfPoints() == 0)
  {
    error = "the input image is empty";
    return false;
  }
  if (array->GetNumberOfTuples() != n)
  {
    error = "the label array has " + std::to_string(array->GetNumberOfTuples()) + " values for " +
            std::to_string(n) + " voxels";
    return false;
  }
  return true;
}

bool image_to_labels(
  vtkImageData* image, vtkDataArray* array, bool cellData, LabelVolume& out, std::string& error)
{
  if (!image_geometry(image, array, cellData, out.dims, out.spacing, out.origin, error))
  {
    return false;
  }
  const int64_t n = out.voxel_count();
  try
  {
    out.labels.resize(size_t(n));
  }
  catch (const std::bad_alloc&)
  {
    error = "not enough memory for " + std::to_string(n) + " labels";
    return false;
  }
  bool ok = true;
  switch (array->GetDataType())
  {
    vtkTemplateMacro(ok = copy_labels(static_cast<const VTK_TT*>(array->GetVoidPointer(0)), n,
                       out.labels.data(), error));
    default:
      error = std::string("unsupported label array type ") + array->GetDataTypeAsString();
      ok = false;
  }
  return ok;
}

void surface_to_polydata(const SurfaceMesh& s, vtkPolyData* pd)
{
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  const int64_t np = s.point_count();
  pts->SetNumberOfPoints(np);
  std::copy(
    s.points.begin(), s.points.end(), static_cast<double*>(pts->GetData()->GetVoidPointer(0)));
  const int nv = s.verts_per_face;
  const int64_t nf = s.face_count();
  vtkNew<vtkIdTypeArray> offsets, conn;
  offsets->SetNumberOfValues(nf + 1);
  conn->SetNumberOfValues(nf * nv);
  for (int64_t f = 0; f <= nf; ++f)
    offsets->SetValue(f, f * nv);
  std::copy(s.faces.begin(), s.faces.end(), conn->GetPointer(0));
  vtkNew<vtkCellArray> polys;
  polys->SetData(offsets, conn);
  vtkNew<vtkIntArray> mat;
  mat->SetName("Materials");
  mat->SetNumberOfComponents(2);
  mat->SetComponentName(0, "Low");
  mat->SetComponentName(1, "High");
  mat->SetNumberOfTuples(nf);
  std::copy(s.materials.begin(), s.materials.end(), mat->GetPointer(0));
  pd->Initialize();
  pd->SetPoints(pts);
  pd->SetPolys(polys);
  pd->GetCellData()->AddArray(mat);
  // For colouring: each face's (low, high) pair as one number, the pair's rank among the
  // surface's distinct pairs (sorted), active so that ParaView colours by it on Show.
  std::vector<std::pair<int32_t, int32_t>> pairs;
  pairs.reserve(static_cast<size_t>(nf));
  for (int64_t f = 0; f < nf; ++f)
    pairs.emplace_back(s.materials[size_t(2 * f)], s.materials[size_t(2 * f + 1)]);
  std::vector<std::pair<int32_t, int32_t>> distinct = pairs;
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  vtkNew<vtkIntArray> pairId;
  pairId->SetName("MaterialPair");
  pairId->SetNumberOfValues(nf);
  for (int64_t f = 0; f < nf; ++f)
    pairId->SetValue(f,
      int(std::lower_bound(distinct.begin(), distinct.end(), pairs[size_t(f)]) - distinct.begin()));
  pd->GetCellData()->AddArray(pairId);
  pd->GetCellData()->SetActiveScalars("MaterialPair");
}

bool polydata_to_surface(vtkPolyData* pd, SurfaceMesh& s, std::string& error)
{
  if (!pd || pd->GetNumberOfPoints() == 0 || pd->GetNumberOfPolys() == 0)
  {
    error = "the input surface is empty (no points or no polygons)";
    return false;
  }
  if (pd->GetNumberOfStrips() > 0)
  {
    error = "the input surface has triangle strips; apply Triangulate first";
    return false;
  }
  vtkDataArray* mat = pd->GetCellData()->GetArray("Materials");
  if (!mat)
  {
    error = "the input surface has no `Materials` cell array (two labels per face); make it "
            "with BioMesh Stair-Step Surface";
    return false;
  }
  if (mat->GetNumberOfComponents() != 2)
  {
    error = "the `Materials` cell array must have 2 components, it has " +
            std::to_string(mat->GetNumberOfComponents());
    return false;
  }
  // Cell data is ordered verts, lines, polys, strips.
  const vtkIdType first = pd->GetNumberOfVerts() + pd->GetNumberOfLines();
  s = SurfaceMesh();
  s.verts_per_face = 3;
  const vtkIdType np = pd->GetNumberOfPoints();
  s.points.resize(size_t(3 * np));
  for (vtkIdType i = 0; i < np; ++i)
    pd->GetPoint(i, s.points.data() + 3 * i);
  vtkCellArray* polys = pd->GetPolys();
  const vtkIdType npoly = polys->GetNumberOfCells();
  s.faces.reserve(size_t(3 * npoly));
  s.materials.reserve(size_t(2 * npoly));
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < npoly; ++c)
  {
    polys->GetCellAtId(c, ids);
    const vtkIdType n = ids->GetNumberOfIds();
    if (n != 3 && n != 4)
    {
      error = "surface polygon " + std::to_string(c) + " has " + std::to_string(n) +
              " vertices; only triangles and quads are supported (apply Triangulate first)";
      return false;
    }
    const double a = mat->GetComponent(first + c, 0), b = mat->GetComponent(first + c, 1);
    if (a != std::floor(a) || b != std::floor(b))
    {
      error = "`Materials` of face " + std::to_string(c) + " are not whole numbers";
      return false;
    }
    const int32_t lo = int32_t(std::min(a, b)), hi = int32_t(std::max(a, b));
    const bool flip = a > b; // keep the convention "normal points from low to high"
    auto push = [&](vtkIdType p, vtkIdType q, vtkIdType r)
    {
      if (flip)
        std::swap(q, r);
      s.faces.insert(s.faces.end(), { p, q, r });
      s.materials.insert(s.materials.end(), { lo, hi });
    };
    push(ids->GetId(0), ids->GetId(1), ids->GetId(2));
    if (n == 4)
      push(ids->GetId(0), ids->GetId(2), ids->GetId(3));
  }
  return true;
}

bool polydata_to_triangles(vtkPolyData* pd, SurfaceMesh& s, std::string& error)
{
  if (!pd || pd->GetNumberOfPoints() == 0 || pd->GetNumberOfPolys() == 0)
  {
    error = "the surface is empty (no points or no polygons)";
    return false;
  }
  if (pd->GetNumberOfStrips() > 0)
  {
    error = "the surface has triangle strips; apply Triangulate first";
    return false;
  }
  s = SurfaceMesh();
  s.verts_per_face = 3;
  const vtkIdType np = pd->GetNumberOfPoints();
  s.points.resize(size_t(3 * np));
  for (vtkIdType i = 0; i < np; ++i)
    pd->GetPoint(i, s.points.data() + 3 * i);
  vtkCellArray* polys = pd->GetPolys();
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < polys->GetNumberOfCells(); ++c)
  {
    polys->GetCellAtId(c, ids);
    if (ids->GetNumberOfIds() != 3)
    {
      error = "surface polygon " + std::to_string(c) + " has " +
              std::to_string(ids->GetNumberOfIds()) +
              " vertices: the surface must be made of triangles (apply Triangulate first)";
      return false;
    }
    s.faces.insert(s.faces.end(), { ids->GetId(0), ids->GetId(1), ids->GetId(2) });
  }
  s.materials.assign(size_t(2 * s.face_count()), 0);
  return true;
}

bool pinned_points(vtkPolyData* pd, const std::vector<vtkIdType>& ids, const std::string& arrayName,
  std::vector<int64_t>& out, std::string& error)
{
  out.clear();
  for (vtkIdType id : ids)
  {
    if (id < 0 || id >= pd->GetNumberOfPoints())
    {
      error = "pinned point id " + std::to_string(id) + " is out of range (the surface has " +
              std::to_string(pd->GetNumberOfPoints()) + " points)";
      return false;
    }
    out.push_back(id);
  }
  if (!arrayName.empty())
  {
    vtkDataArray* a = pd->GetPointData()->GetArray(arrayName.c_str());
    if (!a)
    {
      error = "the pinned-point array '" + arrayName + "' is not a point array of the input";
      return false;
    }
    for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
      if (a->GetComponent(i, 0) != 0)
        out.push_back(i);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return true;
}

void add_vertex_kinds(const SurfaceMesh& s, vtkPolyData* pd)
{
  const SurfaceFeatures F = classify_surface(s);
  vtkNew<vtkUnsignedCharArray> kinds;
  kinds->SetName("VertexKind");
  kinds->SetNumberOfValues(s.point_count());
  for (int64_t i = 0; i < s.point_count(); ++i)
    kinds->SetValue(i, static_cast<unsigned char>(F.kind[size_t(i)]));
  pd->GetPointData()->AddArray(kinds);
}

void volume_to_ugrid(const VolumeMesh& m, vtkUnstructuredGrid* ug)
{
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(m.point_count());
  std::copy(
    m.points.begin(), m.points.end(), static_cast<double*>(pts->GetData()->GetVoidPointer(0)));
  const int nv = m.verts_per_cell;
  const int64_t nc = m.cell_count();
  vtkNew<vtkIdTypeArray> offsets, conn;
  offsets->SetNumberOfValues(nc + 1);
  for (int64_t c = 0; c <= nc; ++c)
    offsets->SetValue(c, c * nv);
  conn->SetNumberOfValues(nc * nv);
  std::copy(m.cells.begin(), m.cells.end(), conn->GetPointer(0));
  vtkNew<vtkCellArray> cells;
  cells->SetData(offsets, conn);
  vtkNew<vtkUnsignedCharArray> types;
  types->SetNumberOfValues(nc);
  types->FillValue(nv == 4 ? VTK_TETRA : VTK_HEXAHEDRON);
  vtkNew<vtkIntArray> mat;
  mat->SetName("Material");
  mat->SetNumberOfTuples(nc);
  std::copy(m.material.begin(), m.material.end(), mat->GetPointer(0));
  ug->Initialize();
  ug->SetPoints(pts);
  ug->SetCells(types, cells);
  ug->GetCellData()->AddArray(mat);
  ug->GetCellData()->SetActiveScalars("Material");
}

bool dataset_to_volume(vtkDataSet* ds, VolumeMesh& m, bool requireMaterial, std::string& error)
{
  if (!ds || ds->GetNumberOfCells() == 0)
  {
    error = "the input mesh has no cells";
    return false;
  }
  const vtkIdType nc = ds->GetNumberOfCells();
  // Voxels (image cells, type 11) are hexahedra with another node order.
  auto kind = [](int t) { return t == VTK_VOXEL ? VTK_HEXAHEDRON : t; };
  const int type = kind(ds->GetCellType(0));
  if (type != VTK_TETRA && type != VTK_HEXAHEDRON)
  {
    error = std::string("unsupported cell type ") + std::to_string(type) +
            " (cell 0); tetrahedra (10) and hexahedra (12, or voxels 11) are supported";
    return false;
  }
  vtkDataArray* mat = ds->GetCellData()->GetArray("Material");
  if (!mat && requireMaterial)
  {
    error = "the input mesh has no `Material` cell array";
    return false;
  }
  m = VolumeMesh();
  m.verts_per_cell = type == VTK_TETRA ? 4 : 8;
  const vtkIdType np = ds->GetNumberOfPoints();
  m.points.resize(size_t(3 * np));
  for (vtkIdType i = 0; i < np; ++i)
    ds->GetPoint(i, m.points.data() + 3 * i);
  m.cells.resize(size_t(nc * m.verts_per_cell));
  m.material.assign(size_t(nc), 0);
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < nc; ++c)
  {
    const int ct = ds->GetCellType(c);
    if (kind(ct) != type)
    {
      error = "the mesh mixes cell types (cell " + std::to_string(c) + " is type " +
              std::to_string(ct) + ", cell 0 is " + std::to_string(ds->GetCellType(0)) + ")";
      return false;
    }
    ds->GetCellPoints(c, ids);
    static const int voxelToHex[8] = { 0, 1, 3, 2, 4, 5, 7, 6 };
    for (int i = 0; i < m.verts_per_cell; ++i)
      m.cells[size_t(c * m.verts_per_cell + i)] = ids->GetId(ct == VTK_VOXEL ? voxelToHex[i] : i);
    if (mat)
      m.material[size_t(c)] = int32_t(std::lround(mat->GetComponent(c, 0)));
  }
  return true;
}

void copy_cell_data_from_parents(
  vtkDataSet* in, const std::vector<int64_t>& parent, vtkDataSet* out, const char* skip)
{
  vtkCellData* icd = in->GetCellData();
  for (int a = 0; a < icd->GetNumberOfArrays(); ++a)
  {
    vtkAbstractArray* src = icd->GetAbstractArray(a);
    if (!src || (src->GetName() && skip && std::string(src->GetName()) == skip))
      continue;
    vtkSmartPointer<vtkAbstractArray> dst = vtk::TakeSmartPointer(src->NewInstance());
    dst->SetName(src->GetName());
    dst->SetNumberOfComponents(src->GetNumberOfComponents());
    dst->SetNumberOfTuples(vtkIdType(parent.size()));
    for (size_t i = 0; i < parent.size(); ++i)
      dst->SetTuple(vtkIdType(i), vtkIdType(parent[i]), src);
    out->GetCellData()->AddArray(dst);
  }
}

bool cell_marks(
  vtkDataSet* ds, const std::string& name, std::vector<uint8_t>& marks, std::string& error)
{
  vtkDataArray* a = ds->GetCellData()->GetArray(name.c_str());
  if (!a)
  {
    error = "the mark array '" + name + "' is not a cell array of the input";
    return false;
  }
  marks.assign(size_t(ds->GetNumberOfCells()), 0);
  for (vtkIdType i = 0; i < a->GetNumberOfTuples() && i < ds->GetNumberOfCells(); ++i)
    marks[size_t(i)] = a->GetComponent(i, 0) != 0;
  return true;
}

bool refuse_invalid(vtkAlgorithm* algo, const std::function<void()>& check)
{
  try
  {
    check();
    return true;
  }
  catch (const InvalidInputError& e)
  {
    vtkErrorWithObjectMacro(algo, << e.what());
    return false;
  }
}

bool surface_input(vtkAlgorithm* algo, const char* who, const std::function<void()>& check,
  vtkPolyData* input, SurfaceMesh& s)
{
  if (!refuse_invalid(algo, check))
    return false;
  std::string error;
  if (!polydata_to_surface(input, s, error))
  {
    vtkErrorWithObjectMacro(algo, << who << ": " << error);
    return false;
  }
  return true;
}

bool pinned_surface_input(vtkAlgorithm* algo, const char* who, const std::function<void()>& check,
  vtkPolyData* input, const std::vector<vtkIdType>& ids, const std::string& arrayName,
  SurfaceMesh& s, std::vector<int64_t>& pinned)
{
  if (!surface_input(algo, who, check, input, s))
    return false;
  std::string error;
  if (!pinned_points(input, ids, arrayName, pinned, error))
  {
    vtkErrorWithObjectMacro(algo, << who << ": " << error);
    return false;
  }
  return true;
}

bool label_image_input(vtkAlgorithm* algo, const char* who, vtkInformationVector** inputVector,
  vtkDataArray* selected, int association, vtkImageData*& image, vtkDataArray*& array,
  bool& cellData)
{
  image = vtkImageData::GetData(inputVector[0], 0);
  if (!image)
  {
    vtkErrorWithObjectMacro(algo, << who << ": the input is not an image");
    return false;
  }
  array = label_array(image, selected, association);
  cellData = association == vtkDataObject::FIELD_ASSOCIATION_CELLS;
  return true;
}

void label_surface_output(vtkAlgorithm* algo, const char* who, const SurfaceMesh& surface,
  vtkImageData* image, int resample, vtkPolyData* output)
{
  if (surface.face_count() == 0)
  {
    vtkWarningWithObjectMacro(
      algo, << who
            << ": the image holds a single label after filtering (nothing but background or one "
               "material filling everything), so there is no interface; the output is empty");
  }
  surface_to_polydata(surface, output);
  apply_image_direction(image, output);
  if (image_is_axis_aligned(image))
  {
    vtkNew<vtkDoubleArray> h;
    h->SetName(kVoxelSpacingName);
    h->SetNumberOfComponents(3);
    double sp[3];
    image->GetSpacing(sp);
    for (double& x : sp)
      x = std::abs(x) * double(std::max(1, resample));
    h->InsertNextTuple(sp);
    output->GetFieldData()->AddArray(h);
  }
}

void pass_voxel_spacing(vtkDataObject* input, vtkDataObject* output)
{
  if (!input || !output || !input->GetFieldData())
    return;
  if (vtkAbstractArray* a = input->GetFieldData()->GetAbstractArray(kVoxelSpacingName))
    output->GetFieldData()->AddArray(a);
}

std::array<double, 3> voxel_spacing_of(vtkDataObject* input)
{
  std::array<double, 3> h{ 0, 0, 0 };
  vtkDataArray* a =
    input && input->GetFieldData() ? input->GetFieldData()->GetArray(kVoxelSpacingName) : nullptr;
  if (!a || a->GetNumberOfComponents() != 3 || a->GetNumberOfTuples() < 1)
    return h;
  for (int k = 0; k < 3; ++k)
  {
    const double x = a->GetComponent(0, k);
    if (!(x > 0) || !std::isfinite(x))
      return { 0, 0, 0 };
    h[size_t(k)] = x;
  }
  return h;
}

ProgressFn progress_of(vtkAlgorithm* algo, double lo, double hi)
{
  return [algo, lo, hi](double f)
  {
    algo->UpdateProgress(lo + (hi - lo) * std::min(1.0, std::max(0.0, f)));
    return !algo->GetAbortExecute();
  };
}
void quality_table(const std::vector<biomesh::MetricSummary>& summary, vtkTable* table)
{
  vtkNew<vtkStringArray> metric, material;
  metric->SetName("Metric");
  material->SetName("Material");
  vtkNew<vtkIdTypeArray> cells;
  cells->SetName("Cells");
  vtkNew<vtkDoubleArray> lo, avg, hi;
  lo->SetName("Minimum");
  avg->SetName("Average");
  hi->SetName("Maximum");
  for (const auto& s : summary)
  {
    metric->InsertNextValue(s.metric);
    material->InsertNextValue(s.all ? std::string("all") : std::to_string(s.material));
    cells->InsertNextValue(s.cells);
    lo->InsertNextValue(s.minimum);
    avg->InsertNextValue(s.average);
    hi->InsertNextValue(s.maximum);
  }
  table->Initialize();
  if (summary.empty())
    return;
  for (vtkAbstractArray* a : std::initializer_list<vtkAbstractArray*>{
         metric.Get(), material.Get(), cells.Get(), lo.Get(), avg.Get(), hi.Get() })
    table->AddColumn(a);
}

} // namespace vtkconv
} // namespace biomesh
