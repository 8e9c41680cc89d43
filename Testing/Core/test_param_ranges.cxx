// ParamRange: which values a range holds (its ends open or closed, 0 besides, never NaN or an
// infinity), how it states itself, and the refusal check_range() throws; every parameter
// struct's validate() and the tables of ranges.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <string>

#include "decimate.h"
#include "ellipsoid.h"
#include "errors.h"
#include "fair.h"
#include "fill_holes.h"
#include "hex_from_labels.h"
#include "hex_layer_insertion.h"
#include "hex_refine.h"
#include "improve_mesh.h"
#include "mesh_export.h"
#include "param_ranges.h"
#include "phantom.h"
#include "quality.h"
#include "remesh.h"
#include "stair_step_surface.h"
#include "surface_check.h"
#include "surface_edit.h"
#include "surface_nets.h"
#include "surface_thickness.h"
#include "tet_pipeline.h"
#include "tet_refine.h"
#include "tetrahedralize.h"

using namespace biomesh;

namespace
{
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();
} // namespace

TEST(ParamRange, EndsOpenOrClosed)
{
  const ParamRange c = ranges::closed("C", 0, 1), co = ranges::closed_open("CO", 0, 60),
                   oc = ranges::open_closed("OC", 1, 10), o = ranges::open("O", -0.9, 0.9);
  EXPECT_TRUE(c.contains(0) && c.contains(1) && c.contains(0.5));
  EXPECT_FALSE(c.contains(-1e-12) || c.contains(1 + 1e-12));
  EXPECT_TRUE(co.contains(0) && co.contains(59.999));
  EXPECT_FALSE(co.contains(60));
  EXPECT_FALSE(oc.contains(1));
  EXPECT_TRUE(oc.contains(1.0000001) && oc.contains(10));
  EXPECT_FALSE(o.contains(-0.9) || o.contains(0.9));
  EXPECT_TRUE(o.contains(-0.89) && o.contains(0.89));
  const ParamRange ge = ranges::at_least("GE", 0), gt = ranges::above("GT", 0),
                   le = ranges::at_most("LE", 1000), any = ranges::finite("F");
  EXPECT_TRUE(ge.contains(0) && ge.contains(1e300));
  EXPECT_FALSE(ge.contains(-1e-300));
  EXPECT_FALSE(gt.contains(0));
  EXPECT_TRUE(gt.contains(1e-300));
  EXPECT_TRUE(le.contains(-5) && le.contains(1000));
  EXPECT_FALSE(le.contains(1000.5));
  EXPECT_TRUE(any.contains(-1e300) && any.contains(0));
}

TEST(ParamRange, NaNAndInfinitiesLieInNoRange)
{
  for (const ParamRange& r : { ranges::closed("C", 0, 1), ranges::at_least("GE", 0),
         ranges::at_most("LE", 1), ranges::finite("F"), ranges::at_least("Z", 1).or_zero() })
  {
    SCOPED_TRACE(r.name);
    EXPECT_FALSE(r.contains(kNaN));
    EXPECT_FALSE(r.contains(kInf));
    EXPECT_FALSE(r.contains(-kInf));
  }
}

TEST(ParamRange, ZeroBesidesTheInterval)
{
  const ParamRange edge = ranges::at_least("MaximumEdge", 1).or_zero();
  EXPECT_TRUE(edge.contains(0) && edge.contains(1) && edge.contains(7));
  EXPECT_FALSE(edge.contains(0.5) || edge.contains(-1));
  const ParamRange thick = ranges::closed("ThicknessFactor", 0.5, 1e6).or_zero();
  EXPECT_TRUE(thick.contains(0) && thick.contains(0.5) && thick.contains(1e6));
  EXPECT_FALSE(thick.contains(0.3) || thick.contains(2e6));
  EXPECT_FALSE(ranges::at_least("A", 1).contains(0)) << "or_zero() returns a copy";
}

