// Hex refinement: both schemes conformal on regular grids and on hex-pipeline meshes, the
// convex scheme's 27:1 split and growth, the node scheme's sparsity on a wire, the automatic
// rule, quality, volumes, materials, determinism and bad input.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>

#include "ellipsoid.h"
#include "errors.h"
#include "hex_from_labels.h"
#include "hex_layer_insertion.h"
#include "hex_refine.h"
#include "hex_templates.h"
#include "hex_test_helpers.h"
#include "improve_mesh.h"
#include "memory_budget.h"
#include "phantom.h"
#include "test_helpers.h"

using namespace biomesh;
using namespace biomesh::test;

namespace
{
double total_volume(const VolumeMesh& m)
{
  double v = 0;
  for (int64_t c = 0; c < m.cell_count(); ++c)
  {
    double p[8][3];
    hex_points(m, c, p);
    v += hex_volume(p);
  }
  return v;
}

// Conformal, closed, same boundary area and volume as the input, nothing inverted.
void expect_conformal_refinement(const VolumeMesh& in, const VolumeMesh& out, const char* what)
{
  const Conformity a = conformity(in), b = conformity(out);
  EXPECT_EQ(b.overShared, 0) << what;
  EXPECT_EQ(b.openEdges, 0) << what;
  // A hanging node would leave unshared faces inside: extra boundary area.
  EXPECT_NEAR(b.boundaryArea, a.boundaryArea, 1e-9 * a.boundaryArea) << what;
  EXPECT_NEAR(total_volume(out), total_volume(in), 1e-9 * total_volume(in)) << what;
  EXPECT_EQ(quality(out).inverted, 0) << what;
}

std::vector<uint8_t> box_marks(
  const VolumeMesh& m, const std::array<double, 3>& lo, const std::array<double, 3>& hi)
{
  std::vector<uint8_t> mk(size_t(m.cell_count()), 0);
  for (int64_t c = 0; c < m.cell_count(); ++c)
  {
    double p[8][3];
    hex_points(m, c, p);
    double cen[3] = { 0, 0, 0 };
    for (int i = 0; i < 8; ++i)
      for (int k = 0; k < 3; ++k)
        cen[k] += p[i][k] / 8;
    mk[size_t(c)] = cen[0] > lo[0] && cen[0] < hi[0] && cen[1] > lo[1] && cen[1] < hi[1] &&
                    cen[2] > lo[2] && cen[2] < hi[2];
  }
  return mk;
}
} // namespace

TEST(HexTemplates, SupportedConfigurations)
{
  EXPECT_TRUE(hex_template_supported(0));
  EXPECT_TRUE(hex_template_supported(0x01));  // a corner
  EXPECT_TRUE(hex_template_supported(0x03));  // edge 0-1
  EXPECT_TRUE(hex_template_supported(0x0F));  // face 0-1-2-3
  EXPECT_TRUE(hex_template_supported(0xFF));  // all
  EXPECT_FALSE(hex_template_supported(0x05)); // diagonal of a face
  EXPECT_FALSE(hex_template_supported(0x07)); // three of a face
  EXPECT_FALSE(hex_template_supported(0x41)); // opposite corners
  EXPECT_EQ(hex_template(0xFF).hexes.size(), 27u);
  EXPECT_THROW(hex_template(0x05), std::invalid_argument);
}

