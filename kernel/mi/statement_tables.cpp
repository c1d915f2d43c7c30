#include "mi/statement_tables.h"

namespace sandray::mi {
namespace {

// Words that belong to approximation statements (they also start other statements).
#define APPROX_WORDS \
  "X:displace/surface/subdivision/ccmesh/curve/space/trim/trilist/visible/trace/shadow/caustic/globillum/" \
  "view/any/tree/grid/delaunay/length/distance/angle/spatial/curvature/grading/offscreen/fine/nosmoothing/" \
  "sharp/parametric/regular/implicit/max/samples/all/min"

const std::vector<StatementSpec> kOptions = {
    {"acceleration", "w:raycl/bsp/bsp2/largebsp/grid", "an acceleration method"},
    {"diagnostic samples", "B", "on or off"},
    {"diagnostic photon", "w:off/density/irradiance F?", "off, density or irradiance and a maximum"},
    {"diagnostic grid", "w:off/object/world/camera F?", "off, object, world or camera and a size"},
    {"diagnostic bsp", "w:off/depth/size", "off, depth or size"},
    {"diagnostic finalgather", "B", "on or off"},
    {"samples", "I I?", "the minimum and maximum sampling level"},
    {"shadow", "B|w:sort/segments", "on, off, sort or segments"},
    {"trace", "B", "on or off"},
    {"trace depth", "I I? I?", "reflection, refraction and sum depth"},
    {"photon trace depth", "I I? I?", "reflection, refraction and sum depth"},
    {"scanline", "B|w:opengl/rapid", "on, off, opengl or rapid"},
    {"lens", "B", "on or off"},
    {"volume", "B", "on or off"},
    {"geometry", "B", "on or off"},
    {"displace", "B", "on or off"},
    {"displace presample", "B", "on or off"},
    {"output", "B", "on or off"},
    {"merge", "B", "on or off"},
    {"autovolume", "B", "on or off"},
    {"pass", "B", "on or off"},
    {"filter", "w:box/triangle/gauss/mitchell/lanczos/clip F? F?", "a filter type and its width and height"},
    {"face", "w:front/back/both", "front, back or both"},
    {"field", "w:off/even/odd", "off, even or odd"},
    {"samplelock", "B", "on or off"},
    {"contrast", "F F F F?", "a contrast color (3 or 4 numbers)"},
    {"time contrast", "F F F F?", "a contrast color (3 or 4 numbers)"},
    {"contrast growth", "F", "a factor the contrast grows by at each level finer than the minimum (sandray's own)"},
    {"contour store", "L", "a contour store shader"},
    {"contour contrast", "L", "a contour contrast shader"},
    {"jitter", "F", "a jitter amount"},
    {"shutter", "F F?", "shutter open and close times"},
    {"motion", "B", "on or off"},
    {"motion steps", "I", "a motion step count"},
    {"task size", "I", "a task size"},
    {"raycl subdivision", "I I", "two subdivision values"},
    {"raycl memory", "I", "a memory size"},
    {"bsp size", "I", "a leaf size"},
    {"bsp depth", "I", "a tree depth"},
    {"bsp memory", "I", "a memory size"},
    {"grid size", "F", "a grid size"},
    {"desaturate", "B", "on or off"},
    {"dither", "B", "on or off"},
    {"premultiply", "B", "on or off"},
    {"colorclip", "w:rgb/alpha/raw", "rgb, alpha or raw"},
    {"gamma", "F", "a gamma"},
    {"object space", "", ""},
    {"camera space", "", ""},
    {"mixed space", "", ""},
    {"world space", "", ""},
    {"inheritance", "S", "an inheritance shader name"},
    {"shadowmap", "B|w:opengl/detail", "on, off, opengl or detail"},
    {"shadowmap motion", "B", "on or off"},
    {"shadowmap rebuild", "B|w:merge", "on, off or merge"},
    {"caustic", "B|I", "on, off or a caustic mode"},
    {"caustic accuracy", "I F?", "a photon count and a radius"},
    {"caustic radius", "F", "a radius"},
    {"caustic filter", "w:box/cone/gauss F?", "a filter type and its constant"},
    {"globillum", "B|I", "on, off or a globillum mode"},
    {"globillum accuracy", "I F?", "a photon count and a radius"},
    {"globillum radius", "F", "a radius"},
    {"finalgather", "B|w:fastlookup/only", "on, off, fastlookup or only"},
    {"finalgather accuracy", "w:view? I F? F?", "rays and the maximum and minimum radius"},
    {"finalgather file", "S|A", "a final gather map file"},
    {"finalgather rebuild", "B|w:freeze", "on, off or freeze"},
    {"finalgather filter", "I", "a filter size"},
    {"finalgather falloff", "F F?", "start and stop distances"},
    {"finalgather trace depth", "I I? I? I?", "reflection, refraction, diffuse and sum depth"},
    {"finalgather presample density", "F", "a density"},
    {"finalgather points", "I", "a point count"},
    {"finalgather scale", "F F F F?", "a scale color"},
    {"finalgather secondary scale", "F F F F?", "a scale color"},
    {"photonvol accuracy", "I F?", "a photon count and a radius"},
    {"photonmap file", "S", "a photon map file"},
    {"photonmap rebuild", "B", "on or off"},
    {"photonmap only", "B", "on or off"},
    {"photon autovolume", "B", "on or off"},
    {"approximate", APPROX_WORDS, "an approximation"},
    {"frame buffer", "I S?", "a frame buffer number and its type"},
    {"state", "L?", "a state shader"},
    {"data", "S", "a user data name or null"},
    {"luminance weight", "F F F|w:ntsc/white", "a luminance weight color, ntsc or white"},
    {"hardware", "B|w:all/force/cg/fast/multipass", "a hardware rendering mode"},
    {"lightmap", "B|w:only", "on, off or only"},
    {"hair", "B", "on or off"},
    {"irradiance particles", "B", "on or off"},
    {"ambient occlusion", "B", "on or off"},
    {"ambient occlusion rays", "I", "a ray count"},
    {"ambient occlusion cache", "B", "on or off"},
    {"ambient occlusion cache density", "F", "a density"},
    {"ambient occlusion cache points", "I", "a point count"},
    {"render space", "w:object/camera/mixed/world", "a render space"},
    {"maxdisplace", "F", "a distance"},
    {"memory", "I", "a memory limit in megabytes"},
};

const std::vector<StatementSpec> kCamera = {
    // output [type...] [quality N] file | output types shader
    {"output", "S? w:quality? I? S? S? w:quality? I? S? L?", "image types, a format and a file name, or an output shader"},
    {"lens", "L?", "lens shaders"},
    {"volume", "L?", "volume shaders"},
    {"environment", "L?", "environment shaders"},
    {"pass", "X", "a render pass"},
    {"focal", "F|w:infinity", "a focal length or infinity"},
    {"aperture", "F", "an aperture"},
    {"aspect", "F", "an aspect ratio"},
    {"resolution", "I I", "a width and a height"},
    {"offset", "F F", "x and y offsets"},
    {"window", "I I I I", "xl yl xh yh"},
    {"clip", "F F", "near and far clipping distances"},
    {"frame", "I F?", "a frame number and time"},
    {"field", "I", "a field number"},
    {"data", "S", "a user data name or null"},
    {"framebuffer", "S X:datatype/filtering/filename/filetype/compression/quality/dod/dpi/premultiplied/primary/tiled/user/useopacity/true/false/on/off",
     "a frame buffer name and its attributes"},
    {"lookat", "F F F F F F? F? F?", "a point to look at"},
};

const std::vector<StatementSpec> kLight = {
    {"emitter", "L", "a photon emitter shader"},
    {"origin", "F F F", "a point (3 numbers)"},
    {"direction", "F F F", "a direction (3 numbers)"},
    {"energy", "F F F", "an energy color (3 numbers)"},
    {"exponent", "F", "an exponent"},
    {"caustic photons", "I I?", "photons to store and to emit"},
    {"globillum photons", "I I?", "photons to store and to emit"},
    {"rectangle", "F? F? F? F? F? F? I? I? I? I? I?", "two edge vectors and sample counts"},
    {"disc", "F? F? F? F? I? I? I? I? I?", "a normal, a radius and sample counts"},
    {"sphere", "F? I? I? I? I? I?", "a radius and sample counts"},
    {"cylinder", "F? F? F? F? I? I? I? I? I?", "an axis, a radius and sample counts"},
    {"object", "N? I? I? I? I? I?", "an object instance and sample counts"},
    {"user", "I? I? I? I? I?", "sample counts"},
    {"spread", "F", "a spread (the cosine of the cone angle)"},
    {"shadowmap", "B?", "on or off"},
    {"shadowmap resolution", "I", "a resolution"},
    {"shadowmap softness", "F", "a softness"},
    {"shadowmap samples", "I", "a sample count"},
    {"shadowmap file", "S", "a shadow map file"},
    {"shadowmap camera", "N", "a camera name"},
    {"shadowmap bias", "F", "a bias"},
    {"shadowmap accuracy", "F", "an accuracy"},
    {"shadowmap detail", "B?", "on or off"},
    {"shadowmap merge", "B?", "on or off"},
    {"shadowmap only", "B?", "on or off"},
    {"visible", "B?", "on or off"},
    {"tag", "I", "a label"},
    {"data", "S", "a user data name or null"},
    {"lightprofile", "N", "a light profile"},
};

// `lightprofile "name" format ies file "f.ies" [flags N] [hermite N] [resolution U V] end lightprofile`
const std::vector<StatementSpec> kLightProfile = {
    {"format", "w:ies/eulumdat", "ies or eulumdat"},
    {"file", "S", "a file name"},
    {"flags", "I", "flags"},
    {"hermite", "I", "an interpolation degree"},
    {"resolution", "I I", "the angular resolution"},
};

const std::vector<StatementSpec> kMaterial = {
    {"opaque", "", ""},
    {"nocontour", "", ""},
    {"displace", "L?", "displacement shaders"},
    {"shadow", "L?", "shadow shaders"},
    {"volume", "L?", "volume shaders"},
    {"environment", "L?", "environment shaders"},
    {"contour", "L?", "contour shaders"},
    {"photon", "L?", "photon shaders"},
    {"photonvol", "L?", "photon volume shaders"},
    {"lightmap", "L?", "light map shaders"},
    {"bsdf", "L?", "a BSDF shader"},
    {"hardware", "L?", "hardware shaders"},
};

const std::vector<StatementSpec> kInstance = {
    {"visible", "B?", "on or off"},
    {"shadow", "B|I?", "on, off or a shadow mode"},
    {"shadowmap", "B?", "on or off"},
    {"trace", "B?", "on or off"},
    {"hide", "B?", "on or off"},
    {"select", "B?", "on or off"},
    {"caustic", "B|I?", "on, off or a caustic mode"},
    {"globillum", "B|I?", "on, off or a globillum mode"},
    {"finalgather", "B|I?", "on, off or a final gather mode"},
    {"reflection", "B|I", "a reflection mode"},
    {"refraction", "B|I", "a refraction mode"},
    {"transparency", "B|I", "a transparency mode"},
    {"face", "w:front/back/both", "front, back or both"},
    {"transform", "F* L?", "a transform (16 numbers)"},
    {"motion transform", "F*", "a motion transform (16 numbers)"},
    {"motion off", "", ""},
    {"motion steps", "I", "a motion step count"},
    {"material", "N|A?", "a material or a list of materials"},
    {"light", "S? A", "a light list"},
    {"light shadow", "S? A", "a shadow light list"},
    {"tag", "I", "a label"},
    {"data", "S?", "a user data name or null"},
    {"override", "", ""},
    {"approximate", "A?", "a list of approximations"},
    {"shading samples", "F", "a sample multiplier"},
};

const std::vector<StatementSpec> kInstgroup = {
    {"merge", "F", "a merge distance"},
    {"tag", "I", "a label"},
    {"data", "S", "a user data name or null"},
};

const std::vector<StatementSpec> kObject = {
    {"visible", "B?", "on or off"},
    {"shadow", "B|I?", "on, off or a shadow mode"},
    {"shadowmap", "B?", "on or off"},
    {"trace", "B?", "on or off"},
    {"tagged", "B?", "on or off"},
    {"select", "B?", "on or off"},
    {"caustic", "B|I?", "on, off or a caustic mode"},
    {"globillum", "B|I?", "on, off or a globillum mode"},
    {"finalgather", "B|I?", "on, off or a final gather mode"},
    {"reflection", "B|I", "a reflection mode"},
    {"refraction", "B|I", "a refraction mode"},
    {"transparency", "B|I", "a transparency mode"},
    {"face", "w:front/back/both", "front, back or both"},
    {"samples", "I I?", "minimum and maximum samples"},
    {"ray offset", "F", "a ray offset"},
    {"tag", "I", "a label"},
    {"data", "S", "a user data name or null"},
    {"transform", "F*", "a transform (16 numbers)"},
    {"max displace", "F", "a displacement distance"},
    {"box", "F F F F F F", "a bounding box (6 numbers)"},
    {"motion box", "F F F F F F", "a motion bounding box (6 numbers)"},
    {"file", "S", "a file name"},
    {"intersection", "L", "an intersection shader"},
    {"basis", "S X:rational/matrix/bezier/taylor/bspline/cardinal", "a basis name and type"},
    {"approximate", APPROX_WORDS, "an approximation"},
};

const std::vector<StatementSpec> kGroup = {
    {"curve", "S X:rational/special/mapsto/w", "a curve"},
    {"space curve", "S X", "a space curve"},
    {"surface", "S X:rational/trim/hole/special/mapsto/texture/volume/vector/derivative/w", "a surface"},
    {"connect", "S S F F S S F F", "two surface curves and their ranges"},
    {"approximate", APPROX_WORDS, "an approximation"},
    {"visible", "", ""},
    {"trace", "", ""},
    {"shadow", "", ""},
    {"caustic", "", ""},
    {"globillum", "", ""},
};

const std::vector<StatementSpec> kDeclarationOption = {
    {"version", "I", "a version number"},
    {"scanline", "B", "on or off"},
    {"trace", "B", "on or off"},
    {"shadow", "B|w:sort/segments", "on, off, sort or segments"},
    {"face", "w:front/back/both", "front, back or both"},
    {"texture", "I", "a texture space count"},
    {"bump", "I", "a bump space count"},
    {"derivative", "I? I?", "derivative orders"},
    {"object space", "", ""},
    {"camera space", "", ""},
    {"mixed space", "", ""},
    {"world space", "", ""},
    {"parallel", "", ""},
};

const std::vector<StatementSpec> kPhenomenonItem = {
    {"root", "L", "the root shader list"},
    {"root material", "S", "the root material"},
    {"root light", "S", "the root light"},
    {"output", "S? S? S? L?", "an output statement"},
    {"lens", "L?", "lens shaders"},
    {"volume", "L?", "volume shaders"},
    {"environment", "L?", "environment shaders"},
    {"geometry", "L?", "geometry shaders"},
    {"contour store", "L", "a contour store shader"},
    {"contour contrast", "L", "a contour contrast shader"},
    {"output priority", "I", "a priority"},
    {"lens priority", "I", "a priority"},
    {"volume priority", "I", "a priority"},
};

}  // namespace

const std::vector<StatementSpec>& statementsOf(BlockKind block) {
  switch (block) {
    case BlockKind::Options: return kOptions;
    case BlockKind::Camera: return kCamera;
    case BlockKind::Light: return kLight;
    case BlockKind::Material: return kMaterial;
    case BlockKind::Instance: return kInstance;
    case BlockKind::Instgroup: return kInstgroup;
    case BlockKind::Object: return kObject;
    case BlockKind::Group: return kGroup;
    case BlockKind::DeclarationOption: return kDeclarationOption;
    case BlockKind::PhenomenonItem: return kPhenomenonItem;
    case BlockKind::LightProfile: return kLightProfile;
  }
  return kOptions;
}

std::string_view structuralWordsOf(BlockKind block) {
  switch (block) {
    case BlockKind::Object: return "group/trilist/hair/subdivision/ccmesh";
    case BlockKind::Group: return "v/c/cp/p/strip/fan/subdivision";
    case BlockKind::PhenomenonItem: return "shader/material/light/instance/gui/apply";
    case BlockKind::DeclarationOption: return "gui/apply";
    default: return "";
  }
}

const char* blockName(BlockKind block) {
  switch (block) {
    case BlockKind::Options: return "options";
    case BlockKind::Camera: return "camera";
    case BlockKind::Light: return "light";
    case BlockKind::Material: return "material";
    case BlockKind::Instance: return "instance";
    case BlockKind::Instgroup: return "instgroup";
    case BlockKind::Object: return "object";
    case BlockKind::Group: return "group";
    case BlockKind::DeclarationOption: return "declaration";
    case BlockKind::PhenomenonItem: return "phenomenon";
    case BlockKind::LightProfile: return "lightprofile";
  }
  return "?";
}

}  // namespace sandray::mi
