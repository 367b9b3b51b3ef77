#include "core/walls.hpp"

#include <string>

#include "core/errors.hpp"
#include "core/scene.hpp"

namespace densus {

const WallBoundedFlow& wall_bounded_flow(const Scene& scene) {
  const auto* f = dynamic_cast<const WallBoundedFlow*>(&scene.flow());
  if (!f)
    throw InputError("walls need a wall-bounded flow (couette or channel); the scene's flow is " +
                     scene.flow().name());
  return *f;
}

WallCounts freeze_walls(Scene& scene) {
  const WallBoundedFlow& flow = wall_bounded_flow(scene);
  const double ly = scene.box.edges().y();
  require(flow.y_bottom() > 0 && flow.y_top() < ly, "wall planes (y_bottom, y_top)",
          flow.y_bottom(),
          std::string("inside the box (0, ") + std::to_string(ly) +
              "), so that the wall layer around y = 0 has both walls");
  Particles& p = scene.particles;
  WallCounts n;
  for (Index i = 0; i < p.size(); ++i) {
    const double y = p.x[i].y();
    const int wall = y < flow.y_bottom() ? 1 : (y > flow.y_top() ? 2 : 0);
    if (wall == 0) continue;
    if (p.body[i] >= 0)
      throw InputError(
          "sphere " + std::to_string(p.id[i]) + " of rigid body " + std::to_string(p.body[i]) +
          " lies in the wall layer (y = " + std::to_string(y) + "): place rods in the gap only");
    p.make_wall(i, wall, Vec3(flow.wall_velocity(wall), 0, 0));
    ++(wall == 1 ? n.bottom : n.top);
  }
  if (n.bottom == 0 || n.top == 0)
    throw InputError("the wall layer has " + std::to_string(n.bottom) + " bottom and " +
                     std::to_string(n.top) +
                     " top wall particles: both walls need particles (a thicker layer)");
  return n;
}

}  // namespace densus
