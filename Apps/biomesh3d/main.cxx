// biomesh3d: the BioMesh3D pipeline from the command line.
//
//   biomesh3d tet INPUT -o OUT.vtu [--resample F] [--report REPORT.json] ...
//   biomesh3d surface INPUT -o OUT.vtp [--resample F] ...
//   biomesh3d quality MESH.vtu [--report REPORT.json]
//   biomesh3d phantom NAME -o OUT.nrrd [--dims NXxNYxNZ] [--spacing SXxSYxSZ]
//
// INPUT is a label volume file (.nrrd .nhdr .nii .nii.gz .mha .mhd .vti .inr .inr.gz) or a phantom
// spec (phantom:torso, phantom:spheres, phantom:liver, phantom:thin, ..., optionally
// :DIMS[:SPACING]).
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkIntArray.h>
#include <vtkLogger.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSMPTools.h>
#include <vtkSmartPointer.h>
#include <vtkTable.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkVariant.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <sys/resource.h>
#include <unistd.h>

#include "biomesh_io.h"
#include "hex_from_labels.h"
#include "json_writer.h"
#include "label_volume.h"
#include "memory_budget.h"
#include "mesh_agreement.h"
#include "phantom.h"
#include "surface_topology.h"
#include "tet_pipeline.h"
#include "union_find.h"
#include "vtkBioMeshConvert.h"
#include "vtkBioMeshDecimate.h"
#include "vtkBioMeshFair.h"
#include "vtkBioMeshHexFromLabels.h"
#include "vtkBioMeshHexLayerInsertion.h"
#include "vtkBioMeshImproveMesh.h"
#include "vtkBioMeshLabelsToTets.h"
#include "vtkBioMeshMeshWriter.h"
#include "vtkBioMeshPhantomSource.h"
#include "vtkBioMeshQuality.h"
#include "vtkBioMeshRefineHex.h"
#include "vtkBioMeshRefineTet.h"
#include "vtkBioMeshRemesh.h"
#include "vtkBioMeshStairStepSurface.h"
#include "vtkBioMeshSurfaceCheck.h"
#include "vtkBioMeshSurfaceNets.h"
#include "vtkBioMeshTetrahedralize.h"

namespace
{
using Clock = std::chrono::steady_clock;
using biomesh::io::JsonWriter;

const char* kUsage =
  "usage:\n"
  "  biomesh3d tet INPUT -o OUT.vtu|.msh|.inp|.mesh|.node|.exo|.stl|.off|.vtp [--resample F] "
  "[--report R.json] [--background L]\n"
  "                [--extract stairstep|nets] [--nets-iterations N] [--remesh EDGE_IN_VOXELS]\n"
  "                [--remesh-adaptivity A] [--remesh-max-edge VOXELS]\n"
  "                [--keep L,L,...] [--no-fair] [--fair-iterations N] [--no-decimate]\n"
  "                [--decimate REDUCTION] [--decimate-min-angle DEG (15)]\n"
  "                [--decimate-finish-angle DEG (22)] [--decimate-max-edge VOXELS (0: none)]\n"
  "                [--decimate-thickness F (2: edges <= F x the local layer thickness; 0: off)]\n"
  "                [--min-wedge DEG (20: smallest material wedge fairing and decimation leave)]\n"
  "                [--radius-edge R] [--min-dihedral DEG]\n"
  "                [--max-volume V | --interior-size F (x the mean surface edge; 1.6 unless\n"
  "                --no-decimate; 0: off)] [--no-lattice] [--lattice-spacing F (0.95)]\n"
  "                [--lattice-clearance F (0.8)]\n"
  "                [--keep-boundary | --split-boundary] [--extra-point X,Y,Z]...\n"
  "                [--electrode X,Y,Z,R,SIZE]... [--material-size LABEL:SIZE]... [--gradation G "
  "(1.3)]\n"
  "                [--tetgen-time-limit S] [--no-agreement] [--no-improve]\n"
  "                [--method M] [--iterations N] [--fixed-surface] [--crease-angle DEG (10)]\n"
  "                [--envelope VOXELS (0.25: how far the worst-cell passes may move surface\n"
  "                nodes off the surface; the outer boundary only inwards; 0: off)]\n"
  "  biomesh3d surface INPUT -o OUT.vtp [--resample F] [--background L] [--keep L,...]\n"
  "                [--extract stairstep|nets (surface nets skip fairing)] [--nets-iterations N]\n"
  "                [--no-fair] [--fair-iterations N] [--no-decimate] [--decimate REDUCTION]\n"
  "                [--decimate-min-angle DEG] [--decimate-finish-angle DEG] [--decimate-max-edge "
  "VOXELS]\n"
  "                [--decimate-thickness F]\n"
  "                [--quads (with --no-fair --no-decimate)] [--report R.json]\n"
  "  biomesh3d quality MESH.vtu [--report R.json] [--bins N]\n"
  "  biomesh3d hex LABELS -o OUT.vtu [--resample F] [--keep L,...] [--background L] [--improve]\n"
  "  biomesh3d hex --surface S.vtp [--surface S2.vtp]... --cell-size H -o OUT.vtu\n"
  "                [--keep inside|outside|both] [--intersected inside|outside] [--no-improve]\n"
  "                [--offset F (0.35)] [--rings N (3)] [--iterations N (30)]\n"
  "                (or LABELS and --surface: insert the layers into the label grid's hexes)\n"
  "  biomesh3d export MESH.vtu -o OUT.msh|.inp|.mesh|.node|.exo|.stl|.off|.vtp [--msh-version "
  "2.2]\n"
  "                [--split-interface A,B]... [--per-interface (surfaces per interface)]\n"
  "  biomesh3d improve MESH.vtu -o OUT.vtu [--method "
  "full|shape|untangle|smart-laplacian|laplacian]\n"
  "                [--iterations N] [--fixed-surface] [--crease-angle DEG] [--report R.json]\n"
  "  biomesh3d phantom torso|spheres|liver|balls|thin|contacts|junctions|random|random_fine\n"
  "                -o OUT.nrrd|.nii|.vti|.mha [--dims NXxNYxNZ] [--spacing SXxSYxSZ] [--seed N]\n"
  "common options: --threads N (SMP threads), --memory-limit MB (refuse stages that would need\n"
  "                more; default BIOMESH_MEMORY_LIMIT_MB or 90 % of RAM), --verbose (VTK log "
  "messages)\n"
  "INPUT: a label volume (.nrrd .nhdr .nii .nii.gz .mha .mhd .vti .inr .inr.gz) or "
  "phantom:NAME[:DIMS[:SPACING]]\n"
  "  --threshold T (tet, surface, hex LABELS): voxels >= T become label 1, the rest 0 (for\n"
  "  intensity images such as CT, of any voxel type)\n"
  "  e.g. phantom:torso, phantom:torso:96, phantom:liver:438x353x165:0.8x0.8x1.5\n";

struct Failure
{
  std::string message;
  int code;
};

[[noreturn]] void fail(const std::string& msg, int code = 1)
{
  throw Failure{ msg, code };
}

struct Args
{
  std::string command;
  std::vector<std::string> positional;
  std::map<std::string, std::vector<std::string>> options;
  bool has(const std::string& k) const { return options.count(k) > 0; }
  std::string get(const std::string& k, const std::string& def = "") const
  {
    auto it = options.find(k);
    return it == options.end() || it->second.empty() ? def : it->second.back();
  }
};

Args parse(int argc, char** argv, const std::map<std::string, bool>& known)
{
  Args a;
  a.command = argc > 1 ? argv[1] : "";
  for (int i = 2; i < argc; ++i)
  {
    std::string s = argv[i];
    if (s.size() > 1 && s[0] == '-' && !(s.size() > 1 && (std::isdigit(s[1]) || s[1] == '.')))
    {
      auto it = known.find(s);
      if (it == known.end())
        fail("unknown option '" + s + "' for '" + a.command + "'", 2);
      if (s == "--remesh")
      {
        // Optional value: the target edge in voxels (default 2).
        const bool value = i + 1 < argc && (std::isdigit(argv[i + 1][0]) || argv[i + 1][0] == '.');
        a.options[s].push_back(value ? argv[++i] : "");
      }
      else if (it->second)
      {
        if (i + 1 >= argc)
          fail("option " + s + " needs a value", 2);
        a.options[s].push_back(argv[++i]);
      }
      else
      {
        a.options[s].push_back("");
      }
    }
    else
    {
      a.positional.push_back(s);
    }
  }
  return a;
}

double to_double(const std::string& s, const std::string& what)
{
  try
  {
    size_t used = 0;
    const double v = std::stod(s, &used);
    if (used != s.size() || !std::isfinite(v))
      throw 1;
    return v;
  }
  catch (...)
  {
    fail(what + " must be a number, got '" + s + "'", 2);
  }
}

// A numeric option's value when given: "OPT takes TAKES" (exit code 2) when `ok` refuses it.
template <class Ok>
std::optional<double> checked_number(
  const Args& a, const std::string& opt, const Ok& ok, const char* takes)
{
  if (!a.has(opt))
    return std::nullopt;
  const double v = to_double(a.get(opt), opt);
  if (!ok(v))
    fail(opt + " takes " + takes, 2);
  return v;
}

int to_int(const std::string& s, const std::string& what)
{
  const double v = to_double(s, what);
  if (v != std::floor(v) || std::abs(v) > 2e9)
    fail(what + " must be a whole number, got '" + s + "'", 2);
  return int(v);
}

std::vector<double> to_list(const std::string& s, const std::string& what)
{
  std::vector<double> v;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ','))
    v.push_back(to_double(item, what));
  return v;
}

