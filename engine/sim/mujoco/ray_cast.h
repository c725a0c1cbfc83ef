// Rays against a MuJoCo scene as MuJoCo's own rangefinder sensor sees it: every visible geom
// of every group, static ones included, except the geoms of one body (the sensor's own). Two
// casts that agree to rounding:
//   CastMujoco  mj_ray(m, d, pnt, vec, all groups, flg_static = 1, excluded body);
//   CastFan     the static boxes and planes read once from the model and cast analytically
//               (world-aligned boxes by a slab test, others by MuJoCo's face tests in the geom
//               frame), every other geom (the moving bodies, static capsules and the like) by
//               mju_rayGeom at the mjData's pose after a bounding-sphere test, the nearer wins.
// CastFan exists when every seen geom is a primitive (no mesh, height field or sdf);
// otherwise analytic() is false and callers use mj_ray. Both return the distance along the
// unit direction to the first hit, or -1 when nothing lies ahead.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <vector>

namespace lemca::mj {

class SceneCaster {
 public:
  // `exclude_body` is the body whose geoms the rays never see (-1: none).
  SceneCaster(const mjModel* model, int exclude_body);

  bool analytic() const { return analytic_; }
  int num_static() const { return static_cast<int>(aabbs_.size() + surfaces_.size()); }
  int num_posed() const { return static_cast<int>(posed_.size()); }

  double CastMujoco(const mjModel* model, const mjData* data, const double pnt[3],
                    const double vec[3]) const;
  // n rays from one origin: vecs (n, 3) unit directions, out (n) distances or -1. The static
  // slabs and the posed geoms' centres are shifted to the origin once for the fan (a scan's
  // rays share their origin). Requires analytic().
  void CastFan(const mjData* data, const double pnt[3], const double* vecs, int n,
               double* out) const;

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

  // a geom cast at its current pose (mjData's geom_xpos / geom_xmat).
  struct Posed {
    int geom;
    int type;
    std::array<double, 3> size;
    double rbound;  // bounding-sphere radius (m); 0 = unbounded, never culled
  };

  static double CastBox(const Aabb& box, const double pnt[3], const double vec[3]);
  // the nearest hit of the tilted boxes and planes, or `best` when none is nearer.
  double CastSurfaces(const double pnt[3], const double vec[3], double best) const;

  int exclude_body_;
  bool analytic_ = true;
  std::vector<Aabb> aabbs_;
  std::vector<Surface> surfaces_;
  std::vector<Posed> posed_;
};

}  // namespace lemca::mj
