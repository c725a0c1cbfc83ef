#include "engine/sim/mujoco/ray_cast.h"

#include <algorithm>
#include <cmath>

#include "engine/core/check.h"

namespace lemca::mj {
namespace {

// point and direction in a geom's frame: l = R^T (p - pos), R row-major.
void ToLocal(const std::array<double, 3>& pos, const std::array<double, 9>& mat,
             const double pnt[3], const double vec[3], double lpnt[3], double lvec[3]) {
  const double d[3] = {pnt[0] - pos[0], pnt[1] - pos[1], pnt[2] - pos[2]};
  for (int i = 0; i < 3; ++i) {
    lpnt[i] = mat[i] * d[0] + mat[3 + i] * d[1] + mat[6 + i] * d[2];
    lvec[i] = mat[i] * vec[0] + mat[3 + i] * vec[1] + mat[6 + i] * vec[2];
  }
}

// MuJoCo's ray_plane: only the front (+z) face, within the plane's half-extents when > 0.
double RayPlane(const double lpnt[3], const double lvec[3], const std::array<double, 3>& size) {
  if (lvec[2] > -mjMINVAL) return -1.0;
  const double x = -lpnt[2] / lvec[2];
  if (x < 0.0) return -1.0;
  const double p0 = lpnt[0] + x * lvec[0];
  const double p1 = lpnt[1] + x * lvec[1];
  if ((size[0] <= 0.0 || std::abs(p0) <= size[0]) && (size[1] <= 0.0 || std::abs(p1) <= size[1]))
    return x;
  return -1.0;
}

// MuJoCo's ray_box: the nearest non-negative hit over the six faces.
double RayBox(const double lpnt[3], const double lvec[3], const std::array<double, 3>& size) {
  double best = -1.0;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(lvec[i]) <= mjMINVAL) continue;
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    for (const double side : {-1.0, 1.0}) {
      const double x = (side * size[i] - lpnt[i]) / lvec[i];
      if (x < 0.0 || (best >= 0.0 && x >= best)) continue;
      if (std::abs(lpnt[j] + x * lvec[j]) <= size[j] && std::abs(lpnt[k] + x * lvec[k]) <= size[k])
        best = x;
    }
  }
  return best;
}

}  // namespace

SceneCaster::SceneCaster(const mjModel* model, int exclude_body) : exclude_body_(exclude_body) {
  LEMCA_CHECK(exclude_body >= -1 && exclude_body < model->nbody, "body id out of range");
  for (int g = 0; g < model->ngeom; ++g) {
    if (model->geom_bodyid[g] == exclude_body) continue;
    // mj_ray skips invisible geoms (alpha 0 in the geom's or its material's rgba); so do we.
    const int mat = model->geom_matid[g];
    if ((mat < 0 ? model->geom_rgba[4 * g + 3] : model->mat_rgba[4 * mat + 3]) == 0.0f) continue;
    const int type = model->geom_type[g];
    if (type == mjGEOM_MESH || type == mjGEOM_HFIELD || type >= mjNGEOMTYPES) {
      analytic_ = false;
      continue;
    }
    // boxes and planes on the world body keep the model's pose: cast without mjData.
    if (model->geom_bodyid[g] != 0 || (type != mjGEOM_BOX && type != mjGEOM_PLANE)) {
      Posed p{g, type, {}, type == mjGEOM_PLANE ? 0.0 : model->geom_rbound[g]};
      for (int i = 0; i < 3; ++i) p.size[i] = model->geom_size[3 * g + i];
      posed_.push_back(p);
      continue;
    }
    Surface s;
    s.plane = type == mjGEOM_PLANE;
    for (int i = 0; i < 3; ++i) {
      s.pos[i] = model->geom_pos[3 * g + i];
      s.size[i] = model->geom_size[3 * g + i];
    }
    mju_quat2Mat(s.mat.data(), model->geom_quat + 4 * g);
    const bool aligned = s.mat == std::array<double, 9>{1, 0, 0, 0, 1, 0, 0, 0, 1};
    if (aligned && !s.plane) {
      Aabb box;
      for (int i = 0; i < 3; ++i) {
        box.lo[i] = s.pos[i] - s.size[i];
        box.hi[i] = s.pos[i] + s.size[i];
      }
      aabbs_.push_back(box);
      continue;
    }
    surfaces_.push_back(s);
  }
  if (!analytic_) {
    surfaces_.clear();
    aabbs_.clear();
    posed_.clear();
  }
}

double SceneCaster::CastMujoco(const mjModel* model, const mjData* data, const double pnt[3],
                               const double vec[3]) const {
  int geom = -1;
  return mj_ray(model, data, pnt, vec, nullptr, 1, exclude_body_, &geom);
}

