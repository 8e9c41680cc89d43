// The server-manager XML documents every property, its defaults equal the C++ defaults and its
// domains are Core's ranges.
#include <gtest/gtest.h>

#include <vtkNew.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "param_ranges.h"
#include "surface_nets.h"
#include "vtkBioMeshDecimate.h"
#include "vtkBioMeshEditSurface.h"
#include "vtkBioMeshEllipsoidSource.h"
#include "vtkBioMeshFair.h"
#include "vtkBioMeshFillHoles.h"
#include "vtkBioMeshHexFromLabels.h"
#include "vtkBioMeshHexLayerInsertion.h"
#include "vtkBioMeshImproveMesh.h"
#include "vtkBioMeshLabelsToTets.h"
#include "vtkBioMeshPhantomSource.h"
#include "vtkBioMeshQuality.h"
#include "vtkBioMeshRefineHex.h"
#include "vtkBioMeshRefineTet.h"
#include "vtkBioMeshRemesh.h"
#include "vtkBioMeshStairStepSurface.h"
#include "vtkBioMeshSurfaceCheck.h"
#include "vtkBioMeshSurfaceNets.h"
#include "vtkBioMeshTetrahedralize.h"

#ifndef BIOMESH_XML_DIR
#error BIOMESH_XML_DIR must be defined
#endif

namespace
{
using Getter = std::function<std::vector<double>()>;

std::vector<double> parse_values(const char* s)
{
  std::vector<double> v;
  std::istringstream in(s ? s : "");
  double x;
  while (in >> x)
    v.push_back(x);
  return v;
}

struct ProxyCheck
{
  const char* file;
  const char* proxy;
  std::map<std::string, Getter> getters;
};

void check(const ProxyCheck& c)
{
  vtkNew<vtkXMLDataParser> parser;
  const std::string path = std::string(BIOMESH_XML_DIR) + "/" + c.file;
  parser->SetFileName(path.c_str());
  ASSERT_TRUE(parser->Parse()) << path;
  vtkXMLDataElement* root = parser->GetRootElement();
  vtkXMLDataElement* proxy = root->LookupElementWithName("SourceProxy");
  ASSERT_NE(proxy, nullptr);
  EXPECT_STREQ(proxy->GetAttribute("name"), c.proxy);
  bool inMenu = false;
  std::map<std::string, bool> seen;
  std::vector<std::string> grouped, declared;
  for (int i = 0; i < proxy->GetNumberOfNestedElements(); ++i)
  {
    vtkXMLDataElement* e = proxy->GetNestedElement(i);
    const std::string tag = e->GetName();
    if (tag == "Hints")
    {
      vtkXMLDataElement* m = e->FindNestedElementWithName("ShowInMenu");
      inMenu = m && std::string(m->GetAttribute("category")) == "BioMesh3D";
      continue;
    }
    if (tag == "PropertyGroup")
    {
      for (int k = 0; k < e->GetNumberOfNestedElements(); ++k)
        grouped.push_back(e->GetNestedElement(k)->GetAttribute("name"));
      continue;
    }
    if (tag.find("Property") == std::string::npos)
      continue;
    const std::string name = e->GetAttribute("name");
    declared.push_back(name);
    vtkXMLDataElement* doc = e->FindNestedElementWithName("Documentation");
    EXPECT_TRUE(doc && doc->GetCharacterData() && std::string(doc->GetCharacterData()).size() > 10)
      << c.proxy << "." << name << " is undocumented";
    if (tag == "InputProperty" || tag == "StringVectorProperty")
      continue;
    const char* def = e->GetAttribute("default_values");
    const char* repeat = e->GetAttribute("repeat_command");
    auto it = c.getters.find(name);
    ASSERT_NE(it, c.getters.end())
      << c.proxy << "." << name << " has no C++ counterpart in the test";
    seen[name] = true;
    if (repeat && std::string(repeat) == "1")
    {
      EXPECT_TRUE(it->second().empty()) << name << " starts empty";
      continue;
    }
    ASSERT_NE(def, nullptr) << c.proxy << "." << name << " has no default";
    EXPECT_EQ(parse_values(def), it->second()) << c.proxy << "." << name;
  }
  for (const std::string& g : grouped)
    EXPECT_NE(std::find(declared.begin(), declared.end(), g), declared.end())
      << c.proxy << ": the property group names '" << g << "', which is not a property";
  EXPECT_TRUE(inMenu) << c.proxy << " is not in the BioMesh3D menu";
  EXPECT_EQ(seen.size(), c.getters.size()) << "every checked property appears in the XML";
}
} // namespace