TEST(RefineHex, ConvexScheme27To1OnMarkedHexesConformal)
{
  const VolumeMesh g = regular_hex_grid({ 0, 0, 0 }, { 6, 6, 6 }, 1.0, 4);
  HexRefineParams p;
  p.scheme = HexRefineScheme::Convex;
  p.marked = box_marks(g, { 2, 2, 2 }, { 4, 4, 4 }); // a 2x2x2 block
  HexRefineReport rep;
  const HexRefineResult r = refine_hexes(g, p, &rep);
  std::printf("convex: %lld -> %lld hexes, marked nodes %lld, grown %lld\n",
    (long long)rep.cells_in, (long long)rep.cells_out, (long long)rep.marked_nodes,
    (long long)rep.grown_nodes);
  expect_conformal_refinement(g, r.mesh, "convex block");
  // Each marked hex splits 27:1 (its children are exactly a third of its size).
  std::map<int64_t, int> children;
  for (int64_t c = 0; c < r.mesh.cell_count(); ++c)
    ++children[r.parent[size_t(c)]];
  for (int64_t c = 0; c < g.cell_count(); ++c)
    if (p.marked[size_t(c)])
      EXPECT_EQ(children[c], 27) << "hex " << c;
  EXPECT_EQ(rep.grown_nodes, rep.marked_nodes); // a box is convex already
  for (int64_t c = 0; c < r.mesh.cell_count(); ++c)
    EXPECT_EQ(r.mesh.material[size_t(c)], 4);
  const Quality q = quality(r.mesh);
  std::printf("convex: min scaled Jacobian %.3f (input 1)\n", q.minSJ);
  EXPECT_GT(q.minSJ, 0.2);
}

TEST(RefineHex, ConvexGrowthMakesEveryHexATemplate)
{
  const VolumeMesh g = regular_hex_grid({ 0, 0, 0 }, { 5, 5, 5 }, 1.0, 1);
  // An L-shaped mark and a diagonal pair: both need growth.
  HexRefineParams p;
  p.scheme = HexRefineScheme::Convex;
  p.marked = box_marks(g, { 1, 1, 1 }, { 3, 2, 2 });
  const std::vector<uint8_t> b = box_marks(g, { 1, 1, 1 }, { 2, 3, 2 });
  for (size_t i = 0; i < b.size(); ++i)
    p.marked[i] |= b[i];
  HexRefineReport rep;
  const HexRefineResult r = refine_hexes(g, p, &rep);
  EXPECT_GT(rep.grown_nodes, rep.marked_nodes);
  expect_conformal_refinement(g, r.mesh, "convex L");
  std::vector<uint8_t> nodes(size_t(g.point_count()), 0);
  nodes[0] = 1;
  nodes[size_t(g.point_count() - 1)] = 1;
  const std::vector<uint8_t> grown = grow_hex_marks_convex(g, nodes);
  for (int64_t c = 0; c < g.cell_count(); ++c)
  {
    unsigned m = 0;
    for (int i = 0; i < 8; ++i)
      m |= unsigned(grown[size_t(g.cells[size_t(8 * c + i)])] != 0) << i;
    EXPECT_TRUE(hex_template_supported(m)) << "hex " << c << " mask " << m;
  }
}

TEST(RefineHex, NodeSchemeConformalAndSparseOnAWire)
{
  const VolumeMesh g = regular_hex_grid({ 0, 0, 0 }, { 8, 8, 8 }, 1.0, 2);
  // A wire electrode: small spheres along a diagonal line through nodes.
  HexRefineParams p;
  for (int i = 1; i < 8; ++i)
    p.near.push_back({ double(i), double(i), 4.0, 0.1 });
  p.scheme = HexRefineScheme::Node;
  HexRefineReport node;
  const HexRefineResult rn = refine_hexes(g, p, &node);
  expect_conformal_refinement(g, rn.mesh, "node wire");
  p.scheme = HexRefineScheme::Convex;
  HexRefineReport convex;
  const HexRefineResult rc = refine_hexes(g, p, &convex);
  expect_conformal_refinement(g, rc.mesh, "convex wire");
  std::printf("wire: node scheme %lld hexes, convex scheme %lld hexes (input %lld); marked nodes "
              "%lld, grown %lld\n",
    (long long)node.cells_out, (long long)convex.cells_out, (long long)g.cell_count(),
    (long long)node.marked_nodes, (long long)node.grown_nodes);
  EXPECT_LT(node.cells_out - g.cell_count(), (convex.cells_out - g.cell_count()) / 2);
  const Quality qn = quality(rn.mesh), qc = quality(rc.mesh);
  std::printf("wire: min scaled Jacobian node %.3f, convex %.3f\n", qn.minSJ, qc.minSJ);
  EXPECT_GT(qn.minSJ, 0.1);
  // The automatic rule: the diagonal wire's convex growth more than doubles the marks.
  p.scheme = HexRefineScheme::Automatic;
  HexRefineReport autoRep;
  refine_hexes(g, p, &autoRep);
  EXPECT_GE(autoRep.grown_nodes, 2 * autoRep.marked_nodes);
  EXPECT_EQ(autoRep.used, HexRefineScheme::Node);
  // A compact block: growth changes nothing, so automatic takes the convex scheme.
  HexRefineParams blk;
  blk.marked = box_marks(g, { 2, 2, 2 }, { 5, 5, 5 });
  refine_hexes(g, blk, &autoRep);
  EXPECT_LT(autoRep.grown_nodes, 2 * autoRep.marked_nodes);
  EXPECT_EQ(autoRep.used, HexRefineScheme::Convex);
}

