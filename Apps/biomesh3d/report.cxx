#include "report.h"

#include <vtkSMPTools.h>
#include <vtkVariant.h>

#include <cstdio>
#include <fstream>

#include <sys/resource.h>

#include "json_writer.h"
#include "options.h"

namespace cli
{
using biomesh::io::JsonWriter;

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

void Report::write_json(const std::string& path) const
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
} // namespace cli