TEST(XmlDefaults, PhantomSource)
{
  vtkNew<vtkBioMeshPhantomSource> o;
  check({ "BioMeshPhantomSource.xml", "BioMeshPhantomSource",
    { { "PhantomType", [&] { return std::vector<double>{ double(o->GetPhantomType()) }; } },
      { "Dimensions",
        [&]
        {
          int* d = o->GetDimensions();
          return std::vector<double>{ double(d[0]), double(d[1]), double(d[2]) };
        } },
      { "Spacing",
        [&]
        {
          double* d = o->GetSpacing();
          return std::vector<double>{ d[0], d[1], d[2] };
        } },
      { "Origin",
        [&]
        {
          double* d = o->GetOrigin();
          return std::vector<double>{ d[0], d[1], d[2] };
        } },
      { "Seed", [&] { return std::vector<double>{ double(o->GetSeed()) }; } } } });
}

TEST(XmlDefaults, StairStepSurface)
{
  vtkNew<vtkBioMeshStairStepSurface> o;
  check({ "BioMeshStairStepSurface.xml", "BioMeshStairStepSurface",
    { { "BackgroundLabel", [&] { return std::vector<double>{ double(o->GetBackgroundLabel()) }; } },
      { "KeepLabels",
        [&] { return std::vector<double>(size_t(o->GetNumberOfKeepLabels()), 0.0); } },
      { "ResampleFactor", [&] { return std::vector<double>{ double(o->GetResampleFactor()) }; } },
      { "OutputTriangles", [&] { return std::vector<double>{ double(o->GetOutputTriangles()) }; } },
      { "SquareFaces", [&] { return std::vector<double>{ double(o->GetSquareFaces()) }; } } } });
}

TEST(XmlDefaults, SurfaceNets)
{
  vtkNew<vtkBioMeshSurfaceNets> o;
  auto one = [](double v) { return std::vector<double>{ v }; };
  check({ "BioMeshSurfaceNets.xml", "BioMeshSurfaceNets",
    { { "BackgroundLabel", [&] { return one(o->GetBackgroundLabel()); } },
      { "KeepLabels",
        [&] { return std::vector<double>(size_t(o->GetNumberOfKeepLabels()), 0.0); } },
      { "ResampleFactor", [&] { return one(o->GetResampleFactor()); } },
      { "NumberOfIterations", [&] { return one(o->GetNumberOfIterations()); } },
      { "RelaxationFactor", [&] { return one(o->GetRelaxationFactor()); } },
      { "Taubin", [&] { return one(o->GetTaubin()); } },
      { "Constraint", [&] { return one(o->GetConstraint()); } },
      { "SmoothCurves", [&] { return one(o->GetSmoothCurves()); } },
      { "OutputTriangles", [&] { return one(o->GetOutputTriangles()); } } } });
  // The core defaults agree with the filter's.
  const biomesh::SurfaceNetsParams p;
  EXPECT_EQ(p.iterations, o->GetNumberOfIterations());
  EXPECT_EQ(p.relaxation, o->GetRelaxationFactor());
  EXPECT_EQ(p.constraint, o->GetConstraint());
  EXPECT_EQ(p.taubin, o->GetTaubin());
}

