#include "param_ranges.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iterator>

#include "decimate.h"
#include "ellipsoid.h"
#include "errors.h"
#include "fair.h"
#include "fill_holes.h"
#include "hex_from_labels.h"
#include "hex_layer_insertion.h"
#include "hex_refine.h"
#include "improve_mesh.h"
#include "label_volume.h"
#include "mesh_export.h"
#include "phantom.h"
#include "quality.h"
#include "remesh.h"
#include "stair_step_surface.h"
#include "surface_check.h"
#include "surface_edit.h"
#include "surface_nets.h"
#include "surface_thickness.h"
#include "surface_wedges.h"
#include "tet_pipeline.h"
#include "tet_refine.h"
#include "tetrahedralize.h"

namespace biomesh
{
bool ParamRange::contains(double v) const
{
  if (!std::isfinite(v))
    return false;
  if (zero_too && v == 0)
    return true;
  return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
}

std::string ParamRange::text() const
{
  const bool hasLo = std::isfinite(lo), hasHi = std::isfinite(hi);
  std::string t;
  if (hasLo && hasHi)
    t = std::string(lo_open ? "(" : "[") + format_param(lo) + ", " + format_param(hi) +
        (hi_open ? ")" : "]");
  else if (hasLo)
    t = std::string(lo_open ? "> " : ">= ") + format_param(lo);
  else if (hasHi)
    t = std::string(hi_open ? "< " : "<= ") + format_param(hi);
  else
    t = "finite";
  if (zero_too)
    t = std::string("0 or ") + (hasLo && hasHi ? "in " : "") + t;
  return t;
}

std::string ParamRange::refusal(double v) const
{
  const bool interval = std::isfinite(lo) && std::isfinite(hi) && !zero_too;
  return std::string("must be ") + (interval ? "in " : "") + text() + ", got " + format_param(v);
}

void check_range(const char* who, const ParamRange& range, double value)
{
  if (!range.contains(value))
    throw InvalidInputError(std::string(who) + ": " + range.name + " " + range.refusal(value));
}

std::string format_param(double v)
{
  if (std::isnan(v))
    return "nan";
  if (std::isinf(v))
    return v > 0 ? "inf" : "-inf";
  char buf[32];
  // Whole numbers below a million in full ("100000"); anything else in the fewest digits that
  // read back as v ("59.9", "1e6", "1e-12").
  if (v == std::floor(v) && std::abs(v) < 1e6)
  {
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
  }
  for (int digits = 1; digits <= 17; ++digits)
  {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v)
      break;
  }
  // "1e+06" -> "1e6", "1e-07" -> "1e-7".
  std::string s = buf;
  const size_t e = s.find('e');
  if (e != std::string::npos)
  {
    std::string mantissa = s.substr(0, e), exponent = s.substr(e + 1);
    const bool negative = !exponent.empty() && exponent[0] == '-';
    if (!exponent.empty() && (exponent[0] == '+' || exponent[0] == '-'))
      exponent.erase(0, 1);
    while (exponent.size() > 1 && exponent[0] == '0')
      exponent.erase(0, 1);
    s = mantissa + "e" + (negative ? "-" : "") + exponent;
  }
  return s;
}

