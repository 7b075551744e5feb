#include "core/mesh/part_generators.h"

#include <cmath>
#include <map>
#include <tuple>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/common/angles.h"
#include "core/mesh/mesh_report.h"

namespace sp {
namespace {

// Splits [a, b] into n equal cells, appending the inner and end coordinates.
void AppendRange(std::vector<double>& out, double a, double b, int n) {
  if (out.empty()) out.push_back(a);
  for (int i = 1; i <= n; ++i) out.push_back(a + (b - a) * i / n);
}

std::vector<double> Grid(std::initializer_list<std::pair<double, int>> breaks, double start) {
  std::vector<double> out{start};
  double a = start;
  for (const auto& [b, n] : breaks) {
    AppendRange(out, a, b, n);
    a = b;
  }
  return out;
}

// Midpoint of cell i.
double Mid(const std::vector<double>& c, int i) { return 0.5 * (c[i] + c[i + 1]); }

}  // namespace

TriangleMesh VoxelSolid(const std::vector<double>& xs, const std::vector<double>& ys, const std::vector<double>& zs,
                        const std::function<bool(int, int, int)>& solid) {
  const int nx = static_cast<int>(xs.size()) - 1;
  const int ny = static_cast<int>(ys.size()) - 1;
  const int nz = static_cast<int>(zs.size()) - 1;
  auto occupied = [&](int i, int j, int k) {
    return i >= 0 && j >= 0 && k >= 0 && i < nx && j < ny && k < nz && solid(i, j, k);
  };
  TriangleMesh mesh;
  std::map<std::tuple<int, int, int>, int32_t> index;
  auto vertex = [&](int i, int j, int k) {
    auto [it, inserted] = index.emplace(std::make_tuple(i, j, k), 0);
    if (inserted) {
      it->second = static_cast<int32_t>(mesh.vertices.size());
      mesh.vertices.push_back({xs[i], ys[j], zs[k]});
    }
    return it->second;
  };
  // For each axis and sign, the square between a solid cell and an empty neighbour.
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      for (int k = 0; k < nz; ++k) {
        if (!occupied(i, j, k)) continue;
        for (int axis = 0; axis < 3; ++axis) {
          for (int sign = -1; sign <= 1; sign += 2) {
            int d[3] = {0, 0, 0};
            d[axis] = sign;
            if (occupied(i + d[0], j + d[1], k + d[2])) continue;
            // Corners of the square on the face at offset (sign > 0 ? 1 : 0) along `axis`,
            // listed counter-clockwise seen from outside.
            const int u = (axis + 1) % 3, v = (axis + 2) % 3;
            int base[3] = {i, j, k};
            base[axis] += sign > 0 ? 1 : 0;
            int corners[4][3];
            const int du[4] = {0, 1, 1, 0}, dv[4] = {0, 0, 1, 1};
            for (int c = 0; c < 4; ++c) {
              for (int a = 0; a < 3; ++a) corners[c][a] = base[a];
              corners[c][u] += du[c];
              corners[c][v] += dv[c];
            }
            int32_t q[4];
            for (int c = 0; c < 4; ++c) q[c] = vertex(corners[c][0], corners[c][1], corners[c][2]);
            if (sign > 0) {
              mesh.faces.push_back({q[0], q[1], q[2]});
              mesh.faces.push_back({q[0], q[2], q[3]});
            } else {
              mesh.faces.push_back({q[0], q[2], q[1]});
              mesh.faces.push_back({q[0], q[3], q[2]});
            }
          }
        }
      }
    }
  }
  return mesh;
}

TriangleMesh Icosphere(double radius, int subdivisions) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  TriangleMesh mesh;
  mesh.vertices = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                   {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  mesh.faces = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (Vec3& v : mesh.vertices) v = Normalized(v);
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int32_t, int32_t>, int32_t> midpoint;
    auto mid = [&](int32_t a, int32_t b) {
      const auto key = std::minmax(a, b);
      auto [it, inserted] = midpoint.emplace(key, 0);
      if (inserted) {
        it->second = static_cast<int32_t>(mesh.vertices.size());
        mesh.vertices.push_back(Normalized(mesh.vertices[a] + mesh.vertices[b]));
      }
      return it->second;
    };
    std::vector<Face> faces;
    faces.reserve(mesh.faces.size() * 4);
    for (const Face& f : mesh.faces) {
      const int32_t ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
      faces.push_back({f[0], ab, ca});
      faces.push_back({f[1], bc, ab});
      faces.push_back({f[2], ca, bc});
      faces.push_back({ab, bc, ca});
    }
    mesh.faces = std::move(faces);
  }
  for (Vec3& v : mesh.vertices) v = v * radius;
  return mesh;
}