TEST(XmlDefaults, Remesh)
{
  vtkNew<vtkBioMeshRemesh> o;
  auto one = [](double v) { return std::vector<double>{ v }; };
  check({ "BioMeshRemesh.xml", "BioMeshRemesh",
    { { "TargetEdgeLength", [&] { return one(o->GetTargetEdgeLength()); } },
      { "Adaptivity", [&] { return one(o->GetAdaptivity()); } },
      { "MinimumEdgeLength", [&] { return one(o->GetMinimumEdgeLength()); } },
      { "MaximumEdgeLength", [&] { return one(o->GetMaximumEdgeLength()); } },
      { "NumberOfIterations", [&] { return one(o->GetNumberOfIterations()); } },
      { "PinnedPoints", [&] { return std::vector<double>(); } } } });
}

TEST(XmlDefaults, Tetrahedralize)
{
  vtkNew<vtkBioMeshTetrahedralize> o;
  auto one = [](double v) { return std::vector<double>{ v }; };
  check({ "BioMeshTetrahedralize.xml", "BioMeshTetrahedralize",
    { { "RadiusEdgeRatio", [&] { return one(o->GetRadiusEdgeRatio()); } },
      { "MinDihedralAngle", [&] { return one(o->GetMinDihedralAngle()); } },
      { "MaxVolume", [&] { return one(o->GetMaxVolume()); } },
      { "MaterialMaxVolumes", [&] { return std::vector<double>(); } },
      { "InteriorEdgeFactor", [&] { return one(o->GetInteriorEdgeFactor()); } },
      { "InteriorLattice", [&] { return one(o->GetInteriorLattice()); } },
      { "LatticeSpacing", [&] { return one(o->GetLatticeSpacing()); } },
      { "LatticeClearance", [&] { return one(o->GetLatticeClearance()); } },
      { "KeepBoundary", [&] { return one(o->GetKeepBoundary()); } },
      { "BackgroundLabel", [&] { return one(o->GetBackgroundLabel()); } },
      { "ExtraPoints", [&] { return std::vector<double>(); } },
      { "Electrodes", [&] { return std::vector<double>(); } },
      { "MaterialSizes", [&] { return std::vector<double>(); } },
      { "Gradation", [&] { return one(o->GetGradation()); } },
      { "RunInChildProcess", [&] { return one(o->GetRunInChildProcess()); } },
      { "TimeLimit", [&] { return one(o->GetTimeLimit()); } },
      { "MemoryLimitMB", [&] { return one(o->GetMemoryLimitMB()); } } } });
}