TEST(RefineHex, NodeSchemeFullyMarkedHexAndLevels)
{
  const VolumeMesh g = regular_hex_grid({ 0, 0, 0 }, { 3, 3, 3 }, 1.0, 1);
  HexRefineParams p;
  p.scheme = HexRefineScheme::Node;
  p.marked.assign(size_t(g.cell_count()), 0);
  p.marked[13] = 1; // the centre hex, all eight corners marked
  HexRefineReport rep;
  const HexRefineResult r = refine_hexes(g, p, &rep);
  int children = 0;
  for (int64_t par : r.parent)
    children += par == 13;
  std::printf("node scheme, one fully marked hex: %d children, mesh %lld -> %lld\n", children,
    (long long)rep.cells_in, (long long)rep.cells_out);
  expect_conformal_refinement(g, r.mesh, "node full");
  p.levels = 2;
  const HexRefineResult r2 = refine_hexes(g, p);
  EXPECT_GT(r2.mesh.cell_count(), r.mesh.cell_count());
  expect_conformal_refinement(g, r2.mesh, "node 2 levels");
  p.scheme = HexRefineScheme::Convex;
  const HexRefineResult c2 = refine_hexes(g, p);
  expect_conformal_refinement(g, c2.mesh, "convex 2 levels");
}

TEST(RefineHex, HexPipelineMeshesAndMaterials)
{
  PhantomParams pp;
  pp.dims = { 20, 18, 16 };
  const LabelVolume v = make_phantom(pp);
  const VolumeMesh h = hex_from_labels(v);
  for (HexRefineScheme s : { HexRefineScheme::Convex, HexRefineScheme::Node })
  {
    HexRefineParams p;
    p.scheme = s;
    p.materials = { 3 }; // the heart
    const HexRefineResult r = refine_hexes(h, p);
    expect_conformal_refinement(
      h, r.mesh, s == HexRefineScheme::Convex ? "torso convex" : "torso node");
    std::map<int32_t, double> before, after;
    for (int64_t c = 0; c < h.cell_count(); ++c)
    {
      double q[8][3];
      hex_points(h, c, q);
      before[h.material[size_t(c)]] += hex_volume(q);
    }
    for (int64_t c = 0; c < r.mesh.cell_count(); ++c)
    {
      EXPECT_EQ(r.mesh.material[size_t(c)], h.material[size_t(r.parent[size_t(c)])]);
      double q[8][3];
      hex_points(r.mesh, c, q);
      after[r.mesh.material[size_t(c)]] += hex_volume(q);
    }
    for (const auto& kv : before)
      EXPECT_NEAR(after[kv.first], kv.second, 1e-9 * kv.second) << "material " << kv.first;
  }
  // A mesh from layer insertion (curved, non-box hexes).
  const VolumeMesh grid = regular_hex_grid({ -1.3, -1.3, -1.3 }, { 1.3, 1.3, 1.3 }, 0.26, 0);
  const LayerInsertionResult li =
    insert_hex_layers(grid, bumpy_ellipsoid({ 0, 0, 0 }, { 0.9, 0.8, 0.7 }, 0, 3, 3));
  const Quality q0 = quality(li.mesh);
  for (HexRefineScheme s : { HexRefineScheme::Convex, HexRefineScheme::Node })
  {
    HexRefineParams p;
    p.scheme = s;
    p.near = { { 0.8, 0.0, 0.0, 0.35 } };
    const HexRefineResult r = refine_hexes(li.mesh, p);
    expect_conformal_refinement(li.mesh, r.mesh, "layer-insertion mesh");
    const Quality q = quality(r.mesh);
    ImproveParams ip;
    ip.topological = false;
    const VolumeMesh smoothed = improve_mesh(r.mesh, ip);
    const Quality qs = quality(smoothed);
    std::printf(
      "layer-insertion mesh, %s scheme: min scaled Jacobian %.3f -> %.3f (%.3f after smoothing)\n",
      s == HexRefineScheme::Convex ? "convex" : "node", q0.minSJ, q.minSJ, qs.minSJ);
    // The stated bounds (README): the convex templates keep at least 0.3 of the input's
    // minimum scaled Jacobian, the node template at least 0.1 (0.43 and 0.24 on cubes).
    EXPECT_GT(q.minSJ, (s == HexRefineScheme::Convex ? 0.3 : 0.1) * q0.minSJ);
    EXPECT_EQ(qs.inverted, 0);
    EXPECT_GE(qs.minSJ, q.minSJ);
  }
}

