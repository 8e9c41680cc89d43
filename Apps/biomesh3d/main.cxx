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
//
// options.cxx names every option once (commands, value, range, help); the commands are in
// cmd_tet.cxx (tet, surface), cmd_hex.cxx (hex) and cmd_mesh.cxx (quality, improve, refine,
// export, phantom); io.cxx and report.cxx hold the stages and the report they share.
#include <vtkLogger.h>
#include <vtkSMPTools.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

#include <unistd.h>

#include "commands.h"
#include "io.h"
#include "memory_budget.h"
#include "options.h"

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
  const std::string cmd = argc > 1 ? argv[1] : "";
  try
  {
    if (cmd.empty() || cmd == "-h" || cmd == "--help" || cmd == "help")
    {
      std::printf("%s", cli::usage_text().c_str());
      return cmd.empty() ? 2 : 0;
    }
    const cli::Args a = cli::parse(argc, argv);
    if (a.has("--help") || a.has("-h"))
    {
      std::printf("%s", cli::usage_text().c_str());
      return 0;
    }
    vtkLogger::SetStderrVerbosity(
      a.has("--verbose") ? vtkLogger::VERBOSITY_INFO : vtkLogger::VERBOSITY_WARNING);
    if (cli::checked_number(a, "--threads"))
      vtkSMPTools::Initialize(cli::to_int(a.get("--threads"), "--threads"));
    if (auto mb = cli::checked_number(a, "--memory-limit"))
      biomesh::set_memory_limit_bytes(int64_t(*mb * 1048576.0));
    cli::check_output_options(a);
    if (cmd == "tet")
      return cli::cmd_tet(a);
    if (cmd == "surface")
      return cli::cmd_surface(a);
    if (cmd == "quality")
      return cli::cmd_quality(a);
    if (cmd == "phantom")
      return cli::cmd_phantom(a);
    if (cmd == "improve")
      return cli::cmd_improve(a);
    if (cmd == "export")
      return cli::cmd_export(a);
    if (cmd == "refine")
      return cli::cmd_refine(a);
    if (cmd == "hex")
      return cli::cmd_hex(a);
    cli::fail("unknown command '" + cmd + "'", 2);
  }
  catch (const cli::Failure& f)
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
