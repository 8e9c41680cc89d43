// The project's own text parser: phantom specs as the command line takes them
// ("phantom:NAME[:DIMS[:SPACING]]"), from arbitrary strings; accepted specs of small volumes
// are generated and must hold only the phantom's labels.
#include <cstdint>
#include <string>

#include "errors.h"
#include "fuzz_common.h"
#include "phantom.h"

using namespace biomesh;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  const std::string spec = "phantom:" + std::string(reinterpret_cast<const char*>(data), size);
  PhantomParams p;
  std::string error;
  if (!parse_phantom_spec(spec, p, error))
  {
    if (error.empty())
      fuzz::broken("a refused spec without a message");
    return 0;
  }
  for (int a = 0; a < 3; ++a)
    if (p.dims[size_t(a)] < 1 || !(p.spacing[size_t(a)] > 0))
      fuzz::broken("an accepted spec with bad dimensions or spacing");
  if (double(p.dims[0]) * double(p.dims[1]) * double(p.dims[2]) <= 32768)
  {
    try
    {
      const LabelVolume v = make_phantom(p);
      for (int32_t l : v.labels)
        if (l < 0 || l > phantom_max_label(p.type))
          fuzz::broken("a phantom label out of range");
    }
    catch (const InvalidInputError&)
    {
    }
  }
  return 0;
}