TriangleMesh Torus(double major_radius, double minor_radius, int major_segments, int minor_segments) {
  TriangleMesh mesh;
  for (int i = 0; i < major_segments; ++i) {
    const double u = 2 * kPi * i / major_segments;
    for (int j = 0; j < minor_segments; ++j) {
      const double v = 2 * kPi * j / minor_segments;
      const double r = major_radius + minor_radius * std::cos(v);
      mesh.vertices.push_back({r * std::cos(u), r * std::sin(u), minor_radius * std::sin(v)});
    }
  }
  auto id = [&](int i, int j) {
    return static_cast<int32_t>((i % major_segments) * minor_segments + (j % minor_segments));
  };
  for (int i = 0; i < major_segments; ++i) {
    for (int j = 0; j < minor_segments; ++j) {
      mesh.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      mesh.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return mesh;
}

TriangleMesh Lathe(const std::vector<std::pair<double, double>>& profile, int segments) {
  TriangleMesh mesh;
  const int n = static_cast<int>(profile.size());
  std::vector<std::vector<int32_t>> ring(n);
  for (int p = 0; p < n; ++p) {
    const auto [r, z] = profile[p];
    if (r == 0.0) {
      ring[p].assign(segments, static_cast<int32_t>(mesh.vertices.size()));
      mesh.vertices.push_back({0, 0, z});
      continue;
    }
    for (int s = 0; s < segments; ++s) {
      const double a = 2 * kPi * s / segments;
      ring[p].push_back(static_cast<int32_t>(mesh.vertices.size()));
      mesh.vertices.push_back({r * std::cos(a), r * std::sin(a), z});
    }
  }
  for (int p = 0; p + 1 < n; ++p) {
    for (int s = 0; s < segments; ++s) {
      const int s1 = (s + 1) % segments;
      const int32_t a = ring[p][s], b = ring[p][s1], c = ring[p + 1][s1], d = ring[p + 1][s];
      if (a != b) mesh.faces.push_back({a, b, c});
      if (c != d) mesh.faces.push_back({a, c, d});
    }
  }
  return mesh;
}

std::vector<std::string> PartNames() {
  return {"box", "pocket_box", "slot", "bowl", "overhang", "pocket_hole", "double_pocket", "sphere", "torus"};
}

absl::StatusOr<TriangleMesh> MakePart(const std::string& name, const PartOptions& options) {
  const int res = options.resolution;
  // The icosphere has 20 * 4^(res + 1) faces, the others grow with res^2 (torus: 576 res^2, so
  // 48 gives 1.3M faces, like the sphere's 7).
  const int max_res = name == "sphere" ? 7 : (name == "torus" ? 48 : 32);
  if (res < 1 || res > max_res) {
    return absl::InvalidArgumentError(
        absl::StrCat("resolution ", res, " is outside 1..", max_res, " for '", name, "'"));
  }
  TriangleMesh mesh;
  if (name == "box") {
    mesh = VoxelSolid(Grid({{40, 2 * res}}, 0), Grid({{30, 2 * res}}, 0), Grid({{20, res}}, 0),
                      [](int, int, int) { return true; });
  } else if (name == "pocket_box") {
    const auto xs = Grid({{15, res}, {45, 2 * res}, {60, res}}, 0);
    const auto ys = Grid({{10, res}, {30, 2 * res}, {40, res}}, 0);
    const auto zs = Grid({{15, res}, {30, res}}, 0);
    mesh = VoxelSolid(xs, ys, zs, [&](int i, int j, int k) {
      const bool in_pocket =
          Mid(xs, i) > 15 && Mid(xs, i) < 45 && Mid(ys, j) > 10 && Mid(ys, j) < 30 && Mid(zs, k) > 15;
      return !in_pocket;
    });
  } else if (name == "slot") {
    const double w = options.slot_width;
    if (!(w > 0 && w < 40)) {
      return absl::InvalidArgumentError(absl::StrCat("slot_width ", w, " is outside (0, 40)"));
    }
    const double a = 30 - w / 2, b = 30 + w / 2;
    const auto xs = Grid({{a, 2 * res}, {b, res}, {60, 2 * res}}, 0);
    const auto ys = Grid({{40, 2 * res}}, 0);
    const auto zs = Grid({{15, res}, {30, res}}, 0);
    mesh = VoxelSolid(xs, ys, zs,
                      [&](int i, int, int k) { return !(Mid(xs, i) > a && Mid(xs, i) < b && Mid(zs, k) > 15); });
  } else if (name == "overhang") {
    const auto xs = Grid({{10, res}, {60, 4 * res}}, 0);
    const auto ys = Grid({{40, 2 * res}}, 0);
    const auto zs = Grid({{10, res}, {30, 2 * res}, {40, res}}, 0);
    mesh = VoxelSolid(xs, ys, zs, [&](int i, int, int k) {
      const double x = Mid(xs, i), z = Mid(zs, k);
      return z < 10 || z > 30 || x < 10;
    });
  } else if (name == "pocket_hole") {
    // Breaks at the pocket (x 10..30, y 10..30, z 18..30) and the hole (x 38..52, y 0..20, z 8..22).
    const auto xs = Grid({{10, res}, {30, 2 * res}, {38, res}, {52, 2 * res}, {60, res}}, 0);
    const auto ys = Grid({{10, res}, {20, res}, {30, res}, {40, res}}, 0);
    const auto zs = Grid({{8, res}, {18, res}, {22, res}, {30, res}}, 0);
    mesh = VoxelSolid(xs, ys, zs, [&](int i, int j, int k) {
      const double x = Mid(xs, i), y = Mid(ys, j), z = Mid(zs, k);
      const bool in_pocket = x > 10 && x < 30 && y > 10 && y < 30 && z > 18;
      const bool in_hole = x > 38 && x < 52 && y < 20 && z > 8 && z < 22;
      return !in_pocket && !in_hole;
    });
  } else if (name == "double_pocket") {
    const auto xs = Grid({{15, res}, {45, 2 * res}, {60, res}}, 0);
    const auto ys = Grid({{10, res}, {30, 2 * res}, {40, res}}, 0);
    const auto zs = Grid({{8, res}, {12, res}, {20, res}}, 0);
    mesh = VoxelSolid(xs, ys, zs, [&](int i, int j, int k) {
      const double x = Mid(xs, i), y = Mid(ys, j), z = Mid(zs, k);
      const bool under_pocket = x > 15 && x < 45 && y > 10 && y < 30;
      return !(under_pocket && (z < 8 || z > 12));
    });
  } else if (name == "bowl") {
    const double R = 30, H = 20, rho = 25, depth = 15;
    const double rim = std::sqrt(rho * rho - (rho - depth) * (rho - depth));
    const double cz = H - depth + rho;  // cavity sphere centre on the axis
    std::vector<std::pair<double, double>> profile{{0, 0}, {R, 0}, {R, H}};
    const double top = std::asin(rim / rho);
    const int arc = 8 * res;
    for (int i = 0; i <= arc; ++i) {
      const double t = top * (1.0 - static_cast<double>(i) / arc);
      profile.push_back({rho * std::sin(t), cz - rho * std::cos(t)});
    }
    profile.back().first = 0.0;
    mesh = Lathe(profile, 16 * res);
  } else if (name == "sphere") {
    mesh = Icosphere(20, res + 1);
  } else if (name == "torus") {
    mesh = Torus(20, 8, 24 * res, 12 * res);
  } else {
    return absl::InvalidArgumentError(
        absl::StrCat("unknown part '", name, "' (expected one of ", absl::StrJoin(PartNames(), ", "), ")"));
  }
  AnalyzeAndOrient(mesh);  // generators fix winding by construction-independent repair
  return mesh;
}

}  // namespace sp
