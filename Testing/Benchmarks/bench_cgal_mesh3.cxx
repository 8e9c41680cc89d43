// CGAL Mesh_3 on a label volume, for the side-by-side comparison of issue 4 (an improved mesh
// of about 600 k tets from a 25 M-voxel volume in no more CPU than CGAL needs). Optional and
// outside the library: built only with -DBIOMESH_BENCH_CGAL=ON and Debian's libcgal-dev
// (header-only, GPL-3.0+: this executable is GPL; it links the BioMesh3D library only for its
// quality metrics, and the library does not use CGAL).
//
//   biomesh_bench_cgal_mesh3 LABELS.nrrd [--cell-size H] [--facet-size H] [--facet-distance D]
//                            [--no-perturb] [--no-exude] [--no-time-limit] [--medit OUT.mesh]
//
// Reads a raw uint8 NRRD (what `biomesh3d phantom` writes), meshes every nonzero label with
// CGAL's labelled-image domain (facet angle 30, radius-edge 3, sizes in world units: defaults
// chosen to give ~624 k tets on the 438x353x165 liver phantom), then sliver perturbation and
// exudation as make_mesh_3 does by default, sequentially (biomesh_bench_cgal_mesh3) or in
// parallel with TBB (biomesh_bench_cgal_mesh3_tbb: Parallel_tag, CGAL_CONCURRENT_MESH_3). Prints
// CPU and wall seconds per step, peak memory, the number of tets and their quality (scaled Jacobian
// and minimum dihedral angle, by the library's own metric functions), one `key value` per line for
// bench_pipeline.py --cgal. make_mesh_3 gives the perturbation and the exudation each the
// refinement's time at most (CGAL 5.5, refine_mesh_3.h); the steps are run here one by one with
// that same limit so that their times can be told apart. --no-time-limit runs them to the end (the
// exudation then takes ~6x the refinement on the liver).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Image_3.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/make_mesh_3.h>

#include <sys/resource.h>

#include "quality.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

namespace
{
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Domain = CGAL::Labeled_mesh_domain_3<K>;
#if defined(CGAL_CONCURRENT_MESH_3) && defined(CGAL_LINKED_WITH_TBB)
using Concurrency = CGAL::Parallel_tag; // biomesh_bench_cgal_mesh3_tbb: TBB on every core
#else
using Concurrency = CGAL::Sequential_tag;
#endif
using Tr = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, Concurrency>::type;
using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr>;
using Criteria = CGAL::Mesh_criteria_3<Tr>;
namespace params = CGAL::parameters;

double cpu_seconds()
{
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double peak_mb()
{
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;
}

double wall_seconds()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// A raw uint8 NRRD: sizes, spacing from "spacings" or the diagonal of "space directions".
bool read_nrrd(const std::string& path, std::array<int, 3>& n, std::array<double, 3>& h,
  std::vector<unsigned char>& data, std::string& error)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
    return error = "cannot open " + path, false;
  std::string line;
  std::getline(in, line);
  if (line.rfind("NRRD", 0) != 0)
    return error = path + " is not a NRRD file", false;
  n = { 0, 0, 0 };
  h = { 1, 1, 1 };
  std::string type, encoding = "raw";
  while (std::getline(in, line) && !line.empty())
  {
    if (line[0] == '#')
      continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos)
      continue;
    const std::string key = line.substr(0, colon);
    std::string value = line.substr(colon + 1);
    value.erase(0, value.find_first_not_of(' '));
    if (key == "type")
      type = value;
    else if (key == "encoding")
      encoding = value;
    else if (key == "sizes")
      std::istringstream(value) >> n[0] >> n[1] >> n[2];
    else if (key == "spacings")
      std::istringstream(value) >> h[0] >> h[1] >> h[2];
    else if (key == "space directions")
    {
      for (char& c : value)
        if (c == '(' || c == ')' || c == ',')
          c = ' ';
      double d[9];
      std::istringstream s(value);
      for (double& x : d)
        s >> x;
      if (s)
        h = { d[0], d[4], d[8] };
    }
  }
  if ((type != "uint8" && type != "unsigned char" && type != "uchar") || encoding != "raw")
    return error = path + ": only raw uint8 NRRD is read here (type '" + type + "', encoding '" +
                   encoding + "')",
           false;
  if (n[0] <= 0 || n[1] <= 0 || n[2] <= 0)
    return error = path + ": no sizes", false;
  data.resize(size_t(n[0]) * size_t(n[1]) * size_t(n[2]));
  in.read(reinterpret_cast<char*>(data.data()), std::streamsize(data.size()));
  if (size_t(in.gcount()) != data.size())
    return error = path + ": fewer voxels than its sizes say", false;
  return true;
}

struct Quality
{
  double minSJ = 1, sumSJ = 0, minDihedral = 180;
  long tets = 0;
};