TEST(ParamRange, Text)
{
  EXPECT_EQ(ranges::closed("", 0, 100).text(), "[0, 100]");
  EXPECT_EQ(ranges::closed_open("", 0, 60).text(), "[0, 60)");
  EXPECT_EQ(ranges::open_closed("", 1, 10).text(), "(1, 10]");
  EXPECT_EQ(ranges::open("", -0.9, 0.9).text(), "(-0.9, 0.9)");
  EXPECT_EQ(ranges::at_least("", 0).text(), ">= 0");
  EXPECT_EQ(ranges::above("", 0).text(), "> 0");
  EXPECT_EQ(ranges::at_most("", 1000).text(), "<= 1000");
  EXPECT_EQ(ranges::finite("").text(), "finite");
  EXPECT_EQ(ranges::at_least("", 1).or_zero().text(), "0 or >= 1");
  EXPECT_EQ(ranges::closed("", 0.5, 1e6).or_zero().text(), "0 or in [0.5, 1e6]");
  EXPECT_EQ(ranges::closed("", 1e-12, 0.001).text(), "[1e-12, 0.001]");
  EXPECT_EQ(ranges::closed("", 0.05, 100000).text(), "[0.05, 100000]");
}

TEST(ParamRange, CheckRangeNamesTheFilterThePropertyTheRangeAndTheValue)
{
  constexpr ParamRange angle = ranges::closed_open("MinimumAngle", 0, 60);
  EXPECT_NO_THROW(check_range("Decimate", angle, 15));
  try
  {
    check_range("Decimate", angle, 75);
    FAIL() << "75 was accepted";
  }
  catch (const InvalidInputError& e)
  {
    EXPECT_STREQ(e.what(), "Decimate: MinimumAngle must be in [0, 60), got 75");
  }
  try
  {
    check_range("Edit surface", ranges::at_least("MergeTolerance", 0), kNaN);
    FAIL() << "NaN was accepted";
  }
  catch (const InvalidInputError& e)
  {
    EXPECT_STREQ(e.what(), "Edit surface: MergeTolerance must be >= 0, got nan");
  }
  EXPECT_EQ(ranges::closed("ThicknessFactor", 0.5, 1e6).or_zero().refusal(0.3),
    "must be 0 or in [0.5, 1e6], got 0.3");
}

TEST(ParamRange, NamedKeepsTheBounds)
{
  constexpr ParamRange a = ranges::closed_open("MinimumAngle", 0, 60);
  constexpr ParamRange b = a.named("DecimateMinimumAngle");
  static_assert(b.lo == a.lo && b.hi == a.hi && b.hi_open, "the same bounds");
  EXPECT_STREQ(b.name, "DecimateMinimumAngle");
  EXPECT_STREQ(a.name, "MinimumAngle");
}

TEST(ParamRange, FormatParamReadsBackExactly)
{
  EXPECT_EQ(format_param(0.1), "0.1");
  EXPECT_EQ(format_param(75), "75");
  EXPECT_EQ(format_param(1e6), "1e6");
  EXPECT_EQ(format_param(1e-7), "1e-7");
  EXPECT_EQ(format_param(-2.5), "-2.5");
  EXPECT_EQ(format_param(kNaN), "nan");
  EXPECT_EQ(format_param(-kInf), "-inf");
  // Just below a bound prints as just below it, not rounded onto it.
  const double below = std::nextafter(60.0, 0.0);
  EXPECT_EQ(std::strtod(format_param(below).c_str(), nullptr), below);
  EXPECT_NE(format_param(below), "60");
}

// Every parameter struct's validate(): its defaults pass, a value out of range is refused with
// the filter, the property and the range named (never clamped), NaN too.
namespace
{
template <class P>
void expect_refusal(const P& p, const std::string& message)
{
  try
  {
    p.validate();
    ADD_FAILURE() << "accepted; expected: " << message;
  }
  catch (const InvalidInputError& e)
  {
    EXPECT_EQ(std::string(e.what()), message);
  }
}

RemeshParams remesh_params()
{
  RemeshParams p;
  p.target_edge = 2; // required
  return p;
}
} // namespace

TEST(Validate, DefaultsAreInRange)
{
  EXPECT_NO_THROW(ResampleParams().validate());
  EXPECT_NO_THROW(StairStepParams().validate());
  EXPECT_NO_THROW(SurfaceNetsParams().validate());
  EXPECT_NO_THROW(FairParams().validate());
  EXPECT_NO_THROW(DecimateParams().validate());
  EXPECT_NO_THROW(remesh_params().validate());
  EXPECT_NO_THROW(TetrahedralizeParams().validate());
  EXPECT_NO_THROW(ImproveParams().validate());
  EXPECT_NO_THROW(HexFromLabelsParams().validate());
  EXPECT_NO_THROW(LayerInsertionParams().validate());
  EXPECT_NO_THROW(HexRefineParams().validate());
  EXPECT_NO_THROW(TetRefineParams().validate());
  EXPECT_NO_THROW(FillHolesParams().validate());
  EXPECT_NO_THROW(PhantomParams().validate());
  EXPECT_NO_THROW(EllipsoidParams().validate());
  EXPECT_NO_THROW(TetPipelineParams().validate());
  EXPECT_NO_THROW(SurfaceCheckParams().validate());
  EXPECT_NO_THROW(ThicknessParams().validate());
  EXPECT_NO_THROW(ExportOptions().validate());
  EXPECT_THROW(RemeshParams().validate(), InvalidInputError) << "the target edge is required";
}