void SceneCaster::CastFan(const mjData* data, const double pnt[3], const double* vecs, int n,
                          double* out) const {
  // the slabs relative to the common origin, once for the fan: (boxes, 3) lo and hi.
  constexpr int kMaxBoxes = 32;
  const int boxes = std::min<int>(aabbs_.size(), kMaxBoxes);
  double lo[kMaxBoxes][3], hi[kMaxBoxes][3];
  for (int b = 0; b < boxes; ++b) {
    for (int i = 0; i < 3; ++i) {
      lo[b][i] = aabbs_[b].lo[i] - pnt[i];
      hi[b][i] = aabbs_[b].hi[i] - pnt[i];
    }
  }
  // the posed geoms' centres relative to the origin: (posed, 3), squared distance, and the
  // bounding radius (1 um wider, so rounding never culls a hit; -1 when never culled).
  constexpr int kMaxPosed = 64;
  const int posed = std::min<int>(posed_.size(), kMaxPosed);
  double centre[kMaxPosed][3], dist2[kMaxPosed], reach[kMaxPosed];
  for (int q = 0; q < posed; ++q) {
    const double* x = data->geom_xpos + 3 * posed_[q].geom;
    for (int i = 0; i < 3; ++i) centre[q][i] = x[i] - pnt[i];
    dist2[q] = mju_dot3(centre[q], centre[q]);
    reach[q] = posed_[q].rbound > 0.0 ? posed_[q].rbound + 1e-6 : -1.0;
  }
  for (int k = 0; k < n; ++k) {
    const double* vec = vecs + 3 * k;
    double best = -1.0;
    // slab test: the entry distance from outside a box, the exit distance from inside it (what
    // the face tests give); an axis the ray runs parallel to either misses or does not bound t.
    double inv[3];
    for (int i = 0; i < 3; ++i) inv[i] = std::abs(vec[i]) > mjMINVAL ? 1.0 / vec[i] : 0.0;
    for (int b = 0; b < boxes; ++b) {
      double enter = -mjMAXVAL, leave = mjMAXVAL;
      bool miss = false;
      for (int i = 0; i < 3; ++i) {
        if (inv[i] == 0.0) {
          miss |= lo[b][i] > 0.0 || hi[b][i] < 0.0;
          continue;
        }
        const double t0 = lo[b][i] * inv[i], t1 = hi[b][i] * inv[i];
        enter = std::max(enter, std::min(t0, t1));
        leave = std::min(leave, std::max(t0, t1));
      }
      if (miss || enter > leave || leave < 0.0) continue;
      const double x = enter >= 0.0 ? enter : leave;
      if (best < 0.0 || x < best) best = x;
    }
    for (size_t b = boxes; b < aabbs_.size(); ++b) {
      const double x = CastBox(aabbs_[b], pnt, vec);
      if (x >= 0.0 && (best < 0.0 || x < best)) best = x;
    }
    best = CastSurfaces(pnt, vec, best);
    // posed geoms: skip one whose bounding sphere the ray misses (origin outside it and the
    // sphere behind the origin or off the line), else MuJoCo's own primitive test.
    for (size_t q = 0; q < posed_.size(); ++q) {
      const Posed& p = posed_[q];
      if (q < static_cast<size_t>(posed) && reach[q] > 0.0) {
        const double r2 = reach[q] * reach[q];
        if (dist2[q] > r2) {
          const double t = mju_dot3(centre[q], vec);
          if (t < 0.0 || dist2[q] - t * t > r2) continue;
          if (best >= 0.0 && t - reach[q] > best) continue;  // wholly beyond the nearest hit
        }
      }
      const double x = mju_rayGeom(data->geom_xpos + 3 * p.geom, data->geom_xmat + 9 * p.geom,
                                   p.size.data(), pnt, vec, p.type);
      if (x >= 0.0 && (best < 0.0 || x < best)) best = x;
    }
    out[k] = best;
  }
}

double SceneCaster::CastBox(const Aabb& box, const double pnt[3], const double vec[3]) {
  double enter = -mjMAXVAL, leave = mjMAXVAL;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(vec[i]) <= mjMINVAL) {
      if (pnt[i] < box.lo[i] || pnt[i] > box.hi[i]) return -1.0;
      continue;
    }
    const double t0 = (box.lo[i] - pnt[i]) / vec[i], t1 = (box.hi[i] - pnt[i]) / vec[i];
    enter = std::max(enter, std::min(t0, t1));
    leave = std::min(leave, std::max(t0, t1));
  }
  if (enter > leave || leave < 0.0) return -1.0;
  return enter >= 0.0 ? enter : leave;
}

double SceneCaster::CastSurfaces(const double pnt[3], const double vec[3], double best) const {
  for (const Surface& s : surfaces_) {
    double lpnt[3], lvec[3];
    ToLocal(s.pos, s.mat, pnt, vec, lpnt, lvec);
    const double x = s.plane ? RayPlane(lpnt, lvec, s.size) : RayBox(lpnt, lvec, s.size);
    if (x >= 0.0 && (best < 0.0 || x < best)) best = x;
  }
  return best;
}

}  // namespace lemca::mj
