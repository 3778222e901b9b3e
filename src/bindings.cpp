// The pybind11 module coexplore._core: the C++ core for Python. Each topic registers itself.
#include "bindings_common.h"

PYBIND11_MODULE(_core, m)
{
  m.doc() = "coexplore C++ core: frontier extraction, wavefront distances and simulator hot loops";
  coexplore::bindFrontiers(m);
  coexplore::bindSimulation(m);
  coexplore::bindBounds(m);
}
