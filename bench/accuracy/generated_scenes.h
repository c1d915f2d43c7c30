// The scenes of scripts/bench accuracy and of the stability tests that are made for each
// setting rather than kept under bench/scenes: .mi text that links base.so and
// accuracy_shaders.so by name, for sandray's -L and -I to find (the sandbox and scaling
// parts render common/grid_scene.h's lambertGridScene).
#pragma once

#include <string>

namespace sandray::accuracy {

// A waved grid 8 units wide `offset` units along x from the origin, its camera 6 units above
// looking down, lit by a directional light from well above every slope: nothing can shadow
// anything. `naive`: the material tests the light with acc_naive_shadow's fixed 1e-4 offset;
// otherwise mib_illum_lambert and mib_light_infinite with shadows, the renderer's own offset.
// A pixel whose red is below 1e-3 is acne. 96 x 72 pixels.
std::string acneScene(double offset, bool naive);

// A white line `widthPixels` wide, 10 degrees from the vertical, over black; 96 x 72 pixels.
// Its sampling comes from the command line (-samples, -contrast).
std::string thinLineScene(double widthPixels);

// Lambert-shaded triangles of every kind a modeller exports by mistake: zero-area (three
// collinear points, two equal corners, one point thrice), duplicate vertices, normals
// pointing against the winding, a sliver a million times longer than wide, and a
// triangle seen exactly edge-on. 96 x 72 pixels.
std::string degenerateScene();

// The same group with one coordinate written `text` (nan, inf, 1e999, ...).
std::string badVertexScene(const std::string& text);

// A closed glass cube (mib_dielectric, ior 1.5, no absorption) with the camera inside it,
// looking at a flat-coloured floor below: most rays are caught by total internal reflection
// until the trace depth ends them. Colours are at most 1, so no pixel may exceed 1.
std::string glassBoxScene(int traceDepth);

// `count` instances of one 200-triangle grid in a square array, 320 x 180 pixels.
std::string instancesScene(int count);

// A 20,000-triangle scene (640 x 360) plus `count` declared shaders, materials using them and objects
// that nothing renders: what a scene does not reach must cost next to nothing.
std::string unusedDeclarationsScene(int count);

}  // namespace sandray::accuracy