TEST(Validate, SurfaceStages)
{
  ResampleParams rs;
  rs.factor = 65;
  expect_refusal(rs, "Resample: ResampleFactor must be in [1, 64], got 65");
  StairStepParams ss;
  ss.resample = 0;
  expect_refusal(ss, "Stair-step surface: ResampleFactor must be in [1, 64], got 0");
  SurfaceNetsParams sn;
  sn.relaxation = 0;
  expect_refusal(sn, "Surface nets: RelaxationFactor must be in (0, 1], got 0");
  sn = {};
  sn.iterations = 100001;
  expect_refusal(sn, "Surface nets: NumberOfIterations must be in [0, 100000], got 100001");
  sn = {};
  sn.constraint = std::nan("");
  expect_refusal(sn, "Surface nets: Constraint must be in [0, 0.5], got nan");
}

TEST(Validate, FairAndDecimate)
{
  FairParams f;
  f.lambda = 1.5;
  expect_refusal(f, "Fair: Lambda must be in (0, 1), got 1.5");
  f = {};
  f.weighting = static_cast<FairWeighting>(2);
  expect_refusal(f, "Fair: Weighting must be in [0, 1], got 2");
  f = {};
  f.iterations = -1;
  expect_refusal(f, "Fair: NumberOfIterations must be >= 0, got -1");
  f = {};
  f.mu = 0.3;
  expect_refusal(f, "Fair: Mu must be below -Lambda (-0.5), got 0.3");
  f = {};
  f.wedge.material_deg = 120;
  expect_refusal(f, "Fair: MinimumWedgeAngle must be in [0, 120), got 120");
  DecimateParams d;
  d.min_angle = 75;
  expect_refusal(d, "Decimate: MinimumAngle must be in [0, 60), got 75");
  d = {};
  d.max_edge = 0.5;
  expect_refusal(d, "Decimate: MaximumEdge must be 0 or >= 1, got 0.5");
  d.max_edge = 0;
  EXPECT_NO_THROW(d.validate()) << "0: no bound";
  d.thickness_factor = 0.3;
  expect_refusal(d, "Decimate: ThicknessFactor must be 0 or in [0.5, 1e6], got 0.3");
  d = {};
  d.max_normal_change = 0;
  expect_refusal(d, "Decimate: MaximumNormalChange must be in (0, 180], got 0");
  d = {};
  d.target_reduction = std::nan("");
  expect_refusal(d, "Decimate: TargetReduction must be in [0, 1), got nan");
}

TEST(Validate, Remesh)
{
  RemeshParams r = remesh_params();
  r.iterations = 1001;
  expect_refusal(r, "Remesh: NumberOfIterations must be in [0, 1000], got 1001");
  r = remesh_params();
  r.adaptivity = 11;
  expect_refusal(r, "Remesh: Adaptivity must be in [0, 10], got 11");
  r = remesh_params();
  r.min_edge = 5;
  r.max_edge = 3;
  expect_refusal(r, "Remesh: the MinimumEdgeLength (5) must not exceed the MaximumEdgeLength (3)");
  r.max_edge = 0; // 4 x the target: 8
  EXPECT_NO_THROW(r.validate());
}