// The parameter structs' validate(). Each struct's ranges are listed once, in visit(), with the
// values they bound: validate() checks them, param_tables() collects them. The names the
// messages start with are the filters' ("Decimate: ..."), as the VTK wrappers report them.
namespace
{
const char* const kResample = "Resample";
const char* const kStairStep = "Stair-step surface";
const char* const kSurfaceNets = "Surface nets";
const char* const kFair = "Fair";
const char* const kDecimate = "Decimate";
const char* const kRemesh = "Remesh";
const char* const kTetrahedralize = "Tetrahedralize";
const char* const kImprove = "Improve mesh";
const char* const kHexFromLabels = "Hex from labels";
const char* const kHexGrid = "Hex grid";
const char* const kLayers = "Hex layer insertion";
const char* const kRefineHex = "Refine hex";
const char* const kRefineTet = "Refine tet";
const char* const kFillHoles = "Fill holes";
const char* const kEditSurface = "Edit surface";
const char* const kPhantom = "Phantom";
const char* const kEllipsoid = "Ellipsoid source";
const char* const kQuality = "Quality";
const char* const kLabelsToTets = "Labels to tets";
const char* const kSurfaceCheck = "Surface check";
const char* const kThickness = "Surface thickness";
const char* const kMeshWriter = "Mesh writer";

struct Check
{
  const char* who;
  void operator()(const ParamRange& r, double v) const { check_range(who, r, v); }
};

struct Collect
{
  std::vector<ParamRange>& out;
  void operator()(const ParamRange& r, double) const
  {
    const auto same = [&](const ParamRange& q) { return std::strcmp(q.name, r.name) == 0; };
    if (std::none_of(out.begin(), out.end(), same))
      out.push_back(r);
  }
};

template <class F>
void visit(const ResampleParams& p, F&& f)
{
  f(ResampleParams::ResampleFactor, p.factor);
}

template <class F>
void visit(const StairStepParams& p, F&& f)
{
  f(StairStepParams::ResampleFactor, p.resample);
  f(StairStepParams::SquareFacesMode, double(int(p.square_faces)));
}

template <class F>
void visit(const SurfaceNetsParams& p, F&& f)
{
  using P = SurfaceNetsParams;
  f(P::ResampleFactor, p.resample);
  f(P::NumberOfIterations, p.iterations);
  f(P::RelaxationFactor, p.relaxation);
  f(P::Constraint, p.constraint);
}

template <class F>
void visit(const WedgeFloor& w, F&& f)
{
  f(WedgeFloor::MinimumWedgeAngle, w.material_deg);
  f(WedgeFloor::MinimumBackgroundWedgeAngle, w.background_deg);
}

template <class F>
void visit(const FairParams& p, F&& f)
{
  using P = FairParams;
  f(P::NumberOfIterations, p.iterations);
  f(P::Lambda, p.lambda);
  f(P::PassBand, p.pass_band);
  f(P::Mu, p.mu);
  f(P::Weighting, double(int(p.weighting)));
  f(P::MinimumChord, p.min_chord);
  f(P::MinimumFeatureFaceAngle, p.min_feature_face_angle);
  visit(p.wedge, f);
}

template <class F>
void visit(const DecimateParams& p, F&& f)
{
  using P = DecimateParams;
  f(P::TargetReduction, p.target_reduction);
  f(P::MaximumError, p.max_error);
  f(P::MinimumAngle, p.min_angle);
  f(P::MaximumEdge, p.max_edge);
  f(P::ThicknessFactor, p.thickness_factor);
  f(P::MaximumNormalChange, p.max_normal_change);
  f(P::RelaxIterations, p.relax_iterations);
  f(P::FinishAngle, p.finish_angle);
  f(P::Blocks, p.blocks);
  visit(p.wedge, f);
}

template <class F>
void visit(const RemeshParams& p, F&& f)
{
  using P = RemeshParams;
  f(P::TargetEdgeLength, p.target_edge);
  f(P::Adaptivity, p.adaptivity);
  f(P::MinimumEdgeLength, p.min_edge);
  f(P::MaximumEdgeLength, p.max_edge);
  f(P::NumberOfIterations, p.iterations);
}

template <class F>
void visit_electrodes_and_sizes(const TetrahedralizeParams& p, F&& f)
{
  using P = TetrahedralizeParams;
  for (double x : p.extra_points)
    f(P::ExtraPoints, x);
  for (const P::Electrode& e : p.electrodes)
  {
    for (double x : { e.x, e.y, e.z })
      f(P::ElectrodeCentre, x);
    f(P::ElectrodeRadius, e.radius);
    f(P::ElectrodeSize, e.size);
  }
  for (const auto& kv : p.size_per_material)
    f(P::MaterialSize, kv.second);
}

template <class F>
void visit(const TetrahedralizeParams& p, F&& f)
{
  using P = TetrahedralizeParams;
  f(P::RadiusEdgeRatio, p.radius_edge_ratio);
  f(P::MinDihedralAngle, p.min_dihedral);
  f(P::MaxVolume, p.max_volume);
  f(P::InteriorEdgeFactor, p.interior_edge_factor);
  f(P::LatticeSpacing, p.lattice_spacing);
  f(P::LatticeClearance, p.lattice_clearance);
  for (const auto& kv : p.max_volume_per_material)
    f(P::MaterialMaxVolume, kv.second);
  visit_electrodes_and_sizes(p, f);
  f(P::Gradation, p.gradation);
  f(P::TimeLimit, p.time_limit);
  f(P::MemoryLimitMB, double(p.memory_limit) / (1024.0 * 1024.0));
}

template <class F>
void visit(const ImproveParams& p, F&& f)
{
  using P = ImproveParams;
  f(P::Method, double(int(p.method)));
  f(P::NumberOfIterations, p.iterations);
  f(P::SurfaceNodesRange, double(int(p.surface_nodes)));
  f(P::CreaseAngle, p.crease_angle);
  f(P::Tolerance, p.tolerance);
  f(P::SurfaceEnvelope, p.surface_envelope);
  f(P::EnvelopeVolumeBudget, p.envelope_volume_budget);
}

template <class F>
void visit(const HexFromLabelsParams& p, F&& f)
{
  f(HexFromLabelsParams::ResampleFactor, p.resample);
}

template <class F>
void visit(const LayerInsertionParams& p, F&& f)
{
  using P = LayerInsertionParams;
  f(P::IntersectedSide, double(int(p.intersected)));
  f(P::Keep, double(int(p.keep)));
  f(P::Materials, double(int(p.materials)));
  f(P::Offset, p.offset);
  f(P::NumberOfIterations, p.iterations);
  f(P::TargetScaledJacobian, p.target_scaled_jacobian);
  f(P::Rings, p.rings);
}

template <class F>
void visit(const HexRefineParams& p, F&& f)
{
  f(HexRefineParams::NumberOfLevels, p.levels);
  f(HexRefineParams::Scheme, double(int(p.scheme)));
}

template <class F>
void visit(const TetRefineParams& p, F&& f)
{
  f(TetRefineParams::NumberOfLevels, p.levels);
  f(TetRefineParams::BisectionsPerLevel, p.bisections_per_level);
}

template <class F>
void visit(const FillHolesParams& p, F&& f)
{
  using P = FillHolesParams;
  f(P::MaximumHoleEdges, double(p.max_hole_edges));
  f(P::Density, p.density);
  f(P::Fairing, double(int(p.fairing)));
  f(P::FairIterations, p.fair_iterations);
}

template <class F>
void visit(const PhantomParams& p, F&& f)
{
  using P = PhantomParams;
  f(P::PhantomTypeRange, double(int(p.type)));
  for (int a = 0; a < 3; ++a)
    f(P::Dimensions, double(p.dims[size_t(a)]));
  for (int a = 0; a < 3; ++a)
    f(P::Spacing, p.spacing[size_t(a)]);
  for (int a = 0; a < 3; ++a)
    f(P::Origin, p.origin[size_t(a)]);
}

template <class F>
void visit(const EllipsoidParams& p, F&& f)
{
  using P = EllipsoidParams;
  for (double x : p.centre)
    f(P::Center, x);
  for (double r : p.radii)
    f(P::Radii, r);
  f(P::BumpAmplitude, p.amplitude);
  f(P::BumpFrequency, p.frequency);
  f(P::Subdivisions, p.subdivisions);
}

template <class F>
void visit(const SurfaceCheckParams& p, F&& f)
{
  f(SurfaceCheckParams::DegenerateAreaRatio, p.degenerate_area_ratio);
  f(SurfaceCheckParams::FoldAngle, p.fold_angle);
}

template <class F>
void visit(const ThicknessParams& p, F&& f)
{
  f(ThicknessParams::MaximumDistance, p.max_distance);
  f(ThicknessParams::FacingAngle, p.facing_angle);
}

template <class F>
void visit(const ExportOptions& o, F&& f)
{
  f(ExportOptions::MshVersion, o.msh_version);
}

// The recipe's own fields under BioMesh Labels To Tets' property names; the stages' validate()
// then check what the recipe does not name.
template <class F>
void visit(const TetPipelineParams& p, F&& f)
{
  using P = TetPipelineParams;
  f(P::ResampleFactor, p.resample);
  f(P::Extraction, double(int(p.extraction)));
  f(P::SquareFacesMode, double(int(p.square_faces)));
  f(P::NetsIterations, p.nets_iterations);
  f(P::Fair, double(int(p.fair)));
  f(P::FairIterations, p.fair_params.iterations);
  f(P::RemeshEdge, p.remesh_edge);
  f(P::RemeshMaxEdge, p.remesh_max_edge);
  f(P::RemeshAdaptivity, p.remesh_adaptivity);
  f(P::Decimate, double(int(p.decimate)));
  const DecimateParams& d = p.decimate_params;
  f(P::TargetReduction, d.target_reduction);
  f(P::DecimateMinimumAngle, d.min_angle);
  f(P::DecimateFinishAngle, d.finish_angle);
  f(P::DecimateBlocks, d.blocks);
  f(P::DecimateMaximumEdge, d.max_edge);
  f(P::DecimateThicknessFactor, d.thickness_factor);
  f(P::MinimumWedgeAngle, p.fair_params.wedge.material_deg);
  f(P::MinimumWedgeAngle, d.wedge.material_deg);
  f(P::RadiusEdgeRatio, p.tet.radius_edge_ratio);
  f(P::MinDihedralAngle, p.tet.min_dihedral);
  f(P::MaxVolume, p.tet.max_volume);
  f(P::KeepBoundary, double(int(p.keep_boundary)));
  f(P::InteriorEdgeFactor, p.interior_edge_factor);
  f(P::Blocks, p.blocks);
  f(P::LatticeSpacing, p.tet.lattice_spacing);
  f(P::LatticeClearance, p.tet.lattice_clearance);
  visit_electrodes_and_sizes(p.tet, f);
  f(P::Gradation, p.tet.gradation);
  f(P::TimeLimit, p.tet.time_limit);
  f(P::ImproveMethodRange, double(int(p.improve_params.method)));
  f(P::ImproveIterations, p.improve_params.iterations);
  f(P::CreaseAngle, p.improve_params.crease_angle);
  f(P::Envelope, p.envelope);
}

template <class Params>
std::vector<ParamRange> ranges_of(const Params& sample)
{
  std::vector<ParamRange> out;
  visit(sample, Collect{ out });
  return out;
}
} // namespace

