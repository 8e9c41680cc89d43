// biomesh3d's report: the stages as they finish (time, counts, memory, CPU), the materials and
// the quality, printed and written as JSON.
#pragma once

#include <vtkSmartPointer.h>
#include <vtkTable.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "biomesh_io.h"

namespace cli
{
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0);
double child_peak_memory_mb();
// CPU seconds (user + system) of this process and its finished children (TetGen) so far.
double cpu_seconds_so_far();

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
      std::printf(
        c.second == std::floor(c.second) ? "  %s %.0f" : "  %s %.9g", c.first.c_str(), c.second);
    std::printf("  (peak %.0f MiB, CPU %.2f s)\n", s.peak_mb, stage_cpu(stages.size() - 1));
    std::fflush(stdout);
  }

  void write_json(const std::string& path) const;
};

void print_quality(vtkTable* t);

// The quality table, preceded by the one before `what` (improvement, refinement) when there is one.
void print_before_after(const Report& rep, const char* what);
} // namespace cli