TEST(XmlDefaults, LabelsToTets)
{
  // The one-click recipe: its C++ defaults come from biomesh::TetPipelineParams, the CLI's.
  vtkNew<vtkBioMeshLabelsToTets> o;
  auto one = [](double v) { return std::vector<double>{ v }; };
  auto none = [] { return std::vector<double>(); };
  check({ "BioMeshLabelsToTets.xml", "BioMeshLabelsToTets",
    { { "BackgroundLabel", [&] { return one(o->GetBackgroundLabel()); } }, { "KeepLabels", none },
      { "ResampleFactor", [&] { return one(o->GetResampleFactor()); } },
      { "Extraction", [&] { return one(o->GetExtraction()); } },
      { "NetsIterations", [&] { return one(o->GetNetsIterations()); } },
      { "SquareFaces", [&] { return one(o->GetSquareFaces()); } },
      { "Fair", [&] { return one(o->GetFair()); } },
      { "FairIterations", [&] { return one(o->GetFairIterations()); } },
      { "Remesh", [&] { return one(o->GetRemesh()); } },
      { "RemeshEdge", [&] { return one(o->GetRemeshEdge()); } },
      { "RemeshMaxEdge", [&] { return one(o->GetRemeshMaxEdge()); } },
      { "RemeshAdaptivity", [&] { return one(o->GetRemeshAdaptivity()); } },
      { "Decimate", [&] { return one(o->GetDecimate()); } },
      { "TargetReduction", [&] { return one(o->GetTargetReduction()); } },
      { "DecimateMinimumAngle", [&] { return one(o->GetDecimateMinimumAngle()); } },
      { "DecimateFinishAngle", [&] { return one(o->GetDecimateFinishAngle()); } },
      { "DecimateBlocks", [&] { return one(o->GetDecimateBlocks()); } },
      { "DecimateMaximumEdge", [&] { return one(o->GetDecimateMaximumEdge()); } },
      { "DecimateThicknessFactor", [&] { return one(o->GetDecimateThicknessFactor()); } },
      { "MinimumWedgeAngle", [&] { return one(o->GetMinimumWedgeAngle()); } },
      { "RadiusEdgeRatio", [&] { return one(o->GetRadiusEdgeRatio()); } },
      { "MinDihedralAngle", [&] { return one(o->GetMinDihedralAngle()); } },
      { "MaxVolume", [&] { return one(o->GetMaxVolume()); } },
      { "KeepBoundary", [&] { return one(o->GetKeepBoundary()); } },
      { "InteriorEdgeFactor", [&] { return one(o->GetInteriorEdgeFactor()); } },
      { "Blocks", [&] { return one(o->GetBlocks()); } },
      { "InteriorLattice", [&] { return one(o->GetInteriorLattice()); } },
      { "LatticeSpacing", [&] { return one(o->GetLatticeSpacing()); } },
      { "LatticeClearance", [&] { return one(o->GetLatticeClearance()); } },
      { "ExtraPoints", none }, { "Electrodes", none }, { "MaterialSizes", none },
      { "Gradation", [&] { return one(o->GetGradation()); } },
      { "TimeLimit", [&] { return one(o->GetTimeLimit()); } },
      { "LabelAgreement", [&] { return one(o->GetLabelAgreement()); } },
      { "Improve", [&] { return one(o->GetImprove()); } },
      { "ImproveMethod", [&] { return one(o->GetImproveMethod()); } },
      { "ImproveIterations", [&] { return one(o->GetImproveIterations()); } },
      { "SlideSurfaceNodes", [&] { return one(o->GetSlideSurfaceNodes()); } },
      { "CreaseAngle", [&] { return one(o->GetCreaseAngle()); } },
      { "Envelope", [&] { return one(o->GetEnvelope()); } },
      { "Fallback", [&] { return one(o->GetFallback()); } },
      { "QualityArrays", [&] { return one(o->GetQualityArrays()); } },
      { "HistogramBins", [&] { return one(o->GetHistogramBins()); } } } });
}

TEST(XmlDefaults, Quality)
{
  vtkNew<vtkBioMeshQuality> o;
  check({ "BioMeshQuality.xml", "BioMeshQuality",
    { { "HistogramBins",
      [&] { return std::vector<double>{ double(o->GetHistogramBins()) }; } } } });
}

TEST(XmlDefaults, Fair)
{
  vtkNew<vtkBioMeshFair> o;
  auto one = [](double v) { return std::vector<double>{ v }; };
  check({ "BioMeshFair.xml", "BioMeshFair",
    { { "NumberOfIterations", [&] { return one(o->GetNumberOfIterations()); } },
      { "Weighting", [&] { return one(o->GetWeighting()); } },
      { "Lambda", [&] { return one(o->GetLambda()); } },
      { "PassBand", [&] { return one(o->GetPassBand()); } },
      { "Mu", [&] { return one(o->GetMu()); } },
      { "SmoothCurves", [&] { return one(o->GetSmoothCurves()); } },
      { "PreventIntersections", [&] { return one(o->GetPreventIntersections()); } },
      { "PinnedPoints", [&] { return std::vector<double>(); } } } });
}

