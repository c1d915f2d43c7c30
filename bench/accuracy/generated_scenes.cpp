#include "generated_scenes.h"

#include <cmath>
#include <cstdio>

#include "common/grid_scene.h"

namespace sandray::accuracy {

namespace {

const char* const kLinkBoth =
    "link \"base.so\"\n$include \"base.mi\"\nlink \"accuracy_shaders.so\"\n$include \"accuracy_shaders.mi\"\n";

std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// A camera at (x, y, z) looking straight down -z, as a world-to-camera instance.
std::string cameraLookingDown(double x, double y, double z, int width, int height, double aperture) {
  return "camera \"cam\"\n    output \"rgba_fp\" \"exr\" \"out.exr\"\n    focal 1 aperture " + number(aperture) +
         " aspect " + number(double(width) / height) + " resolution " + std::to_string(width) + " " +
         std::to_string(height) + "\nend camera\ninstance \"cam_i\" \"cam\" transform 1 0 0 0 0 1 0 0 0 0 1 0 " +
         number(-x) + " " + number(-y) + " " + number(-z) + " 1 end instance\n";
}

}  // namespace

std::string acneScene(double offset, bool naive) {
  // Slopes of the grid stay below 25 degrees; the light comes from 60 degrees above the horizon.
  const double lx = 0.4, ly = 0.3, lz = 0.866;
  std::string s = kLinkBoth;
  s += "options \"opt\" samples 0 0 shadow on end options\n";
  s += cameraLookingDown(offset, 0, 6, 96, 72, 1.2);
  s += "light \"sun\" \"mib_light_infinite\" (\"color\" 1 1 1, \"shadow\" on) direction " + number(-lx) + " " +
       number(-ly) + " " + number(-lz) + " end light\ninstance \"sun_i\" \"sun\" end instance\n";
  if (naive)
    s += "material \"m\" \"acc_naive_shadow\" (\"to_light\" " + number(lx) + " " + number(ly) + " " + number(lz) +
         ", \"epsilon\" 1e-4) end material\n";
  else
    s += "material \"m\" \"mib_illum_lambert\" (\"diffuse\" 1 1 1, \"lights\" [\"sun_i\"]) end material\n";
  s += bench::Grid(64).asTrilist();
  s += "instance \"g\" \"grid\" material \"m\" transform 1 0 0 0 0 1 0 0 0 0 1 0 " + number(-offset) +
       " 0 0 1 end instance\n";
  s += "instgroup \"root\" \"cam_i\" \"sun_i\" \"g\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n";
  return s;
}

std::string thinLineScene(double widthPixels) {
  // At 5 units, 96 pixels span 5 units (aperture 1).
  const double halfWidth = widthPixels * 5.0 / 96 / 2, tilt = 10 * M_PI / 180;
  const double ax = std::sin(tilt) * 2, ay = std::cos(tilt) * 2, nx = std::cos(tilt) * halfWidth,
               ny = -std::sin(tilt) * halfWidth;
  auto corner = [&](double s, double t) { return number(s * ax + t * nx) + " " + number(s * ay + t * ny) + " 0   "; };
  std::string s = kLinkBoth;
  s += "options \"opt\" samples 0 0 end options\n";
  s += cameraLookingDown(0.1, 0, 5, 96, 72, 1);
  s += "material \"white\" \"acc_flat\" (\"color\" 1 1 1) end material\n";
  s += "object \"line\"\n  group\n    " + corner(-1, -1) + corner(-1, 1) + corner(1, 1) + corner(1, -1) +
       "\n    v 0 v 1 v 2 v 3\n    p 0 1 2 3\n  end group\nend object\n";
  s += "instance \"line_i\" \"line\" material \"white\" end instance\n";
  s += "instgroup \"root\" \"cam_i\" \"line_i\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n";
  return s;
}

std::string degenerateScene() {
  std::string s = kLinkBoth;
  s += "options \"opt\" samples 0 1 end options\n";
  s += cameraLookingDown(0, 0, 6, 96, 72, 1.4);
  s += "light \"l\" \"mib_light_point\" (\"color\" 1 1 1, \"shadow\" on) origin 1 2 4 end light\n"
       "instance \"l_i\" \"l\" end instance\n"
       "material \"m\" \"mib_illum_lambert\" (\"ambient\" 0.1 0.1 0.1, \"diffuse\" 0.8 0.8 0.8, \"lights\" [\"l_i\"]) "
       "end material\n";
  s += "object \"bad\"\n  group\n"
       // 0-3 a good quad; 4-6 collinear; 7 equal to 4; 8-10 a sliver; 11-13 edge-on.
       "    -3 -2 0   -1 -2 0   -1 0 0   -3 0 0\n"
       "    0 -2 0   1 -1 0   2 0 0\n"
       "    0 -2 0\n"
       "    -3 1 0   2 1.000001 0   -3 1.000002 0\n"
       "    1 -2 0   1 -2 1   1 0 1\n"
       "    0 0 1   0 0 -1\n"
       "    v 0 n 14 v 1 n 14 v 2 n 15 v 3 n 15\n"
       "    v 4 v 5 v 6 v 7 v 8 v 9 v 10 v 11 v 12 v 13\n"
       "    p 0 1 2 3\n"
       "    p 4 5 6\n"
       "    p 4 7 5\n"
       "    p 7 7 7\n"
       "    p 8 9 10\n"
       "    p 11 12 13\n"
       "  end group\nend object\n";
  s += "instance \"bad_i\" \"bad\" material \"m\" end instance\n";
  s += "instgroup \"root\" \"cam_i\" \"l_i\" \"bad_i\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n";
  return s;
}

std::string badVertexScene(const std::string& text) {
  return "object \"o\"\n  group\n    0 0 0\n    1 0 0\n    " + text +
         " 1 0\n    v 0 v 1 v 2\n    p 0 1 2\n  end group\nend object\n";
}

std::string glassBoxScene(int traceDepth) {
  std::string s = kLinkBoth;
  s += "options \"opt\" samples 0 0 trace depth " + std::to_string(traceDepth) + " " + std::to_string(traceDepth) +
       " " + std::to_string(traceDepth) + " end options\n";
  s += cameraLookingDown(0.2, 0.1, 0.3, 64, 48, 1.6);
  s += "material \"glass\" \"mib_dielectric\" (\"refract\" 1, \"ior\" 1.5) end material\n"
       "material \"floor\" \"acc_checker\" (\"a\" 1 1 1, \"b\" 0.2 0.3 0.5, \"size\" 0.5) end material\n";
  s += "object \"cube\"\n  group\n"
       "    -1 -1 -1   1 -1 -1   1 1 -1   -1 1 -1\n    -1 -1 1   1 -1 1   1 1 1   -1 1 1\n"
       "    v 0 v 1 v 2 v 3 v 4 v 5 v 6 v 7\n"
       "    p 0 3 2 1\n    p 4 5 6 7\n    p 0 1 5 4\n    p 2 3 7 6\n    p 0 4 7 3\n    p 1 2 6 5\n"
       "  end group\nend object\n"
       "object \"square\"\n  group\n    -1 -1 0   1 -1 0   1 1 0   -1 1 0\n    v 0 v 1 v 2 v 3\n    p 0 1 2 3\n"
       "  end group\nend object\n";
  s += "instance \"box_i\" \"cube\" material \"glass\" end instance\n"
       "instance \"floor_i\" \"square\" material \"floor\" transform 0.25 0 0 0 0 0.25 0 0 0 0 1 0 0 0 2 1 end instance\n";
  s += "instgroup \"root\" \"cam_i\" \"box_i\" \"floor_i\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n";
  return s;
}

std::string instancesScene(int count) {
  std::string s = kLinkBoth;
  s += "options \"opt\" samples 0 0 end options\n";
  const int side = static_cast<int>(std::ceil(std::sqrt(double(count))));
  const double spacing = 9.0, extent = side * spacing;  // each grid is 8 units wide
  s += cameraLookingDown(0, 0, extent * 0.8, 320, 180, 1.3);
  s += "light \"sun\" \"mib_light_infinite\" (\"color\" 1 1 1) direction -0.3 -0.2 -1 end light\n"
       "instance \"sun_i\" \"sun\" end instance\n"
       "material \"m\" \"mib_illum_lambert\" (\"ambient\" 0.1 0.1 0.1, \"diffuse\" 0.8 0.8 0.8, \"lights\" [\"sun_i\"]) "
       "end material\n";
  s += bench::Grid(10).asTrilist("tile");
  std::string group = "instgroup \"root\" \"cam_i\" \"sun_i\"";
  for (int i = 0; i < count; ++i) {
    double x = (i % side - (side - 1) / 2.0) * spacing, y = (i / side - (side - 1) / 2.0) * spacing;
    std::string name = "t" + std::to_string(i);
    s += "instance \"" + name + "\" \"tile\" material \"m\" transform 1 0 0 0 0 1 0 0 0 0 1 0 " + number(-x) + " " +
         number(-y) + " 0 1 end instance\n";
    group += " \"" + name + "\"";
  }
  s += group + " end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n";
  return s;
}

std::string unusedDeclarationsScene(int count) {
  std::string s = kLinkBoth;
  s += "options \"opt\" samples 0 0 end options\n";
  s += cameraLookingDown(0, 0, 6, 640, 360, 1.6);
  s += "light \"sun\" \"mib_light_infinite\" (\"color\" 1 1 1) direction -0.3 -0.2 -1 end light\n"
       "instance \"sun_i\" \"sun\" end instance\n"
       "material \"m\" \"mib_illum_lambert\" (\"diffuse\" 0.8 0.8 0.8, \"lights\" [\"sun_i\"]) end material\n";
  s += bench::Grid(100).asTrilist();
  for (int i = 0; i < count; ++i) {
    const std::string n = std::to_string(i);
    // A declaration no library defines (nothing looks for its code until it is used), a
    // material of it, and an object with an instance outside the root group.
    s += "declare shader color \"unused_shader_" + n +
         "\" (color \"diffuse\", array light \"lights\") version 1 apply material end declare\n";
    s += "material \"unused_m" + n + "\" \"unused_shader_" + n + "\" (\"diffuse\" 0.5 0.5 0.5) end material\n";
    s += "object \"unused_o" + n + "\"\n  group\n    0 0 0   1 0 0   0 1 0\n    v 0 v 1 v 2\n    p 0 1 2\n"
         "  end group\nend object\n";
    s += "instance \"unused_i" + n + "\" \"unused_o" + n + "\" material \"unused_m" + n + "\" end instance\n";
  }
  s += "instance \"g\" \"grid\" material \"m\" end instance\n"
       "instgroup \"root\" \"cam_i\" \"sun_i\" \"g\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n";
  return s;
}

}  // namespace sandray::accuracy