TEST(Validate, TetrahedralizeAndImprove)
{
  TetrahedralizeParams t;
  t.min_dihedral = 70;
  expect_refusal(t, "Tetrahedralize: MinDihedralAngle must be in [0, 70), got 70");
  t = {};
  t.gradation = 1;
  expect_refusal(t, "Tetrahedralize: Gradation must be in (1, 10], got 1");
  t = {};
  t.electrodes = { { 0, 0, 0, -1, 1 } };
  expect_refusal(t, "Tetrahedralize: ElectrodeRadius must be > 0, got -1");
  t = {};
  t.size_per_material[2] = 0;
  expect_refusal(t, "Tetrahedralize: MaterialSize must be > 0, got 0");
  t = {};
  t.memory_limit = -1024 * 1024;
  expect_refusal(t, "Tetrahedralize: MemoryLimitMB must be >= 0, got -1");
  t = {};
  t.extra_points = { 0, std::nan(""), 0 };
  expect_refusal(t, "Tetrahedralize: ExtraPoints must be finite, got nan");
  ImproveParams i;
  i.crease_angle = 100;
  expect_refusal(i, "Improve mesh: CreaseAngle must be in [0, 90], got 100");
  i = {};
  i.method = static_cast<ImproveMethod>(7);
  expect_refusal(i, "Improve mesh: Method must be in [0, 4], got 7");
  i = {};
  i.surface_envelope = -1;
  expect_refusal(i, "Improve mesh: SurfaceEnvelope must be >= 0, got -1");
}

TEST(Validate, HexesAndRefinement)
{
  HexFromLabelsParams h;
  h.resample = 0;
  expect_refusal(h, "Hex from labels: ResampleFactor must be in [1, 64], got 0");
  LayerInsertionParams l;
  l.offset = 0.5;
  expect_refusal(l, "Hex layer insertion: Offset must be in (0, 0.5), got 0.5");
  l = {};
  l.rings = 21;
  expect_refusal(l, "Hex layer insertion: Rings must be in [0, 20], got 21");
  l = {};
  l.intersected = static_cast<HexSide>(0);
  expect_refusal(l, "Hex layer insertion: IntersectedSide must be in [1, 2], got 0");
  HexRefineParams hr;
  hr.levels = 5;
  expect_refusal(hr, "Refine hex: NumberOfLevels must be in [0, 4], got 5");
  hr = {};
  hr.scheme = static_cast<HexRefineScheme>(3);
  expect_refusal(hr, "Refine hex: Scheme must be in [0, 2], got 3");
  TetRefineParams tr;
  tr.levels = 9;
  expect_refusal(tr, "Refine tet: NumberOfLevels must be in [0, 8], got 9");
  tr = {};
  tr.bisections_per_level = 4;
  expect_refusal(tr, "Refine tet: BisectionsPerLevel must be in [0, 3], got 4");
}

TEST(Validate, FillHolesPhantomEllipsoid)
{
  FillHolesParams f;
  f.max_hole_edges = 2;
  expect_refusal(f, "Fill holes: MaximumHoleEdges must be in [3, 100000], got 2");
  f = {};
  f.density = 0;
  expect_refusal(f, "Fill holes: Density must be > 0, got 0");
  PhantomParams p;
  p.type = static_cast<PhantomType>(99);
  expect_refusal(p, "Phantom: PhantomType must be in [0, 10], got 99");
  p = {};
  p.spacing = { 1, -1, 1 };
  expect_refusal(p, "Phantom: Spacing must be > 0, got -1");
  p = {};
  p.dims = { 64, 0, 64 };
  expect_refusal(p, "Phantom: Dimensions must be in [1, 100000], got 0");
  EllipsoidParams e;
  e.subdivisions = 9;
  expect_refusal(e, "Ellipsoid source: Subdivisions must be in [0, 8], got 9");
  e = {};
  e.amplitude = 0.9;
  expect_refusal(e, "Ellipsoid source: BumpAmplitude must be in (-0.9, 0.9), got 0.9");
  e = {};
  e.radii = { 1, 0, 1 };
  expect_refusal(e, "Ellipsoid source: Radii must be > 0, got 0");
  e = {};
  e.outside = e.inside;
  expect_refusal(e, "Ellipsoid source: InsideLabel and OutsideLabel must differ, both are 1");
}

TEST(Validate, SurfaceCheckThicknessExport)
{
  SurfaceCheckParams c;
  c.fold_angle = 120;
  expect_refusal(c, "Surface check: FoldAngle must be in [0, 120), got 120");
  c = {};
  c.degenerate_area_ratio = -1e-12;
  expect_refusal(c, "Surface check: DegenerateAreaRatio must be in [0, 1), got -1e-12");
  ThicknessParams t;
  t.max_distance = 0;
  expect_refusal(t, "Surface thickness: MaximumDistance must be > 0, got 0");
  t = {};
  t.facing_angle = 95;
  expect_refusal(t, "Surface thickness: FacingAngle must be in [0, 90], got 95");
  ExportOptions o;
  o.msh_version = 5;
  expect_refusal(o, "Mesh writer: MshVersion must be in [2.2, 4.1], got 5");
  o.msh_version = 3;
  expect_refusal(o, "Mesh writer: MshVersion must be 2.2 or 4.1, got 3");
  o.msh_version = 2.2;
  EXPECT_NO_THROW(o.validate());
}