TEST(RefineHex, DeterministicAndBadInput)
{
  const VolumeMesh g = regular_hex_grid({ 0, 0, 0 }, { 4, 4, 4 }, 1.0, 1);
  HexRefineParams p;
  p.near = { { 2, 2, 2, 1.2 } };
  const HexRefineResult a = refine_hexes(g, p), b = refine_hexes(g, p);
  EXPECT_EQ(a.mesh.cells, b.mesh.cells);
  EXPECT_EQ(a.mesh.points, b.mesh.points);
  // Nothing asked for: unchanged.
  EXPECT_EQ(refine_hexes(g, {}).mesh.cells, g.cells);
  // Marks outside the mesh: the message gives the bounds.
  HexRefineParams out;
  out.near = { { 50, 50, 50, 1 } };
  expect_invalid_input([&] { refine_hexes(g, out); }, "bounds", "a sphere outside the mesh");
  HexRefineParams mat;
  mat.materials = { 7 };
  EXPECT_THROW(refine_hexes(g, mat), InvalidInputError);
  HexRefineParams bad;
  bad.levels = 5;
  bad.near = p.near;
  EXPECT_THROW(refine_hexes(g, bad), InvalidInputError);
  bad = p;
  bad.marked = { 1, 0 };
  EXPECT_THROW(refine_hexes(g, bad), InvalidInputError);
  bad = {};
  bad.near = { { 0, 0, 0, -1 } };
  EXPECT_THROW(refine_hexes(g, bad), InvalidInputError);
  VolumeMesh tets;
  tets.verts_per_cell = 4;
  tets.points = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1 };
  tets.cells = { 0, 1, 2, 3 };
  tets.material = { 1 };
  EXPECT_THROW(refine_hexes(tets, p), InvalidInputError);
  VolumeMesh broken = g;
  broken.cells[3] = broken.point_count() + 2;
  EXPECT_THROW(refine_hexes(broken, p), InvalidInputError);
  // Degenerate: a hex using a node twice; all points coincident (refined, nothing crashes).
  VolumeMesh collapsed = g;
  collapsed.cells[1] = collapsed.cells[0];
  EXPECT_THROW(refine_hexes(collapsed, p), InvalidInputError);
  VolumeMesh point = g;
  for (double& x : point.points)
    x = 0;
  HexRefineParams all;
  all.materials = { 1 };
  EXPECT_NO_THROW(refine_hexes(point, all));
  // A refinement that would exceed the memory budget is refused before allocating.
  HexRefineParams big;
  big.marked.assign(size_t(g.cell_count()), 1);
  big.levels = 4; // 64 * 27^4 hexes
  set_memory_limit_bytes(int64_t(64) << 20);
  EXPECT_THROW(refine_hexes(g, big), MemoryLimitError);
  set_memory_limit_bytes(0);
}
