// Simulator hot loops for Python (ray casting, scan integration). Filled by the simulator work.
#include "bindings_common.h"

namespace coexplore
{
void bindSimulation(py::module_& /*m*/) {}
}  // namespace coexplore