TEST(Validate, TheRecipeNamesItsPropertiesThenRunsTheStages)
{
  TetPipelineParams p;
  p.decimate_params.min_angle = 75;
  expect_refusal(p, "Labels to tets: DecimateMinimumAngle must be in [0, 60), got 75");
  p = {};
  p.nets_iterations = -1;
  expect_refusal(p, "Labels to tets: NetsIterations must be in [0, 100000], got -1");
  p = {};
  p.interior_edge_factor = -1; // the recipe's choice
  EXPECT_NO_THROW(p.validate());
  p.interior_edge_factor = 5000;
  expect_refusal(p, "Labels to tets: InteriorEdgeFactor must be <= 1000, got 5000");
  p = {};
  p.fair = static_cast<Toggle>(2);
  expect_refusal(p, "Labels to tets: Fair must be in [-1, 1], got 2");
  p = {};
  p.envelope = 0.6;
  expect_refusal(p, "Labels to tets: Envelope must be in [0, 0.5], got 0.6");
  p = {};
  p.tet.electrodes = { { 1, 2, 3, 1, -1 } };
  expect_refusal(p, "Labels to tets: ElectrodeSize must be > 0, got -1");
  // Stage parameters the recipe does not name: the stage's own validate().
  p = {};
  p.decimate_params.max_normal_change = 200;
  expect_refusal(p, "Decimate: MaximumNormalChange must be in (0, 180], got 200");
  p = {};
  p.fair_params.lambda = 0;
  expect_refusal(p, "Fair: Lambda must be in (0, 1), got 0");
  p = {};
  p.tet.interior_edge_factor = -2;
  expect_refusal(p, "Tetrahedralize: InteriorEdgeFactor must be in [0, 1000], got -2");
  p = {};
  p.improve_params.envelope_volume_budget = 2;
  expect_refusal(p, "Improve mesh: EnvelopeVolumeBudget must be in [0, 1], got 2");
}

TEST(ParamTables, EveryFilterNamesEachRangeOnce)
{
  for (const ParamTable& t : param_tables())
  {
    SCOPED_TRACE(t.who);
    EXPECT_FALSE(t.ranges.empty());
    for (size_t i = 0; i < t.ranges.size(); ++i)
    {
      EXPECT_GT(std::string(t.ranges[i].name).size(), 1u);
      for (size_t j = 0; j < i; ++j)
        EXPECT_STRNE(t.ranges[i].name, t.ranges[j].name);
    }
  }
  const ParamRange* a = find_param_range("Decimate", "MinimumAngle");
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->text(), "[0, 60)");
  // The recipe exposes the stages' ranges under its own names, with the stages' bounds.
  const ParamRange* b = find_param_range("Labels to tets", "DecimateMinimumAngle");
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(b->text(), a->text());
  ASSERT_NE(find_param_range("Labels to tets", "HistogramBins"), nullptr);
  ASSERT_NE(find_param_range("Tetrahedralize", "ElectrodeRadius"), nullptr);
  EXPECT_EQ(find_param_range("Decimate", "NoSuchProperty"), nullptr);
  EXPECT_EQ(find_param_range("NoSuchFilter", "MinimumAngle"), nullptr);
}

