#include "tetgen_process.h"

#define TETLIBRARY
#include <tetgen.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <new>
#include <sstream>
#include <thread>

#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

namespace biomesh
{
namespace
{
// Builds TetGen's input structure. tetgenio's destructor frees everything with delete[].
void fill_tetgenio(const TetGenInput& in, tetgenio& io, tetgenio& add)
{
  io.firstnumber = 0;
  io.numberofpoints = int(in.points.size() / 3);
  io.pointlist = new REAL[in.points.size()];
  std::copy(in.points.begin(), in.points.end(), io.pointlist);
  const int nf = int(in.triangles.size() / 3);
  io.numberoffacets = nf;
  io.facetlist = new tetgenio::facet[size_t(nf)];
  io.facetmarkerlist = new int[size_t(nf)];
  for (int f = 0; f < nf; ++f)
  {
    tetgenio::facet& fc = io.facetlist[f];
    fc.numberofpolygons = 1;
    fc.polygonlist = new tetgenio::polygon[1];
    fc.numberofholes = 0;
    fc.holelist = nullptr;
    tetgenio::polygon& p = fc.polygonlist[0];
    p.numberofvertices = 3;
    p.vertexlist = new int[3];
    for (int i = 0; i < 3; ++i)
    {
      p.vertexlist[i] = in.triangles[size_t(3 * f + i)];
    }
    io.facetmarkerlist[f] = in.facet_markers.empty() ? 0 : in.facet_markers[size_t(f)];
  }
  if (!in.tets.empty())
  {
    const int nt = int(in.tets.size() / 4);
    io.numberoftetrahedra = nt;
    io.numberofcorners = 4;
    io.tetrahedronlist = new int[in.tets.size()];
    std::copy(in.tets.begin(), in.tets.end(), io.tetrahedronlist);
    if (in.tet_attributes.size() == size_t(nt))
    {
      io.numberoftetrahedronattributes = 1;
      io.tetrahedronattributelist = new REAL[size_t(nt)];
      std::copy(in.tet_attributes.begin(), in.tet_attributes.end(), io.tetrahedronattributelist);
    }
    if (in.tet_volumes.size() == size_t(nt))
    {
      io.tetrahedronvolumelist = new REAL[size_t(nt)];
      std::copy(in.tet_volumes.begin(), in.tet_volumes.end(), io.tetrahedronvolumelist);
    }
    io.numberoftrifaces = int(in.trifaces.size() / 3);
    if (io.numberoftrifaces > 0)
    {
      io.trifacelist = new int[in.trifaces.size()];
      std::copy(in.trifaces.begin(), in.trifaces.end(), io.trifacelist);
      io.trifacemarkerlist = new int[size_t(io.numberoftrifaces)];
      for (int f = 0; f < io.numberoftrifaces; ++f)
        io.trifacemarkerlist[f] = in.triface_markers.size() == size_t(io.numberoftrifaces)
                                    ? in.triface_markers[size_t(f)]
                                    : 0;
    }
  }
  if (!in.regions.empty())
  {
    io.numberofregions = int(in.regions.size() / 5);
    io.regionlist = new REAL[in.regions.size()];
    std::copy(in.regions.begin(), in.regions.end(), io.regionlist);
  }
  if (!in.holes.empty())
  {
    io.numberofholes = int(in.holes.size() / 3);
    io.holelist = new REAL[in.holes.size()];
    std::copy(in.holes.begin(), in.holes.end(), io.holelist);
  }
  if (!in.extra_points.empty())
  {
    add.firstnumber = 0;
    add.numberofpoints = int(in.extra_points.size() / 3);
    add.pointlist = new REAL[in.extra_points.size()];
    std::copy(in.extra_points.begin(), in.extra_points.end(), add.pointlist);
  }
}

template <typename T>
void copy_array(const T* src, size_t n, std::vector<T>& dst)
{
  if (src && n)
  {
    dst.assign(src, src + n);
  }
  else
  {
    dst.clear();
  }
}

void copy_output(const tetgenio& o, TetGenOutput& out)
{
  copy_array(o.pointlist, size_t(o.numberofpoints) * 3, out.points);
  copy_array(o.tetrahedronlist, size_t(o.numberoftetrahedra) * 4, out.tets);
  copy_array(o.tetrahedronattributelist,
    o.numberoftetrahedronattributes > 0 ? size_t(o.numberoftetrahedra) : 0, out.tet_attributes);
  if (o.numberoftetrahedronattributes > 1)
  {
    out.tet_attributes.resize(size_t(o.numberoftetrahedra));
    for (int t = 0; t < o.numberoftetrahedra; ++t)
    {
      out.tet_attributes[size_t(t)] =
        o.tetrahedronattributelist[size_t(t) * size_t(o.numberoftetrahedronattributes)];
    }
  }
  copy_array(o.trifacelist, size_t(o.numberoftrifaces) * 3, out.trifaces);
  copy_array(o.trifacemarkerlist, size_t(o.numberoftrifaces), out.triface_markers);
  copy_array(o.adjtetlist, size_t(o.numberoftrifaces) * 2, out.adjacent_tets);
}

// ---- a byte stream through an anonymous memory file ----------------------------------------
bool write_all(int fd, const void* data, size_t n)
{
  const char* p = static_cast<const char*>(data);
  while (n > 0)
  {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0)
    {
      if (errno == EINTR)
        continue;
      return false;
    }
    p += w;
    n -= size_t(w);
  }
  return true;
}

template <typename T>
bool write_vector(int fd, const std::vector<T>& v)
{
  const int64_t n = int64_t(v.size());
  return write_all(fd, &n, sizeof n) && write_all(fd, v.data(), v.size() * sizeof(T));
}

bool read_all(int fd, void* data, size_t n)
{
  char* p = static_cast<char*>(data);
  while (n > 0)
  {
    const ssize_t r = ::read(fd, p, n);
    if (r < 0 && errno == EINTR)
      continue;
    if (r <= 0)
      return false;
    p += r;
    n -= size_t(r);
  }
  return true;
}

template <typename T>
bool read_vector(int fd, std::vector<T>& v)
{
  int64_t n = 0;
  if (!read_all(fd, &n, sizeof n) || n < 0 || n > (int64_t(1) << 36))
    return false;
  v.resize(size_t(n));
  return read_all(fd, v.data(), size_t(n) * sizeof(T));
}

std::string read_log(int fd)
{
  std::string s;
  if (::lseek(fd, 0, SEEK_SET) < 0)
    return s;
  char buf[4096];
  ssize_t r;
  while ((r = ::read(fd, buf, sizeof buf)) > 0)
  {
    s.append(buf, size_t(r));
    if (s.size() > (1 << 20))
      break;
  }
  return s;
}

// The child's whole life: never returns.
[[noreturn]] void child_main(const std::string& switches, const TetGenInput& in, int resultFd,
  int logFd, const TetGenLimits& limits)
{
  ::dup2(logFd, STDOUT_FILENO);
  ::dup2(logFd, STDERR_FILENO);
  if (limits.memory_bytes > 0)
  {
    struct rlimit rl;
    rl.rlim_cur = rl.rlim_max = rlim_t(limits.memory_bytes);
    ::setrlimit(RLIMIT_AS, &rl);
  }
  int64_t code = 0;
  TetGenOutput out;
  try
  {
    tetgenio io, add, o;
    fill_tetgenio(in, io, add);
    std::string sw = switches;
    tetgenbehavior b;
    if (!b.parse_commandline(&sw[0]))
    {
      code = 10;
    }
    else
    {
      ::tetrahedralize(&b, &io, &o, in.extra_points.empty() ? nullptr : &add);
      copy_output(o, out);
    }
  }
  catch (int e)
  {
    code = e;
  }
  catch (std::bad_alloc&)
  {
    code = 1;
  }
  catch (...)
  {
    code = 2;
  }
  std::fflush(stdout);
  bool ok = write_all(resultFd, &code, sizeof code);
  if (ok && code == 0)
  {
    ok = write_vector(resultFd, out.points) && write_vector(resultFd, out.tets) &&
         write_vector(resultFd, out.tet_attributes) && write_vector(resultFd, out.trifaces) &&
         write_vector(resultFd, out.triface_markers) && write_vector(resultFd, out.adjacent_tets);
  }
  ::_exit(ok ? 0 : 99);
}
} // namespace

