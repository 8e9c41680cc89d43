#include "options.h"

#include <cctype>
#include <cmath>
#include <sstream>

#include "hex_from_labels.h"
#include "hex_layer_insertion.h"
#include "mesh_export.h"
#include "phantom.h"
#include "quality.h"
#include "tet_pipeline.h"

namespace cli
{
void fail(const std::string& msg, int code)
{
  throw Failure{ msg, code };
}

namespace
{
constexpr unsigned kTetSurface = Tet | Surface;
constexpr unsigned kLabels = Tet | Surface | Hex;    // commands that read a label volume
constexpr unsigned kWriters = Tet | Export | Hex;    // commands that write solver formats
constexpr unsigned kImprovers = Tet | Improve | Hex; // commands that run mesh improvement
constexpr unsigned kBins = Tet | Quality | Improve | Refine | Hex; // commands with a histogram

// The commands as the usage lists them, with what they take besides the options.
struct CommandSpec
{
  const char* name;
  Command bit;
  const char* synopsis;
};

const CommandSpec kCommands[] = {
  { "tet", Tet, "tet INPUT -o OUT.vtu|.msh|.inp|.mesh|.node|.exo|.stl|.off|.vtp" },
  { "surface", Surface, "surface INPUT -o OUT.vtp" },
  { "quality", Quality, "quality MESH.vtu" },
  { "hex", Hex,
    "hex LABELS -o OUT.vtu [options]\n"
    "  biomesh3d hex --surface S.vtp [--surface S2.vtp]... --cell-size H -o OUT.vtu [options]\n"
    "                (or LABELS and --surface: insert the layers into the label grid's hexes)" },
  { "export", Export, "export MESH.vtu -o OUT.msh|.inp|.mesh|.node|.exo|.stl|.off|.vtp" },
  { "improve", Improve, "improve MESH.vtu -o OUT.vtu" },
  { "refine", Refine,
    "refine MESH.vtu -o OUT.vtu (--materials L,... | --near X,Y,Z,R | --mark-array NAME)" },
  { "phantom", Phantom,
    "phantom torso|spheres|liver|balls|thin|contacts|junctions|random|random_fine|thorax|head\n"
    "                -o OUT.nrrd|.nii|.vti|.mha" },
};

using Recipe = biomesh::TetPipelineParams;
using Layers = biomesh::LayerInsertionParams;
namespace ranges = biomesh::ranges;

// The ranges of the options that set no Core parameter (the command checks the value itself
// or hands it to code that takes any value): named here, stated in the usage and checked like
// Core's. A label is a whole number within what to_int() takes.
constexpr biomesh::ParamRange kThreads = ranges::at_least("Threads", 1);
constexpr biomesh::ParamRange kMemoryLimit = ranges::at_least("MemoryLimit", 1);
constexpr biomesh::ParamRange kLabel = ranges::closed("Label", -2e9, 2e9);
constexpr biomesh::ParamRange kThreshold = ranges::finite("Threshold");
constexpr biomesh::ParamRange kSeed = ranges::closed("Seed", 0, 2e9);
// --near X,Y,Z,R: the sphere's radius (the table's range); the centre is any finite point.
constexpr biomesh::ParamRange kNearRadius = ranges::above("Radius", 0);

// clang-format off
const std::vector<OptionSpec> kOptions = {
  // Common to every command.
  { "-o", AllCommands, Takes::Value, "OUT", "the output file; its extension picks the format" },
  { "--report", AllCommands, Takes::Value, "R.json",
    "write the stages (times, counts, peak memory), materials and quality as JSON" },
  { "--threads", AllCommands, Takes::Value, "N", "SMP threads", &kThreads, "threads >= 1" },
  { "--memory-limit", AllCommands, Takes::Value, "MB",
    "refuse stages that would need more; default BIOMESH_MEMORY_LIMIT_MB or 90 % of RAM",
    &kMemoryLimit, "megabytes >= 1" },
  { "--verbose", AllCommands, Takes::Nothing, "", "VTK log messages" },
  { "--help", AllCommands, Takes::Nothing, "", "this text" },
  { "-h", AllCommands, Takes::Nothing, "", "this text" },

  // The label volume.
  { "--resample", kLabels, Takes::Value, "F",
    "majority-vote resampling factor of the label grid (default 1: the voxels as they are)",
    &Recipe::ResampleFactor, "a whole factor in [1, 64]" },
  { "--background", kLabels, Takes::Value, "L",
    "label treated as empty space, not meshed (default 0)", &kLabel, "a label in [-2e9, 2e9]" },
  { "--keep", kLabels, Takes::Value, "L,L,...",
    "labels to keep; the others merge into the background (default: all). hex --surface: "
    "inside|outside|both, the side of the first surface kept (default inside)", &kLabel,
    "labels in [-2e9, 2e9]" },
  { "--threshold", kLabels, Takes::Value, "T",
    "voxels >= T become label 1, the rest 0 (for intensity images such as CT, of any voxel "
    "type)", &kThreshold, "any finite value" },

  // The surface.
  { "--extract", kTetSurface, Takes::Value, "stairstep|nets",
    "surface extraction (default stairstep; surface nets skip fairing)" },
  { "--nets-iterations", kTetSurface, Takes::Value, "N",
    "surface-nets relaxation sweeps (default 64)", &Recipe::NetsIterations,
    "sweeps in [0, 100000]" },
  { "--square-faces", kTetSurface, Takes::Value, "auto|on|off",
    "anisotropic voxels: cut each voxel face into near-square pieces; auto (default) where its "
    "triangles would have angles below the decimation's finishing angle (spacing ratio > 2.48)" },
  { "--no-fair", kTetSurface, Takes::Nothing, "", "no fairing" },
  { "--fair-iterations", kTetSurface, Takes::Value, "N",
    "fairing iterations (fairs surface nets too)", &Recipe::FairIterations, "iterations >= 0" },
  { "--remesh", kTetSurface, Takes::OptionalNumber, "[EDGE_IN_VOXELS]",
    "remesh to this edge (default 2) instead of decimating",
    &Recipe::RemeshEdge, "the target edge length in voxels, in (0, 1000]" },
  { "--remesh-adaptivity", kTetSurface, Takes::Value, "A", "remeshing's curvature tolerance",
    &Recipe::RemeshAdaptivity, "a tolerance fraction in [0, 10]" },
  { "--remesh-max-edge", kTetSurface, Takes::Value, "VOXELS", "remeshing's longest edge",
    &Recipe::RemeshMaxEdge, "a length in voxels >= 0 (0: 4 x the target edge)" },
  { "--no-decimate", kTetSurface, Takes::Nothing, "", "no decimation" },
  { "--decimate", kTetSurface, Takes::Value, "REDUCTION", "decimate (with this target reduction)",
    &Recipe::TargetReduction, "the fraction of triangles to remove, in [0, 1)" },
  { "--decimate-min-angle", kTetSurface, Takes::Value, "DEG",
    "no collapse may create a smaller triangle angle (15)", &Recipe::DecimateMinimumAngle,
    "degrees in [0, 60)" },
  { "--decimate-finish-angle", kTetSurface, Takes::Value, "DEG",
    "the finishing clean-up's angle (22)", &Recipe::DecimateFinishAngle, "degrees in [0, 60)" },
  { "--decimate-blocks", kTetSurface, Takes::Value, "N",
    "decimate in N blocks in parallel, then their seams (0: 2 per 800,000 triangles from 100,000, <= 8)",
    &Recipe::DecimateBlocks, "a block count in [0, 64] (0: automatic, 1: serial)" },
  { "--decimate-max-edge", kTetSurface, Takes::Value, "VOXELS",
    "longest edge a collapse may create, x the median input edge (default 0)",
    &Recipe::DecimateMaximumEdge, "a multiple of the voxel size, 0 or >= 1 (0: no bound)" },
  { "--decimate-thickness", kTetSurface, Takes::Value, "F",
    "edges <= F x the local layer thickness (default 2)", &Recipe::DecimateThicknessFactor,
    "a multiple of the local layer thickness, 0 or in [0.5, 1e6] (0: off)" },
  { "--min-wedge", kTetSurface, Takes::Value, "DEG",
    "smallest material wedge fairing and decimation leave (20)", &Recipe::MinimumWedgeAngle,
    "degrees in [0, 120)" },
  { "--quads", Surface, Takes::Nothing, "", "voxel faces as quads (with --no-fair --no-decimate)" },

  // TetGen.
  { "--radius-edge", Tet, Takes::Value, "R", "TetGen's radius-edge ratio bound",
    &Recipe::RadiusEdgeRatio, "a ratio bound in [0, 100] (0: no quality refinement)" },
  { "--min-dihedral", Tet, Takes::Value, "DEG", "TetGen's smallest dihedral angle",
    &Recipe::MinDihedralAngle, "degrees in [0, 70)" },
  { "--max-volume", Tet, Takes::Value, "V", "largest tet volume",
    &Recipe::MaxVolume, "a volume >= 0 (0: none)" },
  { "--interior-size", Tet, Takes::Value, "F",
    "interior volume bound, x the mean surface edge (1.6 unless --no-decimate or --max-volume)",
    &biomesh::TetrahedralizeParams::InteriorEdgeFactor,
    "a factor of the mean surface edge in [0, 1000] (0: off)" },
  { "--blocks", Tet, Takes::Value, "N",
    "TetGen in N blocks at once with shared seams, merged into one mesh (1)", &Recipe::Blocks,
    "a block count in [1, 64]" },
  { "--no-lattice", Tet, Takes::Nothing, "", "no interior lattice points" },
  { "--lattice-spacing", Tet, Takes::Value, "F", "interior lattice spacing (0.95)",
    &Recipe::LatticeSpacing,
    "a factor in [0.05, 10] of the edge of the volume bound's regular tet" },
  { "--lattice-clearance", Tet, Takes::Value, "F",
    "the lattice's distance from the surface (0.8)",
    &Recipe::LatticeClearance, "a factor in [0.25, 10] of the lattice spacing" },
  { "--keep-boundary", Tet, Takes::Nothing, "",
    "TetGen keeps the surface as it is (-Y; the default after decimation)" },
  { "--split-boundary", Tet, Takes::Nothing, "", "TetGen may split the surface" },
  { "--extra-point", Tet, Takes::Value, "X,Y,Z", "a node of the mesh (repeatable)",
    &biomesh::TetrahedralizeParams::ExtraPoints, "coordinates, each finite" },
  { "--electrode", Tet, Takes::Value, "X,Y,Z,R,SIZE",
    "a sphere of this radius meshed at this edge length (repeatable; R and SIZE > 0)" },
  { "--material-size", Tet, Takes::Value, "LABEL:SIZE",
    "target edge length in one material (repeatable; SIZE > 0)" },
  { "--gradation", Tet, Takes::Value, "G", "growth of the sizes away from them (1.3)",
    &Recipe::Gradation, "a growth factor in (1, 10]" },
  { "--tetgen-time-limit", Tet, Takes::Value, "S", "stop TetGen after this many seconds",
    &Recipe::TimeLimit, "seconds >= 0 (0: none)" },
  { "--no-agreement", Tet, Takes::Nothing, "", "skip the voxel-centre label agreement" },

  // Improvement.
  { "--no-improve", kImprovers, Takes::Nothing, "", "no mesh improvement (hex: of the layers)" },
  { "--no-fallback", Tet, Takes::Nothing, "",
    "stop with the error where the route cannot give TetGen a surface with one label per region "
    "(default: mesh again by the next safer route, nets or remesh -> fair and decimate -> the "
    "exact stair-step surface, with a warning)" },
  { "--improve", Hex, Takes::Nothing, "", "improve the hexes from labels" },
  { "--method", kImprovers, Takes::Value, "M",
    "improvement: full|shape|untangle|smart-laplacian|laplacian" },
  { "--iterations", kImprovers, Takes::Value, "N",
    "improvement iterations (hex layers: 30)", &Recipe::ImproveIterations,
    "iterations >= 0 (hex layers: in [0, 1000])" },
  { "--fixed-surface", kImprovers, Takes::Nothing, "", "improvement keeps the surface nodes" },
  { "--crease-angle", Tet | Improve, Takes::Value, "DEG",
    "surface nodes on creases sharper than this stay on them (10)",
    &Recipe::CreaseAngle, "degrees in [0, 90]" },
  { "--envelope", Tet, Takes::Value, "VOXELS",
    "how far the worst-cell passes may move surface nodes off the surface (0.5; the outer "
    "boundary outwards only where the background outside is clear; 0: off)",
    &Recipe::Envelope, "voxels in [0, 0.5]" },

  // Hexes.
  { "--surface", Hex, Takes::Value, "S.vtp",
    "insert hex layers along this surface (repeatable; surface k's inside becomes material k; "
    "into a LABELS grid, the labels follow the surfaces)" },
  { "--cell-size", Hex, Takes::Value, "H",
    "the edge of the grid's cubes (with --surface alone)", &biomesh::kHexCellSize,
    "a length > 0" },
  { "--intersected", Hex, Takes::Value, "inside|outside",
    "the side cut hexes go to (default inside)" },
  { "--offset", Hex, Takes::Value, "F",
    "distance of the pulled-apart nodes from the surface, x the local hex edge (0.35)",
    &Layers::Offset, "a fraction of the local hex edge in (0, 0.5)" },
  { "--rings", Hex, Takes::Value, "N",
    "the improvement covers the layers and this many rings of hexes around them (3)",
    &Layers::Rings, "rings in [0, 20]" },

  // Refinement.
  { "--materials", Refine, Takes::Value, "L,L,...", "refine the cells of these materials",
    &kLabel, "labels in [-2e9, 2e9]" },
  { "--near", Refine, Takes::Value, "X,Y,Z,R", "refine the cells in this sphere (repeatable)",
    &kNearRadius, "a radius R > 0" },
  { "--mark-array", Refine, Takes::Value, "NAME", "refine the cells this cell array marks" },
  { "--levels", Refine, Takes::Value, "N",
    "refinement levels (default 1; in [0, 8] for tets, [0, 4] for hexes)" },
  { "--scheme", Refine, Takes::Value, "auto|convex|node", "hex refinement scheme" },
  { "--smooth", Refine, Takes::Nothing, "", "smooth the refined hexes" },

  // Output.
  { "--bins", kBins, Takes::Value, "N", "scaled Jacobian histogram bins",
    &biomesh::kHistogramBins, "bins in [1, 10000]" },
  { "--msh-version", kWriters, Takes::Value, "V", "Gmsh format version",
    &biomesh::ExportOptions::MshVersion, "2.2 or 4.1, in [2.2, 4.1]" },
  { "--split-interface", kWriters, Takes::Value, "A,B",
    "duplicate the nodes between labels A and B (repeatable)", &kLabel,
    "labels in [-2e9, 2e9]" },
  { "--per-interface", kWriters, Takes::Nothing, "", "surfaces per interface" },

  // Phantoms.
  { "--dims", Phantom, Takes::Value, "NXxNYxNZ", "voxels (the phantom's own size by default)",
    &biomesh::PhantomParams::Dimensions, "voxels per axis in [1, 100000]" },
  { "--spacing", Phantom, Takes::Value, "SXxSYxSZ",
    "voxel size (1; thorax: its dims in a 358.4x358.4x277.5 mm box)",
    &biomesh::PhantomParams::Spacing, "a size > 0 per axis" },
  { "--seed", Phantom, Takes::Value, "N", "random phantoms' seed", &kSeed, "a seed in [0, 2e9]" },
};
// clang-format on

const OptionSpec* find_option(const std::string& name)
{
  for (const OptionSpec& o : kOptions)
    if (name == o.name)
      return &o;
  return nullptr;
}

unsigned command_bit(const std::string& name)
{
  for (const CommandSpec& c : kCommands)
    if (name == c.name)
      return c.bit;
  return 0;
}

// `text` in lines of at most `width` characters, each after `indent` spaces.
std::string wrapped(const std::string& text, size_t indent, size_t width)
{
  std::string out, line;
  std::istringstream in(text);
  std::string word;
  while (in >> word)
  {
    if (!line.empty() && indent + line.size() + 1 + word.size() > width)
    {
      out += std::string(indent, ' ') + line + "\n";
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
  }
  if (!line.empty())
    out += std::string(indent, ' ') + line + "\n";
  return out;
}
} // namespace

const std::vector<OptionSpec>& option_table()
{
  return kOptions;
}

const OptionSpec& option(const std::string& name)
{
  const OptionSpec* o = find_option(name);
  if (!o)
    fail("internal: " + name + " is not in the option table");
  return *o;
}

std::string usage_text()
{
  std::string s = "usage:\n";
  for (const CommandSpec& c : kCommands)
  {
    const std::string synopsis = c.synopsis;
    s += "  biomesh3d " + synopsis +
         (synopsis.find("[options]") == std::string::npos ? " [options]\n" : "\n");
  }
  s += "INPUT: a label volume (.nrrd .nhdr .nii .nii.gz .mha .mhd .vti .inr .inr.gz) or "
       "phantom:NAME[:DIMS[:SPACING]]\n"
       "  e.g. phantom:torso, phantom:torso:96, phantom:liver:438x353x165:0.8x0.8x1.5\n"
       "options (the commands that take them in brackets):\n";
  for (const OptionSpec& o : kOptions)
  {
    std::string head = std::string("  ") + o.name;
    if (*o.metavar)
      head += std::string(" ") + o.metavar;
    std::string which;
    if (o.commands == AllCommands)
      which = "all";
    else
      for (const CommandSpec& c : kCommands)
        if (o.commands & c.bit)
          which += (which.empty() ? "" : " ") + std::string(c.name);
    s += head + "  [" + which + "]\n";
    std::string help = o.help;
    if (o.range)
      help += "; " + std::string(o.range);
    s += wrapped(help, 6, 100);
  }
  return s;
}

Args parse(int argc, char** argv)
{
  Args a;
  a.command = argc > 1 ? argv[1] : "";
  const unsigned bit = command_bit(a.command);
  for (int i = 2; i < argc; ++i)
  {
    std::string s = argv[i];
    if (s.size() > 1 && s[0] == '-' && !(s.size() > 1 && (std::isdigit(s[1]) || s[1] == '.')))
    {
      const OptionSpec* o = find_option(s);
      // An unknown command takes the common options only (and then fails as unknown).
      if (!o || (!(o->commands & bit) && o->commands != AllCommands))
        fail("unknown option '" + s + "' for '" + a.command + "'", 2);
      if (o->takes == Takes::OptionalNumber)
      {
        // Optional value: a number.
        const bool value = i + 1 < argc && (std::isdigit(argv[i + 1][0]) || argv[i + 1][0] == '.');
        a.options[s].push_back(value ? argv[++i] : "");
      }
      else if (o->takes == Takes::Value)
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

std::optional<double> checked_number(const Args& a, const std::string& opt)
{
  if (!a.has(opt))
    return std::nullopt;
  const OptionSpec* o = find_option(opt);
  const double v = to_double(a.get(opt), opt);
  if (!o || !o->core || !o->range)
    fail("internal: " + opt + " has no range in the option table");
  check_option(opt, *o->core, v);
  return v;
}

void check_option(const std::string& what, const biomesh::ParamRange& range, double v)
{
  if (!range.contains(v))
    fail(what + " " + range.refusal(v), 2);
}

std::vector<double> checked_list(const std::string& s, const std::string& opt)
{
  const biomesh::ParamRange* range = option(opt).core;
  if (!range)
    fail("internal: " + opt + " has no range in the option table");
  std::vector<double> v = to_list(s, opt);
  for (double x : v)
    check_option(opt, *range, x);
  return v;
}

std::vector<int> checked_labels(const std::string& s, const std::string& opt)
{
  std::vector<int> labels;
  for (double l : checked_list(s, opt))
    labels.push_back(to_int(biomesh::format_param(l), opt));
  return labels;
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
} // namespace cli
