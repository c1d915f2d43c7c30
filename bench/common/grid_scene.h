// A waved grid of triangles as a .mi trilist object, and the scene around it that the sandbox
// benchmarks render: the geometry of the scene benchmarks, of scripts/bench accuracy and of
// the stability tests. Needs nothing but the standard library.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace bench {

// An n x n grid of quads (2 n^2 triangles) on [-4, 4]^2 at z = 0, gently waved.
struct Grid {
  int n;
  std::vector<float> xyz;  // 3 per vertex
  std::vector<uint32_t> tri;
  explicit Grid(int cells) : n(cells) {
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        float x = -4 + 8.0f * i / n, y = -4 + 8.0f * j / n;
        xyz.insert(xyz.end(), {x, y, 0.1f * std::sin(3 * x) * std::cos(2 * y)});
      }
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        uint32_t a = j * (n + 1) + i;
        tri.insert(tri.end(), {a, a + 1, a + n + 2, a, a + n + 2, a + uint32_t(n) + 1});
      }
  }
  std::string asTrilist(const std::string& name = "grid") const {
    std::string s = "object \"" + name + "\"\n  trilist vertex " + std::to_string(xyz.size() / 3) + " p triangle " +
                    std::to_string(tri.size() / 3) + "\n";
    char buf[96];
    for (size_t v = 0; v < xyz.size(); v += 3) {
      std::snprintf(buf, sizeof buf, "%.7g %.7g %.7g\n", xyz[v], xyz[v + 1], xyz[v + 2]);
      s += buf;
    }
    for (size_t t = 0; t < tri.size(); t += 3) {
      std::snprintf(buf, sizeof buf, "0 %u %u %u\n", tri[t], tri[t + 1], tri[t + 2]);
      s += buf;
    }
    return s + "  end trilist\nend object\n";
  }
};

// bench_shaders' Lambert-shaded grid of 2 cells^2 triangles under a point light, width x
// height pixels at one sample each, seen from 6 units above; no output statement (the
// benchmarks give -o).
inline std::string lambertGridScene(int cells, int width, int height) {
  char aspect[32];
  std::snprintf(aspect, sizeof aspect, "%.8g", double(width) / height);
  return "link \"bench_shaders.so\"\n"
         "declare shader color \"b_point_light\" (color \"color\") version 1 apply light end declare\n"
         "declare shader color \"b_lambert\" (color \"diffuse\", array light \"lights\") version 1 end declare\n"
         "options \"opt\" samples 0 0 end options\n"
         "camera \"cam\" focal 1 aperture 1.6 aspect " + std::string(aspect) + " resolution " + std::to_string(width) +
         " " + std::to_string(height) + " end camera\n"
         "instance \"cam_i\" \"cam\" transform 0.9 0 0 0  0 0.9 0 0  0 0 1 0  0 0 -6 1 end instance\n"
         "light \"l\" \"b_point_light\" (\"color\" 1 1 1) origin 1 2 3 end light\ninstance \"l_i\" \"l\" end instance\n"
         "material \"m\" \"b_lambert\" (\"diffuse\" 0.8 0.8 0.8, \"lights\" [\"l_i\"]) end material\n" +
         Grid(cells).asTrilist() +
         "instance \"g\" \"grid\" material \"m\" end instance\n"
         "instgroup \"root\" \"cam_i\" \"l_i\" \"g\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n";
}

}  // namespace bench
