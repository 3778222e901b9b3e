// The simulator's bindings (coexplore._core): lidar ray casting, scan integration, footprint
// collision, robot bodies, costmaps and A* planning, one file per bound class family
// (bindings_mapping.cpp, bindings_lidar.cpp, bindings_navigation.cpp, bindings_bodies.cpp).
#include "bindings_sim.h"

namespace coexplore
{

void bindSimulation(py::module_& m)
{
  // In this order: a signature names a class by its Python name only once that class is
  // registered (RayCaster.scan's bodies argument predates DiscBodies).
  bindMapModels(m);
  bindRayCaster(m);
  bindInflationLayer(m);
  bindScanIntegrator(m);
  bindBodies(m);
  bindPathPlanner(m);
}

}  // namespace coexplore