TEST(XmlDefaults, Decimate)
{
  vtkNew<vtkBioMeshDecimate> o;
  auto one = [](double v) { return std::vector<double>{ v }; };
  check({ "BioMeshDecimate.xml", "BioMeshDecimate",
    { { "TargetReduction", [&] { return one(o->GetTargetReduction()); } },
      { "MaximumError", [&] { return one(o->GetMaximumError()); } },
      { "MinimumAngle", [&] { return one(o->GetMinimumAngle()); } },
      { "FinishAngle", [&] { return one(o->GetFinishAngle()); } },
      { "Blocks", [&] { return one(o->GetBlocks()); } },
      { "MaximumEdge", [&] { return one(o->GetMaximumEdge()); } },
      { "ThicknessFactor", [&] { return one(o->GetThicknessFactor()); } },
      { "MaximumNormalChange", [&] { return one(o->GetMaximumNormalChange()); } },
      { "PreserveVolume", [&] { return one(o->GetPreserveVolume()); } },
      { "PreserveBoundary", [&] { return one(o->GetPreserveBoundary()); } },
      { "PreventIntersections", [&] { return one(o->GetPreventIntersections()); } },
      { "FlipEdges", [&] { return one(o->GetFlipEdges()); } },
      { "PinnedPoints", [&] { return std::vector<double>(); } } } });
}

TEST(XmlDefaults, SurfaceCheck)
{
  vtkNew<vtkBioMeshSurfaceCheck> o;
  check({ "BioMeshSurfaceCheck.xml", "BioMeshSurfaceCheck",
    { { "CheckIntersections",
      [&] { return std::vector<double>{ double(o->GetCheckIntersections()) }; } } } });
}

TEST(XmlDefaults, FillHolesEditImprove)
{
  auto one = [](double v) { return std::vector<double>{ v }; };
  vtkNew<vtkBioMeshFillHoles> f;
  check({ "BioMeshFillHoles.xml", "BioMeshFillHoles",
    { { "MaximumHoleEdges", [&] { return one(f->GetMaximumHoleEdges()); } },
      { "Refine", [&] { return one(f->GetRefine()); } },
      { "FairPatch", [&] { return one(f->GetFairPatch()); } } } });
  vtkNew<vtkBioMeshEditSurface> e;
  check({ "BioMeshEditSurface.xml", "BioMeshEditSurface",
    { { "DeleteCells", [&] { return std::vector<double>(); } },
      { "AddTriangles", [&] { return std::vector<double>(); } },
      { "MergePoints", [&] { return one(e->GetMergePoints()); } },
      { "MergeTolerance", [&] { return one(e->GetMergeTolerance()); } },
      { "RemoveDegenerate", [&] { return one(e->GetRemoveDegenerate()); } },
      { "Orient", [&] { return one(e->GetOrient()); } },
      { "RemoveUnusedPoints", [&] { return one(e->GetRemoveUnusedPoints()); } } } });
  vtkNew<vtkBioMeshImproveMesh> i;
  check({ "BioMeshImproveMesh.xml", "BioMeshImproveMesh",
    { { "Method", [&] { return one(i->GetMethod()); } },
      { "NumberOfIterations", [&] { return one(i->GetNumberOfIterations()); } },
      { "Topological", [&] { return one(i->GetTopological()); } },
      { "SurfaceNodes", [&] { return one(i->GetSurfaceNodes()); } },
      { "CreaseAngle", [&] { return one(i->GetCreaseAngle()); } },
      { "PinnedPoints", [&] { return std::vector<double>(); } },
      { "Materials", [&] { return std::vector<double>(); } } } });
}