// The Core entry points run validate() first: plain C++ callers get the same refusal as the
// filters and the command line, before the input is looked at (the inputs here are empty).
TEST(Validate, EntryPointsRefuseBeforeReadingTheirInput)
{
  auto refused = [](const char* what, const std::function<void()>& f, const std::string& message)
  {
    SCOPED_TRACE(what);
    try
    {
      f();
      ADD_FAILURE() << "accepted";
    }
    catch (const InvalidInputError& e)
    {
      EXPECT_EQ(std::string(e.what()), message);
    }
  };
  const SurfaceMesh none;
  const VolumeMesh noCells;
  const LabelVolume noLabels;
  FairParams f;
  f.lambda = 1;
  refused(
    "fair", [&] { fair(none, f); }, "Fair: Lambda must be in (0, 1), got 1");
  DecimateParams d;
  d.finish_angle = 60;
  refused(
    "decimate", [&] { decimate(none, d); }, "Decimate: FinishAngle must be in [0, 60), got 60");
  RemeshParams r;
  refused(
    "remesh", [&] { remesh(none, r); }, "Remesh: TargetEdgeLength must be > 0, got 0");
  SurfaceNetsParams n;
  n.constraint = 0.6;
  refused(
    "surface nets", [&] { surface_nets(noLabels, n); },
    "Surface nets: Constraint must be in [0, 0.5], got 0.6");
  StairStepParams ss;
  ss.resample = 65;
  refused(
    "stair-step", [&] { stair_step_surface(noLabels, ss); },
    "Stair-step surface: ResampleFactor must be in [1, 64], got 65");
  ResampleParams rs;
  rs.factor = 0;
  refused(
    "resample", [&] { resample_majority(noLabels, rs); },
    "Resample: ResampleFactor must be in [1, 64], got 0");
  TetrahedralizeParams t;
  t.radius_edge_ratio = -1;
  refused(
    "tetrahedralize", [&] { tetrahedralize(none, t); },
    "Tetrahedralize: RadiusEdgeRatio must be in [0, 100], got -1");
  ImproveParams i;
  i.iterations = -1;
  refused(
    "improve", [&] { improve_mesh(noCells, i); },
    "Improve mesh: NumberOfIterations must be >= 0, got -1");
  HexFromLabelsParams h;
  h.resample = 0;
  refused(
    "hex from labels", [&] { hex_from_labels(noLabels, h); },
    "Hex from labels: ResampleFactor must be in [1, 64], got 0");
  refused(
    "hex grid",
    [&] {
      regular_hex_grid({ 0, 0, 0 }, { 1, 1, 1 }, -1);
    },
    "Hex grid: CellSize must be > 0, got -1");
  LayerInsertionParams l;
  l.keep = static_cast<KeepSides>(3);
  refused(
    "layers", [&] { insert_hex_layers(noCells, none, l); },
    "Hex layer insertion: Keep must be in [0, 2], got 3");
  HexRefineParams hr;
  hr.levels = -1;
  refused(
    "refine hexes", [&] { refine_hexes(noCells, hr); },
    "Refine hex: NumberOfLevels must be in [0, 4], got -1");
  TetRefineParams tr;
  tr.levels = 9;
  refused(
    "refine tets", [&] { refine_tets(noCells, tr); },
    "Refine tet: NumberOfLevels must be in [0, 8], got 9");
  FillHolesParams fh;
  fh.fair_iterations = -1;
  refused(
    "fill holes", [&] { fill_holes(none, fh); }, "Fill holes: FairIterations must be >= 0, got -1");
  SurfaceCheckParams sc;
  sc.fold_angle = -1;
  refused(
    "surface check", [&] { check_surface(none, sc); },
    "Surface check: FoldAngle must be in [0, 120), got -1");
  ThicknessParams th;
  th.facing_angle = 91;
  refused(
    "thickness", [&] { face_thickness(none, th); },
    "Surface thickness: FacingAngle must be in [0, 90], got 91");
  ExportOptions eo;
  eo.msh_version = 4;
  for (const auto& write : { write_gmsh, write_abaqus, write_medit, write_tetgen, write_exodus })
    refused(
      "writers", [&] { write(noCells, "unwritten.msh", eo); },
      "Mesh writer: MshVersion must be 2.2 or 4.1, got 4");
  refused(
    "merge", [&] { merge_duplicate_points(none, -1); },
    "Edit surface: MergeTolerance must be >= 0, got -1");
  PhantomParams ph;
  ph.origin = { 0, std::nan(""), 0 };
  refused(
    "phantom", [&] { make_phantom(ph); }, "Phantom: Origin must be finite, got nan");
  refused(
    "ellipsoid",
    [&] {
      bumpy_ellipsoid({ 0, 0, 0 }, { 1, 1, 1 }, 0, 3, 4, 2, 2);
    },
    "Ellipsoid source: InsideLabel and OutsideLabel must differ, both are 2");
  refused(
    "histogram", [&] { histogram({ 0.5 }, 0, 0, 1); },
    "Quality: HistogramBins must be in [1, 10000], got 0");
  TetPipelineParams p;
  p.envelope = -0.1;
  refused(
    "surface from labels", [&] { surface_from_labels(view_of(noLabels), p); },
    "Labels to tets: Envelope must be in [0, 0.5], got -0.1");
}
