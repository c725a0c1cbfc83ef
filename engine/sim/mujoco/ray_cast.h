// Rays against a scene's enclosure: the geoms of one geom group (the rangefinder walls, which
// the dynamics ignore). Two casts that agree to rounding:
//   CastMujoco    mj_ray restricted to the group (static geoms included, no body excluded);
//   CastAnalytic  the same hits as MuJoCo's ray_box / ray_plane against the group's boxes and
//                 planes read once from the model (world-aligned boxes by a slab test, others
//                 by MuJoCo's face tests in the geom frame); needs no mjData.
// The analytic cast exists when every geom of the group is a box or plane on the world body
// (static, so its pose is the model's); otherwise analytic() is false and callers use mj_ray.
// Both return the distance along the unit direction to the first hit, or -1 when nothing of
// the group lies ahead.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <vector>

namespace lemca::mj {

class EnclosureCaster {
 public:
  // Throws lemca::Error when the group has no geom.
  EnclosureCaster(const mjModel* model, int group);

  int group() const { return group_; }
  bool analytic() const { return analytic_; }
  int num_geoms() const { return num_geoms_; }

  double CastMujoco(const mjModel* model, const mjData* data, const double pnt[3],
                    const double vec[3]) const;
  double CastAnalytic(const double pnt[3], const double vec[3]) const;  // requires analytic()
  // n rays from one origin: vecs (n, 3) unit directions, out (n) distances or -1. The slabs are
  // shifted to the origin once for the fan (a scan's rays share their origin).
  void CastAnalyticFan(const double pnt[3], const double* vecs, int n, double* out) const;

 private:
  struct Surface {
    bool plane;                  // else a box
    std::array<double, 3> pos;   // world position of the geom's frame
    std::array<double, 9> mat;   // world orientation, row-major (MuJoCo's xmat)
    std::array<double, 3> size;  // box half-sizes; plane half-extents x, y (0 = infinite)
  };

  // a box whose frame is the world's, as its min and max corners: slab test.
  struct Aabb {
    std::array<double, 3> lo, hi;
  };

  static double CastBox(const Aabb& box, const double pnt[3], const double vec[3]);
  // the nearest hit of the tilted boxes and planes, or `best` when none is nearer.
  double CastSurfaces(const double pnt[3], const double vec[3], double best) const;

  int group_;
  bool analytic_ = true;
  std::vector<Aabb> aabbs_;
  int num_geoms_ = 0;
  std::array<mjtByte, mjNGROUP> filter_{};
  std::vector<Surface> surfaces_;
};

}  // namespace lemca::mj