void ResampleParams::validate() const
{
  visit(*this, Check{ kResample });
}

void StairStepParams::validate() const
{
  visit(*this, Check{ kStairStep });
}

void SurfaceNetsParams::validate() const
{
  visit(*this, Check{ kSurfaceNets });
}

void WedgeFloor::validate(const char* who) const
{
  visit(*this, Check{ who });
}

void FairParams::validate() const
{
  visit(*this, Check{ kFair });
  const double m = mu != 0 ? mu : taubin_mu(lambda, pass_band);
  if (!(m < -lambda))
    throw InvalidInputError(std::string(kFair) + ": Mu must be below -Lambda (" +
                            format_param(-lambda) + "), got " + format_param(m) +
                            (mu != 0 ? "" : " from the PassBand"));
}

void DecimateParams::validate() const
{
  visit(*this, Check{ kDecimate });
}

void RemeshParams::validate() const
{
  visit(*this, Check{ kRemesh });
  // The bounds as remesh() takes them: 0 means target/4 and target*4.
  const double lo = min_edge > 0 ? min_edge : 0.25 * target_edge;
  const double hi = max_edge > 0 ? max_edge : 4.0 * target_edge;
  if (!(lo <= hi))
    throw InvalidInputError(std::string(kRemesh) + ": the MinimumEdgeLength (" + format_param(lo) +
                            ") must not exceed the MaximumEdgeLength (" + format_param(hi) + ")");
}