std::string TetGenStatus::describe() const
{
  std::ostringstream s;
  if (ok)
  {
    return "TetGen succeeded";
  }
  if (cancelled)
  {
    return "TetGen was cancelled";
  }
  if (timed_out)
  {
    s << "TetGen exceeded the time limit (" << seconds << " s) and was stopped";
    return s.str();
  }
  if (signal)
  {
    s << "TetGen crashed ("
      << (signal == SIGABRT    ? "failed internal assertion, SIGABRT"
           : signal == SIGSEGV ? "segmentation fault"
           : signal == SIGKILL ? "killed, possibly out of memory"
                               : strsignal(signal))
      << ")";
    return s.str();
  }
  switch (tetgen_code)
  {
    case 1:
      return "TetGen ran out of memory";
    case 2:
      return "TetGen hit an internal error";
    case 3:
      return "TetGen found a self-intersection of the input surface";
    case 4:
      return "TetGen found a very small input feature (points or faces nearly touching)";
    case 5:
      return "TetGen found two very close input facets";
    case 10:
      return "TetGen rejected the input (invalid input or switches)";
    default:
      s << "TetGen failed with code " << tetgen_code;
      return s.str();
  }
}

TetGenStatus run_tetgen(const std::string& switches, const TetGenInput& in, TetGenOutput& out,
  const TetGenLimits& limits, const ProgressFn& progress)
{
  TetGenStatus st;
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&]
  { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };

  if (!limits.isolate)
  {
    try
    {
      tetgenio io, add, o;
      fill_tetgenio(in, io, add);
      std::string sw = switches;
      tetgenbehavior b;
      if (!b.parse_commandline(&sw[0]))
      {
        st.tetgen_code = 10;
      }
      else
      {
        ::tetrahedralize(&b, &io, &o, in.extra_points.empty() ? nullptr : &add);
        copy_output(o, out);
        st.ok = true;
      }
    }
    catch (int e)
    {
      st.tetgen_code = e;
    }
    catch (std::bad_alloc&)
    {
      st.tetgen_code = 1;
    }
    st.seconds = elapsed();
    return st;
  }

  const int resultFd = ::memfd_create("biomesh-tetgen-result", 0);
  const int logFd = ::memfd_create("biomesh-tetgen-log", 0);
  if (resultFd < 0 || logFd < 0)
  {
    if (resultFd >= 0)
      ::close(resultFd);
    if (logFd >= 0)
      ::close(logFd);
    st.tetgen_code = 2;
    st.log = "could not create memory files for the TetGen child process";
    return st;
  }
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = ::fork();
  if (pid < 0)
  {
    ::close(resultFd);
    ::close(logFd);
    st.tetgen_code = 2;
    st.log = std::string("fork failed: ") + std::strerror(errno);
    return st;
  }
  if (pid == 0)
  {
    child_main(switches, in, resultFd, logFd, limits);
  }

  int wstatus = 0;
  bool cancelled = false;
  for (;;)
  {
    const pid_t r = ::waitpid(pid, &wstatus, WNOHANG);
    if (r == pid)
    {
      break;
    }
    if (r < 0 && errno != EINTR)
    {
      break;
    }
    const double t = elapsed();
    if (limits.seconds > 0 && t > limits.seconds)
    {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &wstatus, 0);
      st.timed_out = true;
      break;
    }
    // TetGen reports no progress; show a fraction that approaches 1 as time goes by.
    if (progress && !progress(t / (t + 10.0)))
    {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &wstatus, 0);
      cancelled = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(t < 1 ? 2 : 20));
  }
  st.seconds = elapsed();
  st.log = read_log(logFd);
  ::close(logFd);
  if (cancelled)
  {
    ::close(resultFd);
    st.cancelled = true;
    throw CancelledError();
  }
  if (!st.timed_out)
  {
    if (WIFSIGNALED(wstatus))
    {
      st.signal = WTERMSIG(wstatus);
    }
    else if (WIFEXITED(wstatus))
    {
      int64_t code = -1;
      ::lseek(resultFd, 0, SEEK_SET);
      if (!read_all(resultFd, &code, sizeof code))
      {
        st.tetgen_code = 2;
        st.log += "\n(the TetGen child process exited without a result)";
      }
      else if (code != 0)
      {
        st.tetgen_code = int(code);
      }
      else if (read_vector(resultFd, out.points) && read_vector(resultFd, out.tets) &&
               read_vector(resultFd, out.tet_attributes) && read_vector(resultFd, out.trifaces) &&
               read_vector(resultFd, out.triface_markers) &&
               read_vector(resultFd, out.adjacent_tets))
      {
        st.ok = true;
      }
      else
      {
        st.tetgen_code = 2;
        st.log += "\n(the TetGen child process wrote an incomplete result)";
      }
    }
  }
  ::close(resultFd);
  return st;
}
} // namespace biomesh
