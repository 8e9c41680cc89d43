#pragma once
// Conversions between VTK data objects and the plain arrays of Filters/Core. Each costs O(n)
// once at the wrapper boundary. Private to the filter library (not wrapped).
#include <algorithm>
#include <array>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <string>
#include <type_traits>
#include <vector>

#include <vtkDataArray.h>
#include <vtkType.h>

#include "label_volume.h"
#include "param_ranges.h"
#include "progress.h"
#include "quality.h"
#include "surface_mesh.h"
#include "volume_mesh.h"

class vtkAlgorithm;
class vtkDataObject;
class vtkDataSet;
class vtkImageData;
class vtkInformationVector;
class vtkPolyData;
class vtkTable;
class vtkUnstructuredGrid;

namespace biomesh
{
namespace vtkconv
{
/// Labels of `image` from `array` (point data: voxel centres at the points; cell data: voxel
/// centres at the cell centres). Integer arrays of any type are accepted; floating-point
/// arrays only when every value is a whole number within int32. On failure returns false
/// with `error` set.
bool image_to_labels(
  vtkImageData* image, vtkDataArray* array, bool cellData, LabelVolume& out, std::string& error);

/// Voxel grid of `image` for `array` (see image_to_labels) without touching the values.
/// Returns false with `error` set for empty images or arrays of the wrong size or shape.
bool image_geometry(vtkImageData* image, vtkDataArray* array, bool cellData,
  std::array<int64_t, 3>& dims, std::array<double, 3>& spacing, std::array<double, 3>& origin,
  std::string& error);

/// Calls f(view) with a LabelView of `array`'s labels on `image`'s voxel grid (see
/// image_to_labels): int8, uint8, int16, uint16 and int32 labels are read where they are (a
/// 25 M-voxel uint8 scan is not copied to int32 first), other types are converted to int32.
/// Returns false with `error` set when the grid or the conversion is refused; exceptions from
/// f pass through.
template <class F>
bool with_label_view(
  vtkImageData* image, vtkDataArray* array, bool cellData, F&& f, std::string& error)
{
  std::array<int64_t, 3> dims;
  std::array<double, 3> spacing, origin;
  if (!image_geometry(image, array, cellData, dims, spacing, origin, error))
    return false;
  auto inPlace = [&](auto* typed)
  {
    using T = std::remove_const_t<std::remove_pointer_t<decltype(typed)>>;
    LabelView<T> view;
    view.labels = typed;
    view.dims = dims;
    view.spacing = spacing;
    view.origin = origin;
    f(view);
    return true;
  };
  void* raw = array->GetVoidPointer(0);
  switch (array->GetDataType())
  {
    case VTK_CHAR:
    case VTK_SIGNED_CHAR:
      return inPlace(static_cast<const int8_t*>(raw));
    case VTK_UNSIGNED_CHAR:
      return inPlace(static_cast<const uint8_t*>(raw));
    case VTK_SHORT:
      return inPlace(static_cast<const int16_t*>(raw));
    case VTK_UNSIGNED_SHORT:
      return inPlace(static_cast<const uint16_t*>(raw));
    case VTK_INT:
      return inPlace(static_cast<const int32_t*>(raw));
    default:
    {
      LabelVolume volume;
      if (!image_to_labels(image, array, cellData, volume, error))
        return false;
      f(view_of(volume));
      return true;
    }
  }
}

/// The label array of a label image: `selected` (the filter's input-array selection) if set,
/// else the point scalars, else the only single-component point array, else the cell scalars
/// (a pvpython script may not select one before the input has run). `association` is set to
/// vtkDataObject::FIELD_ASSOCIATION_POINTS or _CELLS accordingly. Null when there is none.
vtkDataArray* label_array(vtkImageData* image, vtkDataArray* selected, int& association);

/// The image's direction matrix is identity (axis-aligned).
bool image_is_axis_aligned(vtkImageData* image);

/// The image's direction matrix, row major (identity when it has none).
void image_direction(vtkImageData* image, std::array<double, 9>& d);

/// Maps the points of a surface made in the image's index-aligned frame through the image's
/// direction matrix (about its origin); nothing to do for axis-aligned images.
void apply_image_direction(vtkImageData* image, vtkPolyData* pd);

/// Writes `s` into `pd` (points, polys, cell array "Materials" with 2 int components).
void surface_to_polydata(const SurfaceMesh& s, vtkPolyData* pd);

/// Reads `pd`'s polygons (triangles and quads; quads are split) and its "Materials" cell
/// array. Returns false with `error` set for missing/invalid arrays or other cell types.
bool polydata_to_surface(vtkPolyData* pd, SurfaceMesh& s, std::string& error);

/// Reads `pd`'s polygons as a plain triangle surface (no `Materials` needed: zeros). Returns
/// false with `error` set when there are no triangles or other polygons, lines or strips.
bool polydata_to_triangles(vtkPolyData* pd, SurfaceMesh& s, std::string& error);

/// Point ids to pin: `ids` plus the points where the point array `arrayName` (if not empty)
/// is non-zero. Returns false with `error` set when the array is missing or ids are out of
/// range.
bool pinned_points(vtkPolyData* pd, const std::vector<vtkIdType>& ids, const std::string& arrayName,
  std::vector<int64_t>& out, std::string& error);

/// Adds point array "VertexKind" (0 sheet, 1 junction curve, 2 corner) classifying `s`.
void add_vertex_kinds(const SurfaceMesh& s, vtkPolyData* pd);

/// Writes `m` into `ug` with cell array "Material" (int).
void volume_to_ugrid(const VolumeMesh& m, vtkUnstructuredGrid* ug);

/// Quality summaries as a table (Metric, Material, Cells, Minimum, Average, Maximum): BioMesh
/// Quality's output 1. Empty summaries give an empty table.
void quality_table(const std::vector<MetricSummary>& summary, vtkTable* table);

/// Reads tets or hexes (one type only) and the "Material" cell array (zeros when absent and
/// `requireMaterial` is false). Returns false with `error` set otherwise.
bool dataset_to_volume(vtkDataSet* ds, VolumeMesh& m, bool requireMaterial, std::string& error);

/// Copies every cell array of `in` except `skip` to `out`, cell i taking the tuple of input
/// cell parent[i] (refinement children carry their parent's data).
void copy_cell_data_from_parents(vtkDataSet* in, const std::vector<int64_t>& parent,
  vtkDataSet* out, const char* skip = "Material");

/// Reads the cell array `name` of `ds` as refinement marks (non-zero = marked). Returns false
/// with `error` set when the array is missing.
bool cell_marks(
  vtkDataSet* ds, const std::string& name, std::vector<uint8_t>& marks, std::string& error);

/// The wrappers' setters store any value (vtkSetMacro, not a setter that clamps silently) and
/// RequestData refuses one out of range through Core's ranges (param_ranges.h): runs `check` (a
/// parameter struct's validate(), or check_range()), reports the InvalidInputError it throws on
/// `algo` with vtkErrorMacro ("Decimate: MinimumAngle must be in [0, 60), got 75") and returns
/// false; true when nothing was refused. RequestData then returns 0, with no output.
bool refuse_invalid(vtkAlgorithm* algo, const std::function<void()>& check);

/// refuse_invalid() of the Core parameters the filter filled from its properties.
template <class Params>
bool params_valid(vtkAlgorithm* algo, const Params& params)
{
  return refuse_invalid(algo, [&params] { params.validate(); });
}

/// refuse_invalid() of one property that is an argument rather than a struct field.
inline bool value_valid(vtkAlgorithm* algo, const char* who, const ParamRange& range, double value)
{
  return refuse_invalid(algo, [&] { check_range(who, range, value); });
}

/// The start of the surface filters' RequestData (Decimate, Fair, Remesh, Edit surface):
/// refuses parameters out of range (`check`, as refuse_invalid()), then reads `input` into `s`
/// (polydata_to_surface()), reporting a failure on `algo` as "<who>: <error>". False when
/// RequestData is to return 0.
bool surface_input(vtkAlgorithm* algo, const char* who, const std::function<void()>& check,
  vtkPolyData* input, SurfaceMesh& s);

/// surface_input() of a filter with a parameter struct `p` (its validate()) and pinned points:
/// also reads the pinned ids and array (pinned_points()) into p.pinned.
bool pinned_surface_input(vtkAlgorithm* algo, const char* who, const std::function<void()>& check,
  vtkPolyData* input, const std::vector<vtkIdType>& ids, const std::string& arrayName,
  SurfaceMesh& s, std::vector<int64_t>& pinned);

template <class Params>
bool pinned_surface_input(vtkAlgorithm* algo, const char* who, Params& p, vtkPolyData* input,
  const std::vector<vtkIdType>& ids, const std::string& arrayName, SurfaceMesh& s)
{
  return pinned_surface_input(
    algo, who, [&p] { p.validate(); }, input, ids, arrayName, s, p.pinned);
}

/// The label-image filters' input (Stair-step surface, Surface nets): the image on port 0 and
/// its label array (label_array() of `selected`, the filter's input-array selection, with its
/// association in `cellData`). Reports "<who>: the input is not an image" on `algo` and returns
/// false without one.
bool label_image_input(vtkAlgorithm* algo, const char* who, vtkInformationVector** inputVector,
  vtkDataArray* selected, int association, vtkImageData*& image, vtkDataArray*& array,
  bool& cellData);

/// The label-image filters' output: `surface` into `output` through the image's direction, with
/// a warning on `algo` ("<who>: ...") when it is empty (one label after filtering). An
/// axis-aligned image's spacing times `resample` goes into the field array `VoxelSpacing`
/// (kVoxelSpacingName), which the surface filters pass on and Decimate reads (its blocks are
/// cut across the axis with the most voxels; DecimateParams::voxel_spacing).
void label_surface_output(vtkAlgorithm* algo, const char* who, const SurfaceMesh& surface,
  vtkImageData* image, int resample, vtkPolyData* output);

constexpr const char* kVoxelSpacingName = "VoxelSpacing";

/// `input`'s `VoxelSpacing` field array into `output`'s field data (nothing without one).
void pass_voxel_spacing(vtkDataObject* input, vtkDataObject* output);

/// `input`'s `VoxelSpacing` (three positive values), or zeros (unknown).
std::array<double, 3> voxel_spacing_of(vtkDataObject* input);

/// The wrappers' list properties (AddPinnedPoint / RemoveAllPinnedPoints and the like): appends
/// `v` (not when `unique` and already there) or empties the list, with Modified() on `o` when
/// the list changed.
template <class T>
void add_to_list(vtkObject* o, std::vector<T>& list, T v, bool unique = false)
{
  if (unique && std::find(list.begin(), list.end(), v) != list.end())
    return;
  list.push_back(v);
  o->Modified();
}

template <class T>
void clear_list(vtkObject* o, std::vector<T>& list)
{
  if (list.empty())
    return;
  list.clear();
  o->Modified();
}

/// A ProgressFn that forwards to algo->UpdateProgress(lo + (hi-lo) f) and stops when the
/// algorithm's AbortExecute flag is set. Only call it from the thread running RequestData.
ProgressFn progress_of(vtkAlgorithm* algo, double lo = 0.0, double hi = 1.0);
} // namespace vtkconv
} // namespace biomesh