TEST(XmlDefaults, HexFiltersAndEllipsoid)
{
  auto one = [](double v) { return std::vector<double>{ v }; };
  vtkNew<vtkBioMeshHexFromLabels> h;
  check({ "BioMeshHexFromLabels.xml", "BioMeshHexFromLabels",
    { { "ResampleFactor", [&] { return one(h->GetResampleFactor()); } },
      { "KeepLabels", [&] { return std::vector<double>(); } },
      { "BackgroundLabel", [&] { return one(h->GetBackgroundLabel()); } },
      { "IncludeBackground", [&] { return one(h->GetIncludeBackground()); } } } });
  vtkNew<vtkBioMeshHexLayerInsertion> l;
  check({ "BioMeshHexLayerInsertion.xml", "BioMeshHexLayerInsertion",
    { { "IntersectedSide", [&] { return one(l->GetIntersectedSide()); } },
      { "Keep", [&] { return one(l->GetKeep()); } },
      { "Materials", [&] { return one(l->GetMaterials()); } },
      { "Side1Label", [&] { return one(l->GetSide1Label()); } },
      { "Side2Label", [&] { return one(l->GetSide2Label()); } },
      { "Offset", [&] { return one(l->GetOffset()); } },
      { "Improve", [&] { return one(l->GetImprove()); } },
      { "NumberOfIterations", [&] { return one(l->GetNumberOfIterations()); } },
      { "Rings", [&] { return one(l->GetRings()); } },
      { "CheckIntersections", [&] { return one(l->GetCheckIntersections()); } } } });
  vtkNew<vtkBioMeshEllipsoidSource> e;
  check({ "BioMeshEllipsoidSource.xml", "BioMeshEllipsoidSource",
    { { "Center", [&] { return std::vector<double>(e->GetCenter(), e->GetCenter() + 3); } },
      { "Radii", [&] { return std::vector<double>(e->GetRadii(), e->GetRadii() + 3); } },
      { "BumpAmplitude", [&] { return one(e->GetBumpAmplitude()); } },
      { "BumpFrequency", [&] { return one(e->GetBumpFrequency()); } },
      { "Subdivisions", [&] { return one(e->GetSubdivisions()); } },
      { "InsideLabel", [&] { return one(e->GetInsideLabel()); } },
      { "OutsideLabel", [&] { return one(e->GetOutsideLabel()); } } } });
}

TEST(XmlDefaults, RefineFilters)
{
  auto one = [](double v) { return std::vector<double>{ v }; };
  auto none = [] { return std::vector<double>(); };
  vtkNew<vtkBioMeshRefineTet> t;
  check({ "BioMeshRefineTet.xml", "BioMeshRefineTet",
    { { "Materials", none }, { "Spheres", none },
      { "NumberOfLevels", [&] { return one(t->GetNumberOfLevels()); } } } });
  vtkNew<vtkBioMeshRefineHex> h;
  check({ "BioMeshRefineHex.xml", "BioMeshRefineHex",
    { { "Materials", none }, { "Spheres", none },
      { "NumberOfLevels", [&] { return one(h->GetNumberOfLevels()); } },
      { "Scheme", [&] { return one(h->GetScheme()); } },
      { "Smooth", [&] { return one(h->GetSmooth()); } } } });
}

