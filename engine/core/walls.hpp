// Rough walls made of wall particles (docs/walls.md): the scene's spheres whose centres lie
// outside the gap of its wall-bounded flow become the walls, frozen in their packing and
// moving at the wall velocity of the flow. The box stays periodic in y: the wall layer
// around y = 0 separates the gap from its periodic image (bottom wall y < y_bottom, top wall
// y > y_top).
#pragma once

#include "core/types.hpp"

namespace densus {

class Scene;
class WallBoundedFlow;

struct WallCounts {
  Index bottom = 0, top = 0;
};

// The scene's flow as a wall-bounded flow; throws naming the flow if it is not one.
const WallBoundedFlow& wall_bounded_flow(const Scene& scene);

// Makes every free sphere with y < y_bottom a particle of the bottom wall and every one with
// y > y_top one of the top wall, at the flow's wall velocities. Rigid-body members outside
// the gap are an error (rods are suspension only). Both walls must get particles.
WallCounts freeze_walls(Scene& scene);

}  // namespace densus
