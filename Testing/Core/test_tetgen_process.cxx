// TetGen containment: failures in the child never reach the test process.
#include <gtest/gtest.h>

#include <csignal>

#include "stair_step_surface.h"
#include "test_helpers.h"
#include "tetgen_process.h"

using namespace biomesh;
using namespace biomesh::test;

namespace
{
TetGenInput cube_with_crossing_triangle()
{
  TetGenInput in;
  const SurfaceMesh s = stair_step_surface(block2(), {});
  in.points = s.points;
  for (int64_t id : s.faces)
    in.triangles.push_back(int(id));
  // A triangle piercing the cube.
  const int b = int(in.points.size() / 3);
  in.points.insert(in.points.end(), { 0.0, 1.5, 1.5, 3.0, 1.5, 1.5, 1.5, 1.5, 2.9 });
  in.triangles.insert(in.triangles.end(), { b, b + 1, b + 2 });
  in.facet_markers.assign(in.triangles.size() / 3, 1);
  return in;
}
} // namespace

TEST(TetGenProcess, AnAbortInTetGenDoesNotKillTheHost)
{
  // With -p alone Debian's TetGen crashes on this input (segmentation fault or failed
  // assertion, seen both).
  TetGenOutput out;
  const TetGenStatus st = run_tetgen("pzQ", cube_with_crossing_triangle(), out);
  EXPECT_FALSE(st.ok);
  EXPECT_TRUE(st.signal != 0 || st.tetgen_code != 0) << st.describe();
  EXPECT_FALSE(st.describe().empty());
}

TEST(TetGenProcess, DetectModeListsTheIntersectingFaces)
{
  TetGenOutput out;
  const TetGenStatus st = run_tetgen("pdzQ", cube_with_crossing_triangle(), out);
  ASSERT_TRUE(st.ok) << st.describe();
  EXPECT_GT(out.trifaces.size(), 0u);
}

TEST(TetGenProcess, TimeLimitStopsALongRun)
{
  TetGenInput in;
  const SurfaceMesh s = stair_step_surface(block2(), {});
  in.points = s.points;
  for (int64_t id : s.faces)
    in.triangles.push_back(int(id));
  TetGenLimits lim;
  lim.seconds = 0.3;
  TetGenOutput out;
  // Tets of volume 1e-9 in a volume of 8: billions of them, far beyond 0.3 s.
  const TetGenStatus st = run_tetgen("pzQa1e-9", in, out, lim);
  EXPECT_FALSE(st.ok);
  EXPECT_TRUE(st.timed_out);
  EXPECT_NE(st.describe().find("time limit"), std::string::npos);
}

TEST(TetGenProcess, MemoryLimitIsAnError)
{
  TetGenInput in;
  const SurfaceMesh s = stair_step_surface(block2(), {});
  in.points = s.points;
  for (int64_t id : s.faces)
    in.triangles.push_back(int(id));
  TetGenLimits lim;
  lim.memory_bytes = int64_t(256) << 20;
  lim.seconds = 60;
  TetGenOutput out;
  const TetGenStatus st = run_tetgen("pzQa1e-9", in, out, lim);
  EXPECT_FALSE(st.ok);
  EXPECT_FALSE(st.timed_out) << "must fail on memory, well before a minute";
}

TEST(TetGenProcess, InProcessRunMatchesIsolatedRun)
{
  TetGenInput in;
  const SurfaceMesh s = stair_step_surface(three_at_corner(), {});
  in.points = s.points;
  for (int64_t id : s.faces)
    in.triangles.push_back(int(id));
  in.facet_markers.assign(in.triangles.size() / 3, 3);
  TetGenOutput a, b;
  TetGenLimits inproc;
  inproc.isolate = false;
  ASSERT_TRUE(run_tetgen("pzQq1.414", in, a).ok);
  ASSERT_TRUE(run_tetgen("pzQq1.414", in, b, inproc).ok);
  EXPECT_EQ(a.tets, b.tets);
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.trifaces, b.trifaces);
}