// Every range and enumeration domain of every XML is Core's range for the same property
// (param_ranges.h): a finite end equals Core's end (an open end too: a domain cannot mark it
// open, so the slider's last value is refused with the range named), an end Core leaves open
// (no upper bound) may be a smaller slider bound or absent; an enumeration offers exactly the
// whole numbers of Core's range.
namespace
{
// The filter each proxy reports as ("Decimate: ..."): the name of its table of Core ranges.
const std::map<std::string, std::string> kProxyFilter = {
  { "BioMeshDecimate", "Decimate" },
  { "BioMeshEditSurface", "Edit surface" },
  { "BioMeshEllipsoidSource", "Ellipsoid source" },
  { "BioMeshFair", "Fair" },
  { "BioMeshFillHoles", "Fill holes" },
  { "BioMeshHexFromLabels", "Hex from labels" },
  { "BioMeshHexLayerInsertion", "Hex layer insertion" },
  { "BioMeshImproveMesh", "Improve mesh" },
  { "BioMeshLabelsToTets", "Labels to tets" },
  { "BioMeshPhantomSource", "Phantom" },
  { "BioMeshQuality", "Quality" },
  { "BioMeshRefineHex", "Refine hex" },
  { "BioMeshRefineTet", "Refine tet" },
  { "BioMeshRemesh", "Remesh" },
  { "BioMeshStairStepSurface", "Stair-step surface" },
  { "BioMeshSurfaceNets", "Surface nets" },
  { "BioMeshTetrahedralize", "Tetrahedralize" },
};

struct DomainCounts
{
  int ranges = 0, enumerations = 0;
};

void check_domains(vtkXMLDataElement* proxy, const std::string& file, DomainCounts& n)
{
  const std::string name = proxy->GetAttribute("name");
  for (int i = 0; i < proxy->GetNumberOfNestedElements(); ++i)
  {
    vtkXMLDataElement* e = proxy->GetNestedElement(i);
    if (std::string(e->GetName()).find("Property") == std::string::npos || !e->GetAttribute("name"))
      continue;
    const std::string property = e->GetAttribute("name");
    for (int k = 0; k < e->GetNumberOfNestedElements(); ++k)
    {
      vtkXMLDataElement* d = e->GetNestedElement(k);
      const std::string tag = d->GetName();
      const bool range = tag == "DoubleRangeDomain" || tag == "IntRangeDomain";
      if (!range && tag != "EnumerationDomain")
        continue;
      SCOPED_TRACE(file + ": " + name + "." + property);
      const auto filter = kProxyFilter.find(name);
      ASSERT_NE(filter, kProxyFilter.end()) << "a proxy with domains but no Core range table";
      const biomesh::ParamRange* r = biomesh::find_param_range(filter->second, property);
      ASSERT_NE(r, nullptr) << "the domain has no Core range (" << filter->second << " " << property
                            << ")";
      const double lowest = r->zero_too && r->lo > 0 ? 0.0 : r->lo; // the least value accepted
      if (range)
      {
        ++n.ranges;
        const std::vector<double> lo = parse_values(d->GetAttribute("min"));
        const std::vector<double> hi = parse_values(d->GetAttribute("max"));
        if (std::isfinite(r->lo))
        {
          EXPECT_FALSE(lo.empty()) << "no min; Core's range is " << r->text();
          for (double v : lo)
            EXPECT_EQ(v, lowest) << "min; Core's range is " << r->text();
        }
        if (std::isfinite(r->hi))
        {
          EXPECT_FALSE(hi.empty()) << "no max; Core's range is " << r->text();
          for (double v : hi)
            EXPECT_EQ(v, r->hi) << "max; Core's range is " << r->text();
        }
        else
          for (double v : hi)
            EXPECT_TRUE(r->contains(v)) << "the slider bound " << v << " is refused: " << r->text();
      }
      else
      {
        ++n.enumerations;
        std::vector<double> values;
        for (int j = 0; j < d->GetNumberOfNestedElements(); ++j)
          if (const char* v = d->GetNestedElement(j)->GetAttribute("value"))
            values.push_back(std::stod(v));
        std::sort(values.begin(), values.end());
        ASSERT_FALSE(values.empty());
        EXPECT_EQ(values.front(), lowest) << r->text();
        EXPECT_EQ(values.back(), r->hi) << r->text();
        EXPECT_EQ(double(values.size()), r->hi - lowest + 1) << "every value of " << r->text();
      }
    }
  }
}
} // namespace

TEST(XmlRanges, EveryDomainIsCoresRange)
{
  DomainCounts n;
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(BIOMESH_XML_DIR))
  {
    if (entry.path().extension() != ".xml")
      continue;
    ++files;
    vtkNew<vtkXMLDataParser> parser;
    parser->SetFileName(entry.path().string().c_str());
    ASSERT_TRUE(parser->Parse()) << entry.path();
    vtkXMLDataElement* root = parser->GetRootElement();
    for (int g = 0; g < root->GetNumberOfNestedElements(); ++g)
    {
      vtkXMLDataElement* group = root->GetNestedElement(g);
      for (int p = 0; p < group->GetNumberOfNestedElements(); ++p)
        check_domains(group->GetNestedElement(p), entry.path().filename().string(), n);
    }
  }
  EXPECT_GE(files, 24);
  EXPECT_GE(n.ranges, 60) << "domains went missing or the XML layout changed";
  EXPECT_GE(n.enumerations, 12);
}