void TetrahedralizeParams::validate() const
{
  visit(*this, Check{ kTetrahedralize });
}

void ImproveParams::validate() const
{
  visit(*this, Check{ kImprove });
}

void HexFromLabelsParams::validate() const
{
  visit(*this, Check{ kHexFromLabels });
}

void LayerInsertionParams::validate() const
{
  visit(*this, Check{ kLayers });
}

void HexRefineParams::validate() const
{
  visit(*this, Check{ kRefineHex });
}

void TetRefineParams::validate() const
{
  visit(*this, Check{ kRefineTet });
}

void FillHolesParams::validate() const
{
  visit(*this, Check{ kFillHoles });
}

void PhantomParams::validate() const
{
  visit(*this, Check{ kPhantom });
}

void EllipsoidParams::validate() const
{
  visit(*this, Check{ kEllipsoid });
  if (inside == outside)
    throw InvalidInputError(std::string(kEllipsoid) +
                            ": InsideLabel and OutsideLabel must differ, both are " +
                            std::to_string(inside));
}

void SurfaceCheckParams::validate() const
{
  visit(*this, Check{ kSurfaceCheck });
}

void ThicknessParams::validate() const
{
  visit(*this, Check{ kThickness });
}

void ExportOptions::validate() const
{
  visit(*this, Check{ kMeshWriter });
  if (std::find(std::begin(kMshVersions), std::end(kMshVersions), msh_version) ==
      std::end(kMshVersions))
    throw InvalidInputError(std::string(kMeshWriter) + ": MshVersion must be 2.2 or 4.1, got " +
                            format_param(msh_version));
}