// The tet's scaled Jacobian and smallest dihedral angle, by the functions behind BioMesh
// Quality (and so behind our own report's figures).
void add_tet(Quality& q, const double p[4][3])
{
  const double sj = biomesh::tet_scaled_jacobian(p);
  double lo = 0, hi = 0;
  biomesh::tet_dihedral_range(p, lo, hi);
  q.minSJ = std::min(q.minSJ, sj);
  q.sumSJ += sj;
  q.minDihedral = std::min(q.minDihedral, lo);
  ++q.tets;
}
} // namespace

int main(int argc, char** argv)
{
  if (argc < 2)
  {
    std::fprintf(stderr,
      "usage: %s LABELS.nrrd [--cell-size H] [--facet-size H] [--facet-distance D] [--no-perturb] "
      "[--no-exude] [--no-time-limit] [--medit OUT.mesh]\n",
      argv[0]);
    return 2;
  }
  double cellSize = 2.4, facetSize = 2.4, facetDistance = 0.8;
  bool perturb = true, exude = true, timeLimit = true;
  std::string medit;
  for (int i = 2; i < argc; ++i)
  {
    const std::string a = argv[i];
    auto value = [&]() -> const char*
    {
      if (i + 1 >= argc)
      {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--cell-size")
      cellSize = std::atof(value());
    else if (a == "--facet-size")
      facetSize = std::atof(value());
    else if (a == "--facet-distance")
      facetDistance = std::atof(value());
    else if (a == "--no-perturb")
      perturb = false;
    else if (a == "--no-exude")
      exude = false;
    else if (a == "--no-time-limit")
      timeLimit = false;
    else if (a == "--medit")
      medit = value();
    else
    {
      std::fprintf(stderr, "unknown option %s\n", a.c_str());
      return 2;
    }
  }
  std::printf("concurrency %s\n",
    std::is_same<Concurrency, CGAL::Sequential_tag>::value ? "sequential" : "parallel (TBB)");
  const double c0 = cpu_seconds(), w0 = wall_seconds();
  std::array<int, 3> n;
  std::array<double, 3> h;
  std::vector<unsigned char> labels;
  std::string error;
  if (!read_nrrd(argv[1], n, h, labels, error))
  {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  _image* im = _createImage(std::size_t(n[0]), std::size_t(n[1]), std::size_t(n[2]), 1, float(h[0]),
    float(h[1]), float(h[2]), 1, WK_FIXED, SGN_UNSIGNED);
  std::memcpy(im->data, labels.data(), labels.size());
  labels = std::vector<unsigned char>();
  CGAL::Image_3 image(im);
  const double c1 = cpu_seconds(), w1 = wall_seconds();
  std::printf("read_cpu_s %.3f\nread_wall_s %.3f\n", c1 - c0, w1 - w0);

  Domain domain = Domain::create_labeled_image_mesh_domain(image);
  Criteria criteria(params::facet_angle = 30, params::facet_size = facetSize,
    params::facet_distance = facetDistance, params::cell_radius_edge_ratio = 3,
    params::cell_size = cellSize);
  C3t3 c3t3 = CGAL::make_mesh_3<C3t3>(domain, criteria, params::no_perturb(), params::no_exude());
  const double c2 = cpu_seconds(), w2 = wall_seconds();
  std::printf("mesh_cpu_s %.3f\nmesh_wall_s %.3f\nmesh_tets %zu\n", c2 - c1, w2 - w1,
    std::size_t(c3t3.number_of_cells_in_complex()));
  // As make_mesh_3 runs them by default: each with a time limit of the refinement's time
  // (CGAL's timer; 0 = none with --no-time-limit).
  const double limit = timeLimit ? w2 - w1 : 0.0;
  if (perturb)
    CGAL::perturb_mesh_3(c3t3, domain, params::time_limit = limit);
  const double c3 = cpu_seconds(), w3 = wall_seconds();
  if (exude)
    CGAL::exude_mesh_3(c3t3, params::time_limit = limit);
  const double c4 = cpu_seconds(), w4 = wall_seconds();
  std::printf("perturb_cpu_s %.3f\nperturb_wall_s %.3f\nexude_cpu_s %.3f\nexude_wall_s %.3f\n",
    c3 - c2, w3 - w2, c4 - c3, w4 - w3);

  Quality q;
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c)
  {
    double p[4][3];
    for (int i = 0; i < 4; ++i)
    {
      const auto& wp = c->vertex(i)->point();
      p[i][0] = wp.x();
      p[i][1] = wp.y();
      p[i][2] = wp.z();
    }
    add_tet(q, p);
  }
  const double c5 = cpu_seconds();
  if (!medit.empty())
  {
    std::ofstream out(medit);
    c3t3.output_to_medit(out);
  }
  std::printf("total_cpu_s %.3f\ntotal_wall_s %.3f\npeak_mb %.1f\ntets %ld\n", c4 - c0, w4 - w0,
    peak_mb(), q.tets);
  std::printf("scaled_jacobian_min %.4f\nscaled_jacobian_avg %.4f\nmin_dihedral_deg "
              "%.2f\nquality_cpu_s %.3f\n",
    q.minSJ, q.tets ? q.sumSJ / double(q.tets) : 0.0, q.minDihedral, c5 - c4);
  return 0;
}
