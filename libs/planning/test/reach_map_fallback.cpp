// TEMPORARY: a ReachMap implementation for the planning tests and app while libs/reachability
// has no library target yet. Compiled only when the target pushgrasp::reachability is missing
// (see libs/planning/CMakeLists.txt); delete once libs/reachability is built.
#include "pushgrasp/reachability/reach_map.hpp"

#include <cmath>

namespace pushgrasp::reachability {

ReachMap ReachMap::empty(int nx, int ny, int nz, double cell_size_m, const Eigen::Vector3d& origin_W) {
  ReachMap m;
  m.nx = nx, m.ny = ny, m.nz = nz, m.cell_size_m = cell_size_m, m.origin_W = origin_W;
  m.push.assign(static_cast<std::size_t>(m.cells()) * m.orientations, 0);
  m.grasp.assign(m.push.size(), 0);
  m.done.assign(m.cells(), 1);
  return m;
}

ReachMap ReachMap::ubiquitous(int nx, int ny, int nz, double cell_size_m,
                              const Eigen::Vector3d& origin_W) {
  ReachMap m = empty(nx, ny, nz, cell_size_m, origin_W);
  std::fill(m.push.begin(), m.push.end(), 1);
  std::fill(m.grasp.begin(), m.grasp.end(), 1);
  m.provenance.robot = "ubiquitous";
  return m;
}

int ReachMap::cellOf(const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3d q = (p_W - origin_W) / cell_size_m;
  const int ix = static_cast<int>(std::floor(q.x())), iy = static_cast<int>(std::floor(q.y())),
            iz = static_cast<int>(std::floor(q.z()));
  if (ix < 0 || iy < 0 || iz < 0 || ix >= nx || iy >= ny || iz >= nz) return -1;
  return cellIndex(ix, iy, iz);
}

Eigen::Vector3d ReachMap::cellCenter(int cell) const {
  const int ix = cell % nx, iy = (cell / nx) % ny, iz = cell / (nx * ny);
  return origin_W + cell_size_m * Eigen::Vector3d(ix + 0.5, iy + 0.5, iz + 0.5);
}

bool ReachMap::pushable(const Eigen::Vector3d& p_W, int world_ori) const {
  const int c = cellOf(p_W);
  return c >= 0 && world_ori >= 0 && world_ori < orientations && push[entry(c, world_ori)];
}

bool ReachMap::graspable(const Eigen::Vector3d& p_W, int world_ori) const {
  const int c = cellOf(p_W);
  return c >= 0 && world_ori >= 0 && world_ori < orientations && grasp[entry(c, world_ori)];
}

int ReachMap::pushCount(int cell) const {
  int n = 0;
  for (int o = 0; o < orientations; ++o) n += push[entry(cell, o)];
  return n;
}

int ReachMap::graspCount(int cell) const {
  int n = 0;
  for (int o = 0; o < orientations; ++o) n += grasp[entry(cell, o)];
  return n;
}

}  // namespace pushgrasp::reachability