double seconds_since(Clock::time_point t0)
{
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double child_peak_memory_mb()
{
  struct rusage ru;
  getrusage(RUSAGE_CHILDREN, &ru);
  return double(ru.ru_maxrss) / 1024.0;
}

// CPU seconds (user + system) of this process and its finished children (TetGen) so far.
double cpu_seconds_so_far()
{
  double t = 0;
  for (int who : { RUSAGE_SELF, RUSAGE_CHILDREN })
  {
    struct rusage ru;
    getrusage(who, &ru);
    t += double(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * double(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  }
  return t;
}

struct Stage
{
  std::string name;
  double seconds;
  std::vector<std::pair<std::string, double>> counts;
  // Peak resident memory of this process so far (MiB), taken when the stage is recorded.
  double peak_mb = biomesh::io::peak_memory_mb();
  // CPU time so far, when the stage is recorded.
  double cpu_at = cpu_seconds_so_far();
};

struct Report
{
  std::string command, input, output;
  std::vector<Stage> stages;
  vtkSmartPointer<vtkTable> quality, histogram, qualityBefore;
  std::vector<std::pair<std::string, std::string>> notes;
  // per material: label -> (tet volume, surface-enclosed volume, tets)
  std::map<int, std::array<double, 3>> materials;
  std::map<int, int64_t> materialVoxels; // per label: voxels of the (resampled) grid, when known
  double agreement = -1;                 // fraction of voxel centres in a tet of their label
  // per input label (with --report): voxels, 6-connected components, thickness (see LabelStats)
  std::map<int, std::array<int64_t, 3>> inputLabels;
  std::map<int, int64_t> meshComponents; // per material: components by tet face adjacency
  double componentSeconds[2] = { 0, 0 }; // time taken by the two above (not pipeline stages)

  // CPU seconds of stage i: since the previous stage was recorded (the first: since start).
  double stage_cpu(size_t i) const { return stages[i].cpu_at - (i ? stages[i - 1].cpu_at : 0.0); }

  // Prints the stage recorded last.
  void print_last_stage() const
  {
    const Stage& s = stages.back();
    std::printf("  %-22s %8.3f s", s.name.c_str(), s.seconds);
    for (const auto& c : s.counts)
      std::printf("  %s %.0f", c.first.c_str(), c.second);
    std::printf("  (peak %.0f MiB, CPU %.2f s)\n", s.peak_mb, stage_cpu(stages.size() - 1));
    std::fflush(stdout);
  }

  void write_json(const std::string& path) const
  {
    JsonWriter j;
    j.begin_object();
    j.value("command", command).value("input", input).value("output", output);
    j.value("smp_backend", vtkSMPTools::GetBackend());
    j.value("threads", vtkSMPTools::GetEstimatedNumberOfThreads());
    j.value("peak_memory_mb", biomesh::io::peak_memory_mb());
    j.value("tetgen_peak_memory_mb", child_peak_memory_mb());
    j.begin_array("stages");
    for (size_t i = 0; i < stages.size(); ++i)
    {
      const Stage& s = stages[i];
      j.begin_object()
        .value("name", s.name)
        .value("seconds", s.seconds)
        .value("peak_memory_mb", s.peak_mb);
      j.value("cpu_seconds", stage_cpu(i));
      for (const auto& c : s.counts)
        j.value(c.first.c_str(), c.second);
      j.end_object();
    }
    j.end_array();
    if (!materials.empty())
    {
      j.begin_array("materials");
      for (const auto& m : materials)
      {
        j.begin_object()
          .value("label", m.first)
          .value("tets", (long long)m.second[2])
          .value("tet_volume", m.second[0])
          .value("voxel_volume", m.second[1])
          .value(
            "voxels", (long long)(materialVoxels.count(m.first) ? materialVoxels.at(m.first) : -1))
          .value("relative_difference",
            m.second[1] != 0 ? (m.second[0] - m.second[1]) / m.second[1] : 0.0);
        if (meshComponents.count(m.first))
          j.value("components", (long long)meshComponents.at(m.first));
        if (inputLabels.count(m.first))
          j.value("voxel_components", (long long)inputLabels.at(m.first)[1])
            .value("thickness_voxels", (long long)inputLabels.at(m.first)[2]);
        j.end_object();
      }
      j.end_array();
    }
    if (agreement >= 0)
      j.value("label_agreement", agreement);
    if (!inputLabels.empty())
    {
      j.value("input_components_seconds", componentSeconds[0]);
      j.value("mesh_components_seconds", componentSeconds[1]);
      j.begin_array("input_labels");
      for (const auto& l : inputLabels)
        j.begin_object()
          .value("label", l.first)
          .value("voxels", (long long)l.second[0])
          .value("components", (long long)l.second[1])
          .value("thickness_voxels", (long long)l.second[2])
          .end_object();
      j.end_array();
    }
    if (qualityBefore)
    {
      j.begin_array("quality_before_improvement");
      for (vtkIdType r = 0; r < qualityBefore->GetNumberOfRows(); ++r)
      {
        j.begin_object()
          .value("metric", qualityBefore->GetValueByName(r, "Metric").ToString())
          .value("material", qualityBefore->GetValueByName(r, "Material").ToString())
          .value("cells", (long long)qualityBefore->GetValueByName(r, "Cells").ToLongLong())
          .value("minimum", qualityBefore->GetValueByName(r, "Minimum").ToDouble())
          .value("average", qualityBefore->GetValueByName(r, "Average").ToDouble())
          .value("maximum", qualityBefore->GetValueByName(r, "Maximum").ToDouble())
          .end_object();
      }
      j.end_array();
    }
    if (quality)
    {
      j.begin_array("quality");
      for (vtkIdType r = 0; r < quality->GetNumberOfRows(); ++r)
      {
        j.begin_object()
          .value("metric", quality->GetValueByName(r, "Metric").ToString())
          .value("material", quality->GetValueByName(r, "Material").ToString())
          .value("cells", (long long)quality->GetValueByName(r, "Cells").ToLongLong())
          .value("minimum", quality->GetValueByName(r, "Minimum").ToDouble())
          .value("average", quality->GetValueByName(r, "Average").ToDouble())
          .value("maximum", quality->GetValueByName(r, "Maximum").ToDouble())
          .end_object();
      }
      j.end_array();
    }
    if (histogram)
    {
      j.begin_object("scaled_jacobian_histogram");
      for (vtkIdType c = 0; c < histogram->GetNumberOfColumns(); ++c)
      {
        j.begin_array(histogram->GetColumnName(c));
        for (vtkIdType r = 0; r < histogram->GetNumberOfRows(); ++r)
          j.value(nullptr, histogram->GetValue(r, c).ToDouble());
        j.end_array();
      }
      j.end_object();
    }
    if (!notes.empty())
    {
      j.begin_object("notes");
      for (const auto& n : notes)
        j.value(n.first.c_str(), n.second);
      j.end_object();
    }
    j.end_object();
    std::ofstream f(path);
    if (!f || !(f << j.str()))
      fail("cannot write the report to '" + path + "'");
  }
};

void print_quality(vtkTable* t)
{
  std::printf("\nquality (Verdict; dihedral angles in degrees)\n");
  std::printf(
    "  %-17s %-9s %10s %12s %12s %12s\n", "metric", "material", "cells", "low", "average", "high");
  for (vtkIdType r = 0; r < t->GetNumberOfRows(); ++r)
  {
    std::printf("  %-17s %-9s %10lld %12.5g %12.5g %12.5g\n",
      t->GetValueByName(r, "Metric").ToString().c_str(),
      t->GetValueByName(r, "Material").ToString().c_str(),
      (long long)t->GetValueByName(r, "Cells").ToLongLong(),
      t->GetValueByName(r, "Minimum").ToDouble(), t->GetValueByName(r, "Average").ToDouble(),
      t->GetValueByName(r, "Maximum").ToDouble());
  }
  std::fflush(stdout);
}

// The quality table, preceded by the one before `what` (improvement, refinement) when there is one.
void print_before_after(const Report& rep, const char* what)
{
  if (rep.qualityBefore)
  {
    std::printf("\nbefore %s:", what);
    print_quality(rep.qualityBefore);
    std::printf("\nafter %s:", what);
  }
  print_quality(rep.quality);
}

template <typename Filter>
void run(Filter* f, const char* what)
{
  biomesh::io::MessageCapture cap;
  cap.watch(f);
  f->Update();
  if (!cap.errors().empty())
    fail(cap.errors());
  if (!cap.warnings().empty())
    std::fprintf(stderr, "biomesh3d: warning: %s: %s\n", what, cap.warnings().c_str());
}

// Point labels read where they are (no int32 copy of a uint8 scan); false when refused.
template <class F>
bool with_labels(vtkImageData* image, vtkDataArray* a, F&& f)
{
  std::string error;
  return biomesh::vtkconv::with_label_view(image, a, false, std::forward<F>(f), error);
}

// --threshold T: the value a voxel needs to be label 1 (the rest become 0); checked here.
std::optional<double> threshold_of(const Args& a)
{
  if (!a.has("--threshold"))
    return std::nullopt;
  return to_double(a.get("--threshold"), "--threshold");
}

// Replaces the voxel values of `a` (one component, any numeric type) by uint8 labels:
// 1 where value >= t, else 0 (NaN: 0). Fails when one of the two labels would be empty.
vtkDataArray* apply_threshold(
  vtkImageData* image, vtkDataArray* a, double t, const std::string& spec)
{
  if (a->GetNumberOfComponents() != 1)
    fail("--threshold needs one value per voxel; '" + spec + "' has " +
         std::to_string(a->GetNumberOfComponents()));
  const vtkIdType n = a->GetNumberOfTuples();
  vtkNew<vtkUnsignedCharArray> out;
  out->SetName(a->GetName() ? a->GetName() : "labels");
  out->SetNumberOfTuples(n);
  vtkIdType above = 0;
  unsigned char* o = out->GetPointer(0);
  for (vtkIdType i = 0; i < n; ++i)
  {
    const bool in = a->GetComponent(i, 0) >= t;
    o[i] = in ? 1 : 0;
    above += in ? 1 : 0;
  }
  if (above == 0 || above == n)
  {
    double range[2];
    a->GetRange(range);
    std::ostringstream s;
    s << "--threshold " << t << " puts " << (above == 0 ? "no" : "every") << " voxel of '" << spec
      << "' at or above it (values " << range[0] << " to " << range[1]
      << "): there is nothing to mesh";
    fail(s.str());
  }
  image->GetPointData()->SetScalars(out);
  std::printf("threshold %g: %lld of %lld voxels become label 1, the rest 0\n", t, (long long)above,
    (long long)n);
  return image->GetPointData()->GetScalars();
}

vtkSmartPointer<vtkImageData> read_input(
  const std::string& spec, Report& rep, std::optional<double> threshold = std::nullopt)
{
  const auto t0 = Clock::now();
  std::string error;
  vtkSmartPointer<vtkImageData> image = biomesh::io::read_label_image(spec, error);
  if (!image)
    fail(error);
  vtkDataArray* a = image->GetPointData()->GetScalars();
  if (!a && image->GetPointData()->GetNumberOfArrays() > 0)
    a = image->GetPointData()->GetArray(0);
  if (!a)
    fail("'" + spec + "' holds no voxel values");
  if (threshold)
    a = apply_threshold(image, a, *threshold, spec);
  const int dt = a->GetDataType();
  if (dt == VTK_FLOAT || dt == VTK_DOUBLE)
  {
    // Accepted only when every value is whole (checked by the filter); say so up front.
    std::fprintf(stderr,
      "biomesh3d: note: '%s' has floating-point voxels; they must be whole numbers (or give "
      "--threshold T)\n",
      spec.c_str());
  }
  // The range of integer labels by a plain scan (vtkDataArray::GetRange took 0.37 s on two
  // threads for the 25 M-voxel uint8 liver; this takes a few ms).
  double range[2] = { 0, 0 };
  const bool integer = dt != VTK_FLOAT && dt != VTK_DOUBLE;
  if (!integer || a->GetNumberOfComponents() != 1 ||
      !with_labels(image, a,
        [&](const auto& v)
        {
          const auto mm = std::minmax_element(v.labels, v.labels + v.voxel_count());
          range[0] = double(*mm.first);
          range[1] = double(*mm.second);
        }))
    a->GetRange(range);
  if (range[0] == range[1])
  {
    fail("the volume holds a single label (" + std::to_string((long long)range[0]) +
         "): there is nothing to mesh");
  }
  int dims[3];
  image->GetDimensions(dims);
  rep.stages.push_back({ "read", seconds_since(t0),
    { { "voxels", double(image->GetNumberOfPoints()) }, { "nx", double(dims[0]) },
      { "ny", double(dims[1]) }, { "nz", double(dims[2]) } } });
  rep.print_last_stage();
  return image;
}

// The recipe's parameters from the options (biomesh::TetPipelineParams holds the defaults and
// the policy; the options only change them). Values are checked here with the option's name.
biomesh::TetPipelineParams pipeline_params(const Args& a)
{
  biomesh::TetPipelineParams p;
  const std::string extract = a.has("--extract") ? a.get("--extract") : "stairstep";
  if (extract != "stairstep" && extract != "nets")
    fail("--extract takes stairstep or nets, not '" + extract + "'", 2);
  p.extraction = extract == "nets" ? biomesh::SurfaceExtraction::SurfaceNets
                                   : biomesh::SurfaceExtraction::StairStep;
  if (checked_number(
        a, "--resample", [](double x) { return x >= 1 && x <= 64; }, "a whole factor in [1, 64]"))
    p.resample = to_int(a.get("--resample"), "--resample");
  if (a.has("--background"))
    p.background = to_int(a.get("--background"), "--background");
  if (a.has("--keep"))
    for (double l : to_list(a.get("--keep"), "--keep"))
      p.keep.push_back(int32_t(l));
  if (a.has("--nets-iterations"))
  {
    const int n = to_int(a.get("--nets-iterations"), "--nets-iterations");
    if (n < 0 || n > 1000)
      fail("--nets-iterations must be between 0 and 1000", 2);
    p.nets_iterations = n;
  }
  // Surface nets are already smooth: no fairing unless asked for with --fair-iterations.
  if (a.has("--no-fair"))
    p.fair = biomesh::Toggle::Off;
  else if (a.has("--fair-iterations"))
    p.fair = biomesh::Toggle::On;
  if (a.has("--fair-iterations"))
  {
    const int n = to_int(a.get("--fair-iterations"), "--fair-iterations");
    if (n < 0)
      fail("--fair-iterations must be at least 0", 2);
    p.fair_params.iterations = n;
  }
  // Remeshing replaces decimation (unless --decimate is given as well).
  p.remesh = a.has("--remesh");
  if (a.has("--no-decimate"))
    p.decimate = biomesh::Toggle::Off;
  else if (a.has("--decimate"))
    p.decimate = biomesh::Toggle::On;
  auto below60 = [](double d) { return d >= 0 && d < 60; };
  if (auto r = checked_number(
        a, "--decimate", [](double x) { return x >= 0 && x < 1; },
        "the fraction of triangles to remove, in [0, 1)"))
    p.decimate_params.target_reduction = *r;
  if (auto d = checked_number(a, "--decimate-min-angle", below60, "degrees in [0, 60)"))
    p.decimate_params.min_angle = *d;
  if (auto d = checked_number(a, "--decimate-finish-angle", below60, "degrees in [0, 60)"))
    p.decimate_params.finish_angle = *d;
  if (auto d = checked_number(
        a, "--decimate-max-edge", [](double x) { return x == 0 || x >= 1; },
        "0 (no bound) or a multiple of the voxel size >= 1"))
    p.decimate_params.max_edge = *d;
  if (auto d = checked_number(
        a, "--decimate-thickness", [](double x) { return x == 0 || (x >= 0.5 && x <= 1e6); },
        "0 (off) or a multiple of the local layer thickness in [0.5, 1e6]"))
    p.decimate_params.thickness_factor = *d;
  if (auto w = checked_number(
        a, "--min-wedge", [](double x) { return x >= 0 && x < 120; }, "degrees in [0, 120)"))
    p.fair_params.wedge.material_deg = p.decimate_params.wedge.material_deg = *w;
  if (p.remesh)
  {
    // --remesh EDGE in voxels of the (resampled) image; the smallest spacing is one voxel.
    const std::string v = a.get("--remesh");
    const double voxels = v.empty() ? 2.0 : to_double(v, "--remesh");
    if (!(voxels > 0) || voxels > 1000)
      fail("--remesh takes the target edge length in voxels, in (0, 1000]", 2);
    p.remesh_edge = voxels;
  }
  if (auto ad = checked_number(
        a, "--remesh-adaptivity", [](double x) { return x >= 0 && x <= 10; },
        "a tolerance fraction in [0, 10]"))
    p.remesh_adaptivity = *ad;
  if (auto mx = checked_number(
        a, "--remesh-max-edge", [](double x) { return x > 0; }, "a length in voxels, above 0"))
    p.remesh_max_edge = *mx;
  p.triangles = !a.has("--quads");
  const biomesh::TetPipelinePolicy policy = biomesh::resolve_policy(p);
  if (!p.triangles && (policy.fair || policy.decimate || p.remesh))
    fail("--quads needs --no-fair and --no-decimate (fairing and decimation make triangles)", 2);

  // TetGen.
  biomesh::TetrahedralizeParams& t = p.tet;
  if (auto r = checked_number(
        a, "--radius-edge", [](double x) { return x >= 0 && x <= 100; },
        "a ratio bound in [0, 100] (0: no quality refinement)"))
    t.radius_edge_ratio = *r;
  if (auto d = checked_number(
        a, "--min-dihedral", [](double x) { return x >= 0 && x < 70; }, "degrees in [0, 70)"))
    t.min_dihedral = *d;
  if (auto v = checked_number(
        a, "--max-volume", [](double x) { return x >= 0; }, "a volume >= 0 (0: none)"))
    t.max_volume = *v;
  if (a.has("--keep-boundary"))
    p.keep_boundary = biomesh::Toggle::On;
  else if (a.has("--split-boundary"))
    p.keep_boundary = biomesh::Toggle::Off;
  if (auto l = checked_number(
        a, "--tetgen-time-limit", [](double x) { return x >= 0; }, "seconds >= 0 (0: none)"))
    t.time_limit = *l;
  if (a.has("--extra-point"))
    for (const auto& s : a.options.at("--extra-point"))
    {
      const auto pt = to_list(s, "--extra-point");
      if (pt.size() != 3)
        fail("--extra-point takes X,Y,Z", 2);
      t.extra_points.insert(t.extra_points.end(), pt.begin(), pt.end());
    }
  if (a.has("--electrode"))
    for (const auto& s : a.options.at("--electrode"))
    {
      const auto e = to_list(s, "--electrode");
      if (e.size() != 5)
        fail("--electrode takes X,Y,Z,R,SIZE (position, radius, target edge length)", 2);
      if (!(e[3] > 0 && e[4] > 0))
        fail("--electrode's radius and size must be above 0", 2);
      t.electrodes.push_back({ e[0], e[1], e[2], e[3], e[4] });
    }
  if (auto f = checked_number(
        a, "--interior-size", [](double x) { return x >= 0 && x <= 1000; },
        "a factor of the mean surface edge in [0, 1000] (0: off)"))
    p.interior_edge_factor = *f;
  t.interior_lattice = !a.has("--no-lattice");
  if (auto f = checked_number(
        a, "--lattice-spacing", [](double x) { return x >= 0.05 && x <= 10; },
        "a factor in [0.05, 10] of the edge of the volume bound's regular tet"))
    t.lattice_spacing = *f;
  if (auto f = checked_number(
        a, "--lattice-clearance", [](double x) { return x >= 0.25 && x <= 10; },
        "a factor in [0.25, 10] of the lattice spacing"))
    t.lattice_clearance = *f;
  if (a.has("--material-size"))
    for (const auto& s : a.options.at("--material-size"))
    {
      const size_t c = s.find(':');
      if (c == std::string::npos)
        fail("--material-size takes LABEL:SIZE", 2);
      const double size = to_double(s.substr(c + 1), "--material-size");
      if (!(size > 0))
        fail("--material-size takes LABEL:SIZE with SIZE above 0", 2);
      t.size_per_material[to_int(s.substr(0, c), "--material-size")] = size;
    }
  if (auto g = checked_number(
        a, "--gradation", [](double x) { return x > 1 && x <= 10; }, "a growth factor in (1, 10]"))
    t.gradation = *g;

  // Checks and improvement.
  p.agreement = !a.has("--no-agreement");
  p.improve = !a.has("--no-improve");
  if (a.has("--method"))
  {
    const std::string m = a.get("--method");
    const std::map<std::string, biomesh::ImproveMethod> methods = {
      { "laplacian", biomesh::ImproveMethod::Laplacian },
      { "smart-laplacian", biomesh::ImproveMethod::SmartLaplacian },
      { "untangle", biomesh::ImproveMethod::Untangle }, { "shape", biomesh::ImproveMethod::Shape },
      { "full", biomesh::ImproveMethod::Full }
    };
    auto it = methods.find(m);
    if (it == methods.end())
      fail("--method must be laplacian, smart-laplacian, untangle, shape or full", 2);
    p.improve_params.method = it->second;
  }
  if (a.has("--iterations"))
  {
    const int n = to_int(a.get("--iterations"), "--iterations");
    if (n < 0 || n > 100000)
      fail("--iterations must be between 0 and 100000", 2);
    p.improve_params.iterations = n;
  }
  if (a.has("--fixed-surface"))
    p.improve_params.surface_nodes = biomesh::SurfaceNodes::Fixed;
  if (auto c = checked_number(
        a, "--crease-angle", [](double x) { return x >= 0 && x <= 90; }, "degrees in [0, 90]"))
    p.improve_params.crease_angle = *c;
  if (auto e = checked_number(
        a, "--envelope", [](double x) { return x >= 0 && x <= 0.5; }, "voxels in [0, 0.5]"))
    p.envelope = *e;
  try
  {
    p.validate();
  }
  catch (const std::exception& e)
  {
    fail(e.what(), 2);
  }
  return p;
}

// The surface check's table (what would make TetGen fail), as the filter's summary lists it.
void print_surface_check(const biomesh::SurfaceCheckReport& c)
{
  std::printf("\nsurface check\n");
  for (const biomesh::SurfaceCheckRow& row : biomesh::summary_rows(c))
    std::printf("  %-40s %10lld%s\n", row.check, (long long)row.count,
      row.blocks_tetgen ? "  (blocks TetGen)" : "");
}

// The pipeline's stages as the report records and prints them.
biomesh::StageFn stage_printer(Report& rep)
{
  return [&rep](const biomesh::PipelineStage& s)
  {
    rep.stages.push_back({ s.name, s.seconds, s.counts });
    rep.print_last_stage();
  };
}

void print_warnings(const biomesh::TetPipelineReport& r)
{
  for (const std::string& w : r.warnings)
    std::fprintf(stderr, "biomesh3d: warning: %s\n", w.c_str());
}

void quality_stage(vtkUnstructuredGrid* mesh, const Args& a, Report& rep, const char* name)
{
  const auto t0 = Clock::now();
  vtkNew<vtkBioMeshQuality> q;
  q->SetInputData(mesh);
  if (a.has("--bins"))
    q->SetHistogramBins(to_int(a.get("--bins"), "--bins"));
  run(q.Get(), "quality");
  rep.quality = vtkTable::SafeDownCast(q->GetOutputDataObject(1));
  rep.histogram = vtkTable::SafeDownCast(q->GetOutputDataObject(2));
  rep.stages.push_back(
    { name, seconds_since(t0), { { "cells", double(mesh->GetNumberOfCells()) } } });
  rep.print_last_stage();
}

// The improvement stage; returns the improved mesh. Extra points (electrodes) stay where they
// were put.
vtkSmartPointer<vtkUnstructuredGrid> improve_stage(
  vtkUnstructuredGrid* mesh, const Args& a, Report& rep)
{
  const auto t0 = Clock::now();
  vtkNew<vtkBioMeshImproveMesh> imp;
  imp->SetInputData(mesh);
  std::vector<std::string> fixedPoints;
  for (const char* opt : { "--extra-point", "--electrode" })
    if (a.has(opt))
      fixedPoints.insert(fixedPoints.end(), a.options.at(opt).begin(), a.options.at(opt).end());
  if (!fixedPoints.empty())
  {
    for (const auto& s : fixedPoints)
    {
      const auto p = to_list(s, "--extra-point/--electrode");
      for (vtkIdType i = mesh->GetNumberOfPoints() - 1; i >= 0; --i)
      {
        double x[3];
        mesh->GetPoint(i, x);
        if (x[0] == p[0] && x[1] == p[1] && x[2] == p[2])
        {
          imp->AddPinnedPoint(i);
          break;
        }
      }
    }
  }
  if (a.has("--method"))
  {
    const std::string m = a.get("--method");
    const std::map<std::string, int> methods = { { "laplacian", 0 }, { "smart-laplacian", 1 },
      { "untangle", 2 }, { "shape", 3 }, { "full", 4 } };
    auto it = methods.find(m);
    if (it == methods.end())
      fail("--method must be laplacian, smart-laplacian, untangle, shape or full", 2);
    imp->SetMethod(it->second);
  }
  if (a.has("--iterations"))
    imp->SetNumberOfIterations(to_int(a.get("--iterations"), "--iterations"));
  if (a.has("--fixed-surface"))
    imp->SetSurfaceNodes(0);
  if (auto c = checked_number(
        a, "--crease-angle", [](double x) { return x >= 0 && x <= 90; }, "degrees in [0, 90]"))
    imp->SetCreaseAngle(*c);
  run(imp.Get(), "improve");
  vtkSmartPointer<vtkUnstructuredGrid> out = imp->GetOutput();
  rep.stages.push_back({ "improve", seconds_since(t0),
    { { "cells", double(out->GetNumberOfCells()) },
      { "points", double(out->GetNumberOfPoints()) } } });
  rep.print_last_stage();
  return out;
}

void write_output(
  vtkDataObject* data, const std::string& path, Report& rep, const Args* a = nullptr)
{
  const auto t0 = Clock::now();
  std::string error;
  const int format = vtkBioMeshMeshWriter::FormatForFileName(path);
  if (format != vtkBioMeshMeshWriter::AUTO && vtkUnstructuredGrid::SafeDownCast(data))
  {
    // Solver formats.
    vtkNew<vtkBioMeshMeshWriter> w;
    biomesh::io::MessageCapture cap;
    cap.watch(w);
    w->SetInputData(data);
    w->SetFileName(path.c_str());
    if (a && a->has("--per-interface"))
      w->SetPerInterface(1);
    if (a && a->has("--msh-version"))
      w->SetMshVersion(to_double(a->get("--msh-version"), "--msh-version"));
    if (a && a->has("--split-interface"))
      for (const auto& s : a->options.at("--split-interface"))
      {
        const auto pr = to_list(s, "--split-interface");
        if (pr.size() != 2)
          fail("--split-interface takes two labels A,B", 2);
        w->AddSplitInterface(int(pr[0]), int(pr[1]));
      }
    w->Write();
    if (!cap.errors().empty())
      fail(cap.errors());
  }
  else if (!biomesh::io::write_data(data, path, error))
    fail(error);
  rep.stages.push_back({ "write", seconds_since(t0), {} });
  rep.print_last_stage();
}

std::string output_of(const Args& a, const char* needExt)
{
  if (!a.has("-o"))
    fail(std::string("missing -o OUT") + needExt, 2);
  return a.get("-o");
}

// Per label of a label volume: voxels, 6-connected components and thickness: the largest,
// over the label's voxels, of the shortest run of that label through the voxel along x, y or
// z (1 for a one-voxel sheet or tube, 3 for a three-voxel one; a label whose thickness is at
// most 3 is a thin structure everywhere; runs are counted up to 255). Components are unions of
// row runs (x) that overlap a run of the same label in the previous row or slice.
template <class View>
std::map<int, std::array<int64_t, 3>> label_stats(const View& v)
{
  const int64_t nx = v.dims[0], ny = v.dims[1], nz = v.dims[2], n = v.voxel_count();
  struct Run
  {
    int64_t x0, x1;
    int32_t label;
  };
  std::vector<Run> runs;
  std::vector<int64_t> rowStart(size_t(ny * nz + 1), 0);
  std::vector<uint8_t> minRun(static_cast<size_t>(n)), run(static_cast<size_t>(n));
  for (int64_t r = 0; r < ny * nz; ++r)
  {
    rowStart[size_t(r)] = int64_t(runs.size());
    const auto* row = v.labels + r * nx;
    for (int64_t x = 0; x < nx;)
    {
      int64_t e = x + 1;
      while (e < nx && row[e] == row[x])
        ++e;
      runs.push_back({ x, e, int32_t(row[x]) });
      std::fill(minRun.begin() + r * nx + x, minRun.begin() + r * nx + e,
        uint8_t(std::min<int64_t>(e - x, 255)));
      x = e;
    }
  }
  rowStart[size_t(ny * nz)] = int64_t(runs.size());
  biomesh::UnionFind uf(int64_t(runs.size()));
  auto join = [&](int64_t ra, int64_t rb)
  {
    int64_t a = rowStart[size_t(ra)], b = rowStart[size_t(rb)];
    const int64_t ae = rowStart[size_t(ra + 1)], be = rowStart[size_t(rb + 1)];
    while (a < ae && b < be)
    {
      const Run &p = runs[size_t(a)], &q = runs[size_t(b)];
      if (p.label == q.label && p.x0 < q.x1 && q.x0 < p.x1)
        uf.unite(a, b);
      if (p.x1 < q.x1)
        ++a;
      else
        ++b;
    }
  };
  for (int64_t k = 0; k < nz; ++k)
    for (int64_t j = 0; j < ny; ++j)
    {
      const int64_t r = j + ny * k;
      if (j > 0)
        join(r, r - 1);
      if (k > 0)
        join(r, r - ny);
    }
  // Runs along y and z, row by row in memory order: counts up the axis, then the run's
  // length (its last voxel's count) carried back down.
  const auto* L = v.labels;
  for (int axis = 1; axis < 3; ++axis)
  {
    const int64_t st = axis == 1 ? nx : nx * ny;
    // Row r = j + ny k starts at r nx; it has a predecessor along the axis when j > 0 (y) or
    // k > 0 (z).
    auto hasPrev = [&](int64_t r) { return axis == 1 ? r % ny > 0 : r >= ny; };
    auto hasNext = [&](int64_t r) { return axis == 1 ? r % ny < ny - 1 : r < ny * (nz - 1); };
    for (int64_t r = 0; r < ny * nz; ++r)
    {
      const int64_t o = r * nx;
      if (!hasPrev(r))
        std::fill(run.begin() + o, run.begin() + o + nx, uint8_t(1));
      else
        for (int64_t i = o; i < o + nx; ++i)
          run[size_t(i)] = L[i] == L[i - st] ? uint8_t(std::min(run[size_t(i - st)] + 1, 255)) : 1;
    }
    for (int64_t r = ny * nz - 1; r >= 0; --r)
    {
      const int64_t o = r * nx;
      if (hasNext(r))
        for (int64_t i = o; i < o + nx; ++i)
          if (L[i] == L[i + st])
            run[size_t(i)] = run[size_t(i + st)];
      for (int64_t i = o; i < o + nx; ++i)
        minRun[size_t(i)] = std::min(minRun[size_t(i)], run[size_t(i)]);
    }
  }
  std::map<int, std::array<int64_t, 3>> out;
  std::array<int64_t, 3>* last = nullptr;
  int lastLabel = 0;
  for (int64_t r = 0; r < ny * nz; ++r)
    for (int64_t q = rowStart[size_t(r)]; q < rowStart[size_t(r + 1)]; ++q)
    {
      const Run& u = runs[size_t(q)];
      if (!last || u.label != lastLabel)
      {
        last = &out[u.label];
        lastLabel = u.label;
      }
      (*last)[0] += u.x1 - u.x0;
      const auto* m = minRun.data() + r * nx;
      (*last)[2] = std::max<int64_t>((*last)[2], *std::max_element(m + u.x0, m + u.x1));
      if (uf.find(q) == q)
        ++(*last)[1];
    }
  return out;
}

// Connected components of each material of a tet mesh (cell array Material): tets joined
// through shared faces of tets of the same material.
std::map<int, int64_t> mesh_components(vtkUnstructuredGrid* mesh)
{
  std::map<int, int64_t> out;
  vtkDataArray* matArray = mesh->GetCellData()->GetArray("Material");
  if (!matArray)
    return out;
  const vtkIdType n = mesh->GetNumberOfCells();
  std::vector<int> mat(static_cast<size_t>(n));
  for (vtkIdType c = 0; c < n; ++c)
    mat[size_t(c)] = int(matArray->GetTuple1(c));
  // Faces as (sorted node ids packed in 63 bits, tet) when the ids fit in 21 bits each, else
  // (three ids, tet); equal keys are the two sides of one face.
  const bool packed = mesh->GetNumberOfPoints() < (vtkIdType(1) << 21);
  std::vector<std::pair<uint64_t, vtkIdType>> keys;
  std::vector<std::array<vtkIdType, 4>> faces;
  if (packed)
    keys.reserve(size_t(4 * n));
  else
    faces.reserve(size_t(4 * n));
  for (vtkIdType c = 0; c < n; ++c)
  {
    vtkIdType npts = 0;
    const vtkIdType* pts = nullptr;
    mesh->GetCellPoints(c, npts, pts);
    if (mesh->GetCellType(c) != VTK_TETRA || npts != 4)
      continue;
    for (int f = 0; f < 4; ++f)
    {
      std::array<vtkIdType, 4> t{};
      for (int q = 0, w = 0; q < 4; ++q)
        if (q != f)
          t[size_t(w++)] = pts[q];
      std::sort(t.begin(), t.begin() + 3);
      t[3] = c;
      if (packed)
        keys.emplace_back((uint64_t(t[0]) << 42) | (uint64_t(t[1]) << 21) | uint64_t(t[2]), c);
      else
        faces.push_back(t);
    }
  }
  biomesh::UnionFind uf(n);
  auto join = [&](vtkIdType a, vtkIdType b)
  {
    if (mat[size_t(a)] == mat[size_t(b)])
      uf.unite(a, b);
  };
  if (packed)
  {
    std::sort(keys.begin(), keys.end());
    for (size_t f = 1; f < keys.size(); ++f)
      if (keys[f - 1].first == keys[f].first)
        join(keys[f - 1].second, keys[f].second);
  }
  else
  {
    std::sort(faces.begin(), faces.end());
    for (size_t f = 1; f < faces.size(); ++f)
      if (std::equal(faces[f - 1].begin(), faces[f - 1].begin() + 3, faces[f].begin()))
        join(faces[f - 1][3], faces[f][3]);
  }
  for (vtkIdType c = 0; c < n; ++c)
    if (uf.find(c) == c)
      ++out[mat[size_t(c)]];
  return out;
}

int cmd_tet(const Args& a)
{
  if (a.positional.size() != 1)
    fail(std::string("tet takes one INPUT"), 2);
  Report rep;
  rep.command = "tet";
  rep.input = a.positional[0];
  rep.output = output_of(a, ".vtu");
  const std::string ext = biomesh::io::extension(rep.output);
  if (ext != ".vtu" && ext != ".vtk" &&
      vtkBioMeshMeshWriter::FormatForFileName(rep.output) == vtkBioMeshMeshWriter::AUTO)
    fail("tet writes .vtu, .vtk, .msh, .inp, .mesh, .node, .exo, .stl, .off or .vtp, not '" + ext +
           "'",
      2);
  const biomesh::TetPipelineParams params = pipeline_params(a);
  std::printf("biomesh3d tet %s -> %s (%s, %d threads)\n", rep.input.c_str(), rep.output.c_str(),
    vtkSMPTools::GetBackend(), vtkSMPTools::GetEstimatedNumberOfThreads());
  vtkSmartPointer<vtkImageData> image = read_input(rep.input, rep, threshold_of(a));
  if (a.has("--report"))
  {
    // The input's components and thickness per label, for the report's fidelity columns.
    const auto t0 = Clock::now();
    vtkDataArray* labels = image->GetPointData()->GetScalars();
    if (!labels && image->GetPointData()->GetNumberOfArrays() > 0)
      labels = image->GetPointData()->GetArray(0);
    if (labels)
      with_labels(image, labels, [&](const auto& v) { rep.inputLabels = label_stats(v); });
    rep.componentSeconds[0] = seconds_since(t0);
  }

  // The one recipe (biomesh::mesh_labels), run by the filter the ParaView GUI runs.
  vtkNew<vtkBioMeshLabelsToTets> tets;
  tets->SetParams(params);
  tets->QualityArraysOff(); // the solver formats and the .vtu carry Material only
  if (a.has("--bins"))
    tets->SetHistogramBins(to_int(a.get("--bins"), "--bins"));
  const biomesh::StageFn print = stage_printer(rep);
  tets->SetStageCallback(
    [&](const std::string& name, double seconds,
      const std::vector<std::pair<std::string, double>>& counts) {
      print({ name, seconds, counts });
    });
  tets->SetInputData(image);
  {
    biomesh::io::MessageCapture cap;
    cap.watch(tets);
    tets->Update();
    print_warnings(tets->GetReport());
    if (!cap.errors().empty())
    {
      const biomesh::TetPipelineReport& r = tets->GetReport();
      if (r.surface_triangles > 0 && !r.surface_check.tetgen_ready())
        print_surface_check(r.surface_check);
      fail(cap.errors());
    }
  }
  image = nullptr;
  const biomesh::TetPipelineReport& r = tets->GetReport();
  for (const auto& kv : r.materials)
    rep.materials[kv.first] = { kv.second.tet_volume, kv.second.voxel_volume,
      double(kv.second.tets) };
  if (r.has_agreement)
  {
    rep.agreement = r.agreement.fraction();
    for (const auto& kv : r.agreement.per_label)
      rep.materialVoxels[kv.first] = kv.second.first;
  }
  if (vtkTable* before = vtkTable::SafeDownCast(tets->GetOutputDataObject(4));
      before && before->GetNumberOfRows() > 0)
    rep.qualityBefore = before;
  rep.quality = vtkTable::SafeDownCast(tets->GetOutputDataObject(1));
  rep.histogram = vtkTable::SafeDownCast(tets->GetOutputDataObject(2));
  vtkUnstructuredGrid* finalMesh = tets->GetOutput();
  if (a.has("--report"))
  {
    const auto t0 = Clock::now();
    rep.meshComponents = mesh_components(finalMesh);
    rep.componentSeconds[1] = seconds_since(t0);
  }
  write_output(finalMesh, rep.output, rep, &a);

  std::printf("\nmaterials (volume in input units cubed)\n  %-8s %10s %14s %14s %10s\n", "label",
    "tets", "tet volume", "voxel volume", "diff");
  for (const auto& m : rep.materials)
  {
    std::printf("  %-8d %10.0f %14.6g %14.6g %9.4f%%\n", m.first, m.second[2], m.second[0],
      m.second[1], m.second[1] != 0 ? 100.0 * (m.second[0] - m.second[1]) / m.second[1] : 0.0);
  }
  if (rep.agreement >= 0)
    std::printf("\nlabel agreement at voxel centres: %.3f %%\n", 100.0 * rep.agreement);
  if (params.tet.electrodes.size())
    std::printf("  electrodes: %lld tets in the spheres, longest edge %.3f of the size; the whole "
                "mesh has %lld tets, a uniform mesh of the smallest size about %.0f\n",
      (long long)r.tetrahedralize.electrode_tets, r.tetrahedralize.electrode_max_edge_ratio,
      (long long)finalMesh->GetNumberOfCells(), r.tetrahedralize.uniform_equivalent_tets);
  print_before_after(rep, "improvement");
  std::printf("\npeak memory: %.0f MiB (this process), %.0f MiB (TetGen child)\n",
    biomesh::io::peak_memory_mb(), child_peak_memory_mb());
  if (a.has("--report"))
    rep.write_json(a.get("--report"));
  return 0;
}

int cmd_surface(const Args& a)
{
  if (a.positional.size() != 1)
    fail(std::string("surface takes one INPUT"), 2);
  Report rep;
  rep.command = "surface";
  rep.input = a.positional[0];
  rep.output = output_of(a, ".vtp");
  const std::string ext = biomesh::io::extension(rep.output);
  if (ext != ".vtp" && ext != ".vtk")
    fail("surface writes .vtp or .vtk, not '" + ext + "'", 2);
  biomesh::TetPipelineParams params = pipeline_params(a);
  std::printf("biomesh3d surface %s -> %s\n", rep.input.c_str(), rep.output.c_str());
  vtkSmartPointer<vtkImageData> image = read_input(rep.input, rep, threshold_of(a));
  biomesh::vtkconv::image_direction(image, params.direction);
  biomesh::SurfaceMesh surface;
  biomesh::TetPipelineReport r;
  vtkDataArray* labels = image->GetPointData()->GetScalars();
  try
  {
    std::string error;
    if (!biomesh::vtkconv::with_label_view(
          image, labels, false,
          [&](const auto& v)
          { surface = biomesh::surface_from_labels(v, params, &r, stage_printer(rep)); },
          error))
      fail(error);
  }
  catch (const biomesh::TopologyError& e)
  {
    print_warnings(r);
    print_surface_check(r.surface_check);
    fail(e.what());
  }
  catch (const std::exception& e)
  {
    print_warnings(r);
    fail(e.what());
  }
  print_warnings(r);
  vtkNew<vtkPolyData> out;
  biomesh::vtkconv::surface_to_polydata(surface, out);
  const biomesh::TetPipelinePolicy policy = biomesh::resolve_policy(params);
  if (policy.fair || policy.decimate || params.remesh) // as the fairing and decimation filters
    biomesh::vtkconv::add_vertex_kinds(surface, out);
  write_output(out, rep.output, rep);
  if (a.has("--report"))
    rep.write_json(a.get("--report"));
  return 0;
}

int cmd_quality(const Args& a)
{
  if (a.positional.size() != 1)
    fail(std::string("quality takes one MESH"), 2);
  Report rep;
  rep.command = "quality";
  rep.input = a.positional[0];
  const auto t0 = Clock::now();
  std::string error;
  vtkSmartPointer<vtkDataObject> d = biomesh::io::read_data(rep.input, error);
  if (!d)
    fail(error);
  vtkUnstructuredGrid* mesh = vtkUnstructuredGrid::SafeDownCast(d);
  if (!mesh)
    fail("'" + rep.input + "' is not an unstructured grid (a .vtu or legacy .vtk mesh)");
  if (mesh->GetNumberOfCells() == 0)
    fail("'" + rep.input + "' holds no cells");
  rep.stages.push_back(
    { "read", seconds_since(t0), { { "cells", double(mesh->GetNumberOfCells()) } } });
  rep.print_last_stage();
  quality_stage(mesh, a, rep, "quality");
  print_quality(rep.quality);
  if (a.has("--report"))
    rep.write_json(a.get("--report"));
  return 0;
}

// The start of the commands that take one MESH and write OUT.vtu: reads the mesh (tets or
// hexes with cells) and records the read stage.
vtkSmartPointer<vtkUnstructuredGrid> read_mesh_command(
  const Args& a, const char* command, Report& rep)
{
  if (a.positional.size() != 1)
    fail(std::string(command) + " takes one MESH", 2);
  rep.command = command;
  rep.input = a.positional[0];
  rep.output = output_of(a, ".vtu");
  const auto t0 = Clock::now();
  std::string error;
  vtkSmartPointer<vtkDataObject> d = biomesh::io::read_data(rep.input, error);
  if (!d)
    fail(error);
  vtkSmartPointer<vtkUnstructuredGrid> mesh = vtkUnstructuredGrid::SafeDownCast(d);
  if (!mesh || mesh->GetNumberOfCells() == 0)
    fail("'" + rep.input + "' is not a mesh with cells (a .vtu or legacy .vtk unstructured grid)");
  rep.stages.push_back(
    { "read", seconds_since(t0), { { "cells", double(mesh->GetNumberOfCells()) } } });
  rep.print_last_stage();
  return mesh;
}

int cmd_improve(const Args& a)
{
  Report rep;
  vtkSmartPointer<vtkUnstructuredGrid> mesh = read_mesh_command(a, "improve", rep);
  quality_stage(mesh, a, rep, "quality before");
  rep.qualityBefore = rep.quality;
  vtkSmartPointer<vtkUnstructuredGrid> out = improve_stage(mesh, a, rep);
  quality_stage(out, a, rep, "quality");
  write_output(out, rep.output, rep);
  print_before_after(rep, "improvement");
  if (a.has("--report"))
    rep.write_json(a.get("--report"));
  return 0;
}

int cmd_refine(const Args& a)
{
  Report rep;
  vtkSmartPointer<vtkUnstructuredGrid> mesh = read_mesh_command(a, "refine", rep);
  const int type = mesh->GetCellType(0);
  const bool hex = type == VTK_HEXAHEDRON || type == VTK_VOXEL;
  if (!hex && type != VTK_TETRA)
    fail("refine needs a tet or hex mesh (cell 0 is of VTK type " + std::to_string(type) + ")");
  if (!a.has("--materials") && !a.has("--near") && !a.has("--mark-array"))
    fail("refine needs --materials, --near or --mark-array to say what to refine", 2);
  quality_stage(mesh, a, rep, "quality before");
  rep.qualityBefore = rep.quality;
  vtkNew<vtkBioMeshRefineTet> rt;
  vtkNew<vtkBioMeshRefineHex> rh;
  vtkBioMeshRefineBase* r = hex ? static_cast<vtkBioMeshRefineBase*>(rh) : rt;
  r->SetInputData(mesh);
  for (double m :
    a.has("--materials") ? to_list(a.get("--materials"), "--materials") : std::vector<double>())
    r->AddMaterial(int(m));
  if (a.has("--near"))
    for (const auto& s : a.options.at("--near"))
    {
      const auto p = to_list(s, "--near");
      if (p.size() != 4)
        fail("--near takes X,Y,Z,R", 2);
      r->AddSphere(p[0], p[1], p[2], p[3]);
    }
  if (a.has("--mark-array"))
    r->SetMarkArrayName(a.get("--mark-array"));
  if (a.has("--levels"))
  {
    const int n = to_int(a.get("--levels"), "--levels");
    if (n < 1 || n > (hex ? 4 : 8))
      fail(
        std::string("--levels must be between 1 and ") + (hex ? "4 for hexes" : "8 for tets"), 2);
    r->SetNumberOfLevels(n);
  }
  if (a.has("--scheme") || a.has("--smooth"))
  {
    if (!hex)
      fail(
        "--scheme and --smooth apply to hex meshes; tets are refined by longest-edge bisection", 2);
    const std::string sc = a.get("--scheme", "auto");
    if (sc == "auto")
      rh->SetScheme(vtkBioMeshRefineHex::AUTOMATIC);
    else if (sc == "convex")
      rh->SetScheme(vtkBioMeshRefineHex::CONVEX);
    else if (sc == "node")
      rh->SetScheme(vtkBioMeshRefineHex::NODE);
    else
      fail("--scheme must be auto, convex or node", 2);
    rh->SetSmooth(a.has("--smooth"));
  }
  const auto t1 = Clock::now();
  if (hex)
    run(rh.Get(), "refine");
  else
    run(rt.Get(), "refine");
  vtkSmartPointer<vtkUnstructuredGrid> out =
    vtkUnstructuredGrid::SafeDownCast(r->GetOutputDataObject(0));
  Stage st{ "refine", seconds_since(t1),
    { { "cells", double(out->GetNumberOfCells()) },
      { "points", double(out->GetNumberOfPoints()) } } };
  if (hex)
  {
    st.counts.push_back(
      { "scheme_convex", rh->GetSchemeUsed() == vtkBioMeshRefineHex::CONVEX ? 1.0 : 0.0 });
    rep.notes.push_back(
      { "scheme", rh->GetSchemeUsed() == vtkBioMeshRefineHex::CONVEX ? "convex" : "node" });
  }
  rep.stages.push_back(st);
  rep.print_last_stage();
  quality_stage(out, a, rep, "quality");
  write_output(out, rep.output, rep);
  print_before_after(rep, "refinement");
  if (a.has("--report"))
    rep.write_json(a.get("--report"));
  return 0;
}

int cmd_export(const Args& a)
{
  if (a.positional.size() != 1)
    fail("export takes one MESH", 2);
  Report rep;
  rep.command = "export";
  rep.input = a.positional[0];
  rep.output = output_of(a, ".msh");
  std::string error;
  const auto t0 = Clock::now();
  vtkSmartPointer<vtkDataObject> d = biomesh::io::read_data(rep.input, error);
  if (!d)
    fail(error);
  vtkUnstructuredGrid* mesh = vtkUnstructuredGrid::SafeDownCast(d);
  if (!mesh)
    fail("'" + rep.input + "' is not an unstructured grid");
  rep.stages.push_back(
    { "read", seconds_since(t0), { { "cells", double(mesh->GetNumberOfCells()) } } });
  rep.print_last_stage();
  if (vtkBioMeshMeshWriter::FormatForFileName(rep.output) == vtkBioMeshMeshWriter::AUTO &&
      biomesh::io::extension(rep.output) != ".vtu" && biomesh::io::extension(rep.output) != ".vtk")
    fail("export writes .msh, .inp, .mesh, .node, .exo, .stl, .off, .vtp, .vtu or .vtk", 2);
  write_output(mesh, rep.output, rep, &a);
  return 0;
}

// Hex meshes: from a label grid, and/or conformal to surfaces by layer insertion.
int cmd_hex(const Args& a)
{
  Report rep;
  rep.command = "hex";
  rep.output = output_of(a, ".vtu");
  const bool surfaces = a.has("--surface");
  if (a.positional.size() > 1 || (a.positional.empty() && !surfaces))
    fail("hex takes one LABELS volume, or --surface S.vtp with --cell-size H", 2);
  const std::string ext = biomesh::io::extension(rep.output);
  if (ext != ".vtu" && ext != ".vtk" &&
      vtkBioMeshMeshWriter::FormatForFileName(rep.output) == vtkBioMeshMeshWriter::AUTO)
    fail(
      "hex writes .vtu, .vtk, .msh, .inp, .mesh, .exo, .stl, .off or .vtp, not '" + ext + "'", 2);
  if (a.positional.empty() && a.has("--threshold"))
    fail("--threshold applies to a LABELS volume; hex --surface alone reads none", 2);
  vtkSmartPointer<vtkUnstructuredGrid> mesh;
  if (!a.positional.empty())
  {
    rep.input = a.positional[0];
    vtkSmartPointer<vtkImageData> image = read_input(rep.input, rep, threshold_of(a));
    const auto t0 = Clock::now();
    vtkNew<vtkBioMeshHexFromLabels> hx;
    hx->SetInputData(image);
    if (a.has("--resample"))
      hx->SetResampleFactor(to_int(a.get("--resample"), "--resample"));
    if (a.has("--background"))
      hx->SetBackgroundLabel(to_int(a.get("--background"), "--background"));
    if (a.has("--keep") && !surfaces)
      for (double l : to_list(a.get("--keep"), "--keep"))
        hx->AddKeepLabel(int(l));
    if (surfaces)
      hx->IncludeBackgroundOn(); // the layers need the grid on both sides of the surface
    run(hx.Get(), "hex from labels");
    mesh = hx->GetOutput();
    rep.stages.push_back({ "hex from labels", seconds_since(t0),
      { { "hexes", double(mesh->GetNumberOfCells()) },
        { "points", double(mesh->GetNumberOfPoints()) } } });
    rep.print_last_stage();
  }
  if (surfaces)
  {
    const auto& files = a.options.at("--surface");
    std::vector<vtkSmartPointer<vtkPolyData>> surf;
    double lo[3] = { 1e300, 1e300, 1e300 }, hi[3] = { -1e300, -1e300, -1e300 };
    for (const std::string& f : files)
    {
      std::string error;
      vtkSmartPointer<vtkDataObject> d = biomesh::io::read_data(f, error);
      if (!d)
        fail(error);
      vtkPolyData* pd = vtkPolyData::SafeDownCast(d);
      if (!pd || pd->GetNumberOfPolys() == 0)
        fail("'" + f + "' is not a surface with polygons (write one with biomesh3d surface)");
      double b[6];
      pd->GetBounds(b);
      for (int k = 0; k < 3; ++k)
      {
        lo[k] = std::min(lo[k], b[2 * k]);
        hi[k] = std::max(hi[k], b[2 * k + 1]);
      }
      surf.push_back(pd);
    }
    if (rep.input.empty())
      rep.input = files[0];
    if (!mesh)
    {
      if (!a.has("--cell-size"))
        fail("hex --surface needs --cell-size H (the edge of the grid's cubes)", 2);
      const double h = to_double(a.get("--cell-size"), "--cell-size");
      if (!(h > 0))
        fail("--cell-size must be positive", 2);
      const auto t0 = Clock::now();
      biomesh::VolumeMesh grid;
      try
      {
        grid = biomesh::regular_hex_grid({ lo[0] - 2 * h, lo[1] - 2 * h, lo[2] - 2 * h },
          { hi[0] + 2 * h, hi[1] + 2 * h, hi[2] + 2 * h }, h);
      }
      catch (const std::exception& e)
      {
        fail(e.what());
      }
      mesh = vtkSmartPointer<vtkUnstructuredGrid>::New();
      biomesh::vtkconv::volume_to_ugrid(grid, mesh);
      rep.stages.push_back({ "grid", seconds_since(t0),
        { { "hexes", double(mesh->GetNumberOfCells()) }, { "cell size", h } } });
      rep.print_last_stage();
    }
    const std::string keep = a.get("--keep", "inside");
    if (keep != "inside" && keep != "outside" && keep != "both")
      fail("--keep takes inside, outside or both", 2);
    const std::string cut = a.get("--intersected", "inside");
    if (cut != "inside" && cut != "outside")
      fail("--intersected takes inside or outside", 2);
    for (size_t i = 0; i < surf.size(); ++i)
    {
      const auto t0 = Clock::now();
      vtkNew<vtkBioMeshHexLayerInsertion> ins;
      ins->SetInputData(mesh);
      ins->SetSurfaceData(surf[i]);
      ins->SetIntersectedSide(cut == "inside" ? 1 : 2);
      // Surface k (from 1): its inside becomes material k; the first surface's outside 0.
      ins->SetSide1Label(int(i) + 1);
      ins->SetSide2Label(i == 0 ? 0 : -1);
      if (i == 0 && keep != "both")
        ins->SetKeep(keep == "inside" ? vtkBioMeshHexLayerInsertion::KEEP_SIDE1
                                      : vtkBioMeshHexLayerInsertion::KEEP_SIDE2);
      if (a.has("--no-improve"))
        ins->ImproveOff();
      if (a.has("--offset"))
        ins->SetOffset(to_double(a.get("--offset"), "--offset"));
      if (a.has("--rings"))
        ins->SetRings(to_int(a.get("--rings"), "--rings"));
      if (a.has("--iterations"))
        ins->SetNumberOfIterations(to_int(a.get("--iterations"), "--iterations"));
      run(ins.Get(), "hex layer insertion");
      mesh = ins->GetOutput();
      rep.stages.push_back({ "layers along " + files[i], seconds_since(t0),
        { { "hexes", double(mesh->GetNumberOfCells()) },
          { "points", double(mesh->GetNumberOfPoints()) } } });
      rep.print_last_stage();
    }
  }
  else if (a.has("--improve"))
  {
    rep.qualityBefore = nullptr;
    quality_stage(mesh, a, rep, "quality before");
    rep.qualityBefore = rep.quality;
    mesh = improve_stage(mesh, a, rep);
  }
  quality_stage(mesh, a, rep, "quality");
  write_output(mesh, rep.output, rep, &a);
  print_quality(rep.quality);
  std::printf("\npeak memory: %.0f MiB\n", biomesh::io::peak_memory_mb());
  if (a.has("--report"))
    rep.write_json(a.get("--report"));
  return 0;
}

int cmd_phantom(const Args& a)
{
  if (a.positional.size() != 1)
    fail(std::string("phantom takes one NAME (torso, spheres, liver, balls, thin, contacts, "
                     "junctions, random, random_fine)"),
      2);
  const std::string out = output_of(a, ".nrrd");
  // The phantom's own default size unless --dims is given.
  std::string error;
  biomesh::PhantomParams defaults;
  if (!biomesh::parse_phantom_spec("phantom:" + a.positional[0], defaults, error))
    fail(error);
  const std::string dims0 = std::to_string(defaults.dims[0]);
  std::string spec =
    "phantom:" + a.positional[0] + ":" + a.get("--dims", dims0) + ":" + a.get("--spacing", "1");
  vtkSmartPointer<vtkImageData> image;
  if (a.has("--seed"))
  {
    vtkNew<vtkBioMeshPhantomSource> src;
    // Parse through the spec reader for validation, then re-run with the seed.
    image = biomesh::io::read_label_image(spec, error);
    if (!image)
      fail(error);
    int dims[3];
    image->GetDimensions(dims);
    src->SetPhantomType(int(defaults.type));
    src->SetDimensions(dims);
    src->SetSpacing(image->GetSpacing());
    src->SetSeed(to_int(a.get("--seed"), "--seed"));
    src->Update();
    image = src->GetOutput();
  }
  else
  {
    image = biomesh::io::read_label_image(spec, error);
  }
  if (!image)
    fail(error);
  if (!biomesh::io::write_data(image, out, error))
    fail(error);
  int dims[3];
  image->GetDimensions(dims);
  std::printf("wrote %s: %d x %d x %d voxels\n", out.c_str(), dims[0], dims[1], dims[2]);
  return 0;
}
} // namespace

namespace
{
// glibc's malloc puts its large blocks on transparent huge pages only when asked
// (GLIBC_TUNABLES=glibc.malloc.hugetlb=1, glibc >= 2.35), and tunables are read when the
// process starts: so the command runs itself again with the tunable added. On the 25 M-voxel
// liver this took the minor page faults from 325 k to 43 k and the CPU time (user + system,
// TetGen's child included) from 29.3 s to 25.9 s. The same exec also keeps freed memory in
// the process for the next allocation instead of handing it back and having the kernel zero
// it again (blocks up to 32 MB from the heap, which is not trimmed; the passes allocate and
// free arrays of the mesh's size many times): liver at 635 k tets, six alternating pairs,
// median 25.2 -> 23.4 s CPU, 17 MB more peak memory. BIOMESH_NO_HUGEPAGES=1 keeps the process
// as it is; an exec that fails does too. Tunables the user set are kept.
void use_huge_pages(char** argv)
{
  if (std::getenv("BIOMESH_NO_HUGEPAGES"))
    return;
  const char* t = std::getenv("GLIBC_TUNABLES");
  std::string tunables = t ? t : "";
  if (tunables.find("glibc.malloc.hugetlb") != std::string::npos)
    return; // set by the user, or by this function before the exec
  tunables += std::string(tunables.empty() ? "" : ":") + "glibc.malloc.hugetlb=1";
  for (const char* kv : { "glibc.malloc.mmap_threshold=33554432",
         "glibc.malloc.trim_threshold=8589934592", "glibc.malloc.top_pad=67108864" })
    if (tunables.find(std::string(kv, std::strchr(kv, '=') - kv)) == std::string::npos)
      tunables += std::string(":") + kv;
  if (setenv("GLIBC_TUNABLES", tunables.c_str(), 1) != 0)
    return;
  execv("/proc/self/exe", argv);
  // Still here: the exec failed; go on without huge pages.
  if (t)
    setenv("GLIBC_TUNABLES", t, 1);
  else
    unsetenv("GLIBC_TUNABLES");
}
} // namespace

int main(int argc, char** argv)
{
  use_huge_pages(argv);
  // ParaView's VTK defaults to the Sequential SMP backend; use threads unless the user chose.
  if (!std::getenv("VTK_SMP_BACKEND_IN_USE"))
    vtkSMPTools::SetBackend("STDThread");
  const std::map<std::string, bool> common = { { "--threads", true }, { "--memory-limit", true },
    { "--verbose", false }, { "-o", true }, { "--report", true }, { "--help", false },
    { "-h", false } };
  std::map<std::string, bool> known = common;
  const std::string cmd = argc > 1 ? argv[1] : "";
  if (cmd == "tet" || cmd == "surface")
  {
    for (const char* k :
      { "--resample", "--background", "--keep", "--fair-iterations", "--threshold", "--decimate",
        "--decimate-min-angle", "--decimate-finish-angle", "--decimate-max-edge",
        "--decimate-thickness", "--extract", "--nets-iterations", "--min-wedge" })
      known[k] = true;
    known["--remesh"] = true;
    known["--remesh-adaptivity"] = true;
    known["--remesh-max-edge"] = true;
    for (const char* k : { "--quads", "--no-fair", "--no-decimate" })
      known[k] = false;
  }
  if (cmd == "tet")
  {
    for (const char* k :
      { "--radius-edge", "--min-dihedral", "--max-volume", "--extra-point", "--electrode",
        "--gradation", "--material-size", "--interior-size", "--tetgen-time-limit", "--bins",
        "--lattice-spacing", "--lattice-clearance", "--envelope" })
      known[k] = true;
    known["--keep-boundary"] = false;
    known["--split-boundary"] = false;
    known["--no-agreement"] = false;
    known["--no-lattice"] = false;
    known.erase("--quads");
  }
  if (cmd == "quality")
    known["--bins"] = true;
  if (cmd == "tet" || cmd == "export")
  {
    known["--msh-version"] = true;
    known["--split-interface"] = true;
    known["--per-interface"] = false;
  }
  if (cmd == "tet" || cmd == "improve")
  {
    for (const char* k : { "--method", "--iterations", "--bins", "--crease-angle" })
      known[k] = true;
    known["--fixed-surface"] = false;
    known["--no-improve"] = false;
  }
  if (cmd == "refine")
  {
    for (const char* k :
      { "--materials", "--near", "--mark-array", "--levels", "--scheme", "--bins" })
      known[k] = true;
    known["--smooth"] = false;
  }
  if (cmd == "phantom")
    for (const char* k : { "--dims", "--spacing", "--seed" })
      known[k] = true;
  if (cmd == "hex")
  {
    for (const char* k : { "--resample", "--background", "--keep", "--surface", "--cell-size",
           "--threshold", "--intersected", "--bins", "--method", "--iterations", "--msh-version",
           "--split-interface", "--offset", "--rings" })
      known[k] = true;
    for (const char* k : { "--improve", "--no-improve", "--fixed-surface", "--per-interface" })
      known[k] = false;
  }
  try
  {
    if (cmd.empty() || cmd == "-h" || cmd == "--help" || cmd == "help")
    {
      std::printf("%s", kUsage);
      return cmd.empty() ? 2 : 0;
    }
    const Args a = parse(argc, argv, known);
    if (a.has("--help") || a.has("-h"))
    {
      std::printf("%s", kUsage);
      return 0;
    }
    vtkLogger::SetStderrVerbosity(
      a.has("--verbose") ? vtkLogger::VERBOSITY_INFO : vtkLogger::VERBOSITY_WARNING);
    if (a.has("--threads"))
    {
      const int n = to_int(a.get("--threads"), "--threads");
      if (n < 1)
        fail("--threads must be at least 1", 2);
      vtkSMPTools::Initialize(n);
    }
    if (a.has("--memory-limit"))
    {
      const double mb = to_double(a.get("--memory-limit"), "--memory-limit");
      if (!(mb >= 1))
        fail("--memory-limit takes megabytes, at least 1", 2);
      biomesh::set_memory_limit_bytes(int64_t(mb * 1048576.0));
    }
    if (cmd == "tet")
      return cmd_tet(a);
    if (cmd == "surface")
      return cmd_surface(a);
    if (cmd == "quality")
      return cmd_quality(a);
    if (cmd == "phantom")
      return cmd_phantom(a);
    if (cmd == "improve")
      return cmd_improve(a);
    if (cmd == "export")
      return cmd_export(a);
    if (cmd == "refine")
      return cmd_refine(a);
    if (cmd == "hex")
      return cmd_hex(a);
    fail("unknown command '" + cmd + "'", 2);
  }
  catch (const Failure& f)
  {
    std::fflush(stdout);
    std::fprintf(stderr, "biomesh3d: error: %s%s\n", f.message.c_str(),
      f.code == 2 ? " (see biomesh3d --help)" : "");
    return f.code;
  }
  catch (const std::exception& e)
  {
    std::fflush(stdout);
    std::fprintf(stderr, "biomesh3d: error: %s\n", e.what());
    return 1;
  }
}
