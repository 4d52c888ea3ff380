#include "pushgrasp/reachability/reach_map.hpp"

#include <cmath>
#include <cstdio>

namespace pushgrasp::reachability {

ReachMap ReachMap::empty(int nx, int ny, int nz, double cell_size_m, const Eigen::Vector3d& origin_W) {
  ReachMap m;
  m.nx = nx;
  m.ny = ny;
  m.nz = nz;
  m.cell_size_m = cell_size_m;
  m.origin_W = origin_W;
  const std::size_t n = static_cast<std::size_t>(m.cells()) * m.orientations;
  m.push.assign(n, 0);
  m.grasp.assign(n, 0);
  m.done.assign(static_cast<std::size_t>(m.cells()), 0);
  return m;
}

ReachMap ReachMap::ubiquitous(int nx, int ny, int nz, double cell_size_m, const Eigen::Vector3d& origin_W) {
  ReachMap m = empty(nx, ny, nz, cell_size_m, origin_W);
  std::fill(m.push.begin(), m.push.end(), 1);
  std::fill(m.grasp.begin(), m.grasp.end(), 1);
  std::fill(m.done.begin(), m.done.end(), 1);
  m.provenance.robot = "ubiquitous";
  return m;
}

Eigen::Vector3d ReachMap::cellCenter(int cell) const {
  const int ix = cell % nx, iy = (cell / nx) % ny, iz = cell / (nx * ny);
  return origin_W + cell_size_m * Eigen::Vector3d(ix + 0.5, iy + 0.5, iz + 0.5);
}

bool ReachMap::pushable(const Eigen::Vector3d& p_W, int world_ori) const {
  const int c = cellOf(p_W);
  if (c < 0 || world_ori < 0 || world_ori >= orientations) return false;
  return push[entry(c, world_ori)] != 0;
}

bool ReachMap::graspable(const Eigen::Vector3d& p_W, int world_ori) const {
  const int c = cellOf(p_W);
  if (c < 0 || world_ori < 0 || world_ori >= orientations) return false;
  return grasp[entry(c, world_ori)] != 0;
}

int ReachMap::pushCount(int cell) const {
  int n = 0;
  for (int o = 0; o < orientations; ++o) n += push[entry(cell, o)] != 0;
  return n;
}

int ReachMap::graspCount(int cell) const {
  int n = 0;
  for (int o = 0; o < orientations; ++o) n += grasp[entry(cell, o)] != 0;
  return n;
}

std::string gridMismatch(const ReachMap& map, const core::TableConfig& table) {
  const bool same = map.nx == table.nx() && map.ny == table.ny() && map.nz == table.nz() &&
                    std::abs(map.cell_size_m - table.cell_size_m) < 1e-9 && map.origin_W.norm() < 1e-9;
  if (same) return "";
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "the map's grid (%d x %d x %d cells of %.4g m) is not the table's (%d x %d x %d cells of %.4g m)",
                map.nx, map.ny, map.nz, map.cell_size_m, table.nx(), table.ny(), table.nz(), table.cell_size_m);
  return buf;
}

std::string robotMismatch(const ReachMap& map, const std::string& robot_name, const std::string& fingerprint) {
  if (map.provenance.robot == "ubiquitous" || map.provenance.fingerprint == fingerprint) return "";
  const std::string recorded = map.provenance.fingerprint.empty() ? "none" : map.provenance.fingerprint;
  return "the map was built for robot '" + map.provenance.robot + "' (fingerprint " + recorded +
         "), not for the configured robot '" + robot_name + "' (fingerprint " + fingerprint +
         "; URDF, robot section and table): rebuild it with pushgrasp-reach build, or pass --allow-map-mismatch";
}

}  // namespace pushgrasp::reachability