void TetPipelineParams::validate() const
{
  visit(*this, Check{ kLabelsToTets });
  fair_params.validate();
  decimate_params.validate();
  tet.validate();
  improve_params.validate();
}

const std::vector<ParamTable>& param_tables()
{
  static const std::vector<ParamTable> tables = []
  {
    // Samples with one element in each list, so that the ranges of list entries are collected.
    TetrahedralizeParams tet;
    tet.extra_points = { 0, 0, 0 };
    tet.electrodes = { { 0, 0, 0, 1, 1 } };
    tet.size_per_material[1] = 1;
    tet.max_volume_per_material[1] = 1;
    TetPipelineParams pipeline;
    pipeline.tet = tet;
    std::vector<ParamRange> labelsToTets = ranges_of(pipeline);
    labelsToTets.push_back(kHistogramBins);
    return std::vector<ParamTable>{
      { kResample, ranges_of(ResampleParams()) },
      { kStairStep, ranges_of(StairStepParams()) },
      { kSurfaceNets, ranges_of(SurfaceNetsParams()) },
      { kFair, ranges_of(FairParams()) },
      { kDecimate, ranges_of(DecimateParams()) },
      { kRemesh, ranges_of(RemeshParams()) },
      { kTetrahedralize, ranges_of(tet) },
      { kImprove, ranges_of(ImproveParams()) },
      { kHexFromLabels, ranges_of(HexFromLabelsParams()) },
      { kHexGrid, { kHexCellSize } },
      { kLayers, ranges_of(LayerInsertionParams()) },
      { kRefineHex, ranges_of(HexRefineParams()) },
      { kRefineTet, ranges_of(TetRefineParams()) },
      { kFillHoles, ranges_of(FillHolesParams()) },
      { kEditSurface, { kMergeTolerance } },
      { kPhantom, ranges_of(PhantomParams()) },
      { kEllipsoid, ranges_of(EllipsoidParams()) },
      { kQuality, { kHistogramBins } },
      { kLabelsToTets, labelsToTets },
      { kSurfaceCheck, ranges_of(SurfaceCheckParams()) },
      { kThickness, ranges_of(ThicknessParams()) },
      { kMeshWriter, ranges_of(ExportOptions()) },
    };
  }();
  return tables;
}

const ParamRange* find_param_range(const std::string& who, const std::string& property)
{
  for (const ParamTable& t : param_tables())
    if (who == t.who)
      for (const ParamRange& r : t.ranges)
        if (property == r.name)
          return &r;
  return nullptr;
}
} // namespace biomesh
