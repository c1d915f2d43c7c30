#include "element_views.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>

#include "shader.h"

namespace sandray::plugins {
namespace {

const mi::Statement* find(const mi::Element& e, const char* keyword) { return mi::lastStatement(e, keyword); }

float number(const mi::Statement* s, size_t i, float otherwise) {
  return s && i < s->args.size() && s->args[i].isNumber() ? static_cast<float>(s->args[i].number) : otherwise;
}

int integer(const mi::Statement* s, size_t i, int otherwise) {
  return s && i < s->args.size() && s->args[i].isNumber() ? static_cast<int>(s->args[i].number) : otherwise;
}

void fillCamera(const mi::Element& e, miCamera& c) {
  const mi::Statement* focal = find(e, "focal");
  c.orthographic = focal && !focal->args.empty() && focal->args[0].kind == mi::Value::Kind::Symbol ? miTRUE : miFALSE;
  c.focal = c.orthographic ? 1.0f : number(focal, 0, 1.0f);
  c.aperture = number(find(e, "aperture"), 0, 1.0f);
  c.aspect = number(find(e, "aspect"), 0, 1.0f);
  const mi::Statement* clip = find(e, "clip");
  c.clip.min = number(clip, 0, 0.001f);
  c.clip.max = number(clip, 1, 1e6f);
  const mi::Statement* res = find(e, "resolution");
  c.x_resolution = integer(res, 0, 768);
  c.y_resolution = integer(res, 1, 576);
  const mi::Statement* w = find(e, "window");
  c.window.xl = integer(w, 0, 0);
  c.window.yl = integer(w, 1, 0);
  c.window.xh = integer(w, 2, c.x_resolution);
  c.window.yh = integer(w, 3, c.y_resolution);
  const mi::Statement* frame = find(e, "frame");
  c.frame = integer(frame, 0, 0);
  c.frame_time = number(frame, 1, 0.0f);
  c.frame_field = integer(find(e, "field"), 0, 0);
  const mi::Statement* offset = find(e, "offset");
  c.x_offset = number(offset, 0, 0.0f);
  c.y_offset = number(offset, 1, 0.0f);
}

char letter(const mi::Statement* s, char otherwise) {
  if (!s || s->args.empty()) return otherwise;
  const mi::Value& v = s->args[0];
  if (v.kind == mi::Value::Kind::Boolean) return v.boolean ? 1 : 0;
  return v.text.empty() ? otherwise : v.text[0];
}

void fillOptions(const mi::Element& e, db::Tag tag, miOptions& o) {
  o.string_options = tag;  // mi::shader::Interface::getOptions reads them from the element
  const mi::Statement* trace = find(e, "trace");
  o.trace = !trace || trace->args.empty() || trace->args[0].boolean ? miTRUE : miFALSE;
  const mi::Statement* depth = find(e, "trace depth");
  o.reflection_depth = integer(depth, 0, 1);
  o.refraction_depth = integer(depth, 1, 1);
  o.trace_depth = integer(depth, 2, o.reflection_depth + o.refraction_depth);
  const mi::Statement* samples = find(e, "samples");
  o.min_samples = integer(samples, 0, -2);
  o.max_samples = integer(samples, 1, o.min_samples + 2);
  const mi::Statement* contrast = find(e, "contrast");
  o.contrast = miColor{number(contrast, 0, 0.1f), number(contrast, 1, 0.1f), number(contrast, 2, 0.1f), number(contrast, 3, 0.1f)};
  const mi::Statement* filter = find(e, "filter");
  o.filter = filter && !filter->args.empty() ? filter->args[0].text == "lanczos" ? 'l' : filter->args[0].text[0] : 'b';
  o.filter_size_x = number(filter, 1, 1.0f);
  o.filter_size_y = number(filter, 2, o.filter_size_x);
  const mi::Statement* shadow = find(e, "shadow");
  char sh = letter(shadow, 1);
  o.shadow = sh == 's' ? (shadow->args[0].text == "sort" ? 'l' : 's') : sh;
  const mi::Statement* face = find(e, "face");
  o.face = face ? (face->args[0].text == "both" ? 'a' : face->args[0].text[0]) : 'a';
  o.jitter = number(find(e, "jitter"), 0, 0.0f);
  const mi::Statement* shutter = find(e, "shutter");
  o.shutter = number(shutter, shutter && shutter->args.size() > 1 ? 1 : 0, 0.0f);
  o.shutter_delay = shutter && shutter->args.size() > 1 ? number(shutter, 0, 0.0f) : 0.0f;
  o.task_size = integer(find(e, "task size"), 0, 0);
  o.gamma = number(find(e, "gamma"), 0, 1.0f);
  // Output: premultiplied by default, colour clipping rgb (0), alpha (1) or raw (2).
  o.nopremult = letter(find(e, "premultiply"), 1) == 0 ? miTRUE : miFALSE;
  o.dither = letter(find(e, "dither"), 0) == 1 ? miTRUE : miFALSE;
  o.desaturate = letter(find(e, "desaturate"), 0) == 1 ? miTRUE : miFALSE;
  const mi::Statement* clip = find(e, "colorclip");
  char c = letter(clip, 'r');
  o.colorclip = c == 'a' ? 1 : c == 'r' && clip && !clip->args.empty() && clip->args[0].text == "raw" ? 2 : 0;
  // Feature switches: `lens off` and the like.
  o.no_lens = letter(find(e, "lens"), 1) == 0 ? miTRUE : miFALSE;
  o.no_volume = letter(find(e, "volume"), 1) == 0 ? miTRUE : miFALSE;
  o.no_geometry = letter(find(e, "geometry"), 1) == 0 ? miTRUE : miFALSE;
  o.no_displace = letter(find(e, "displace"), 1) == 0 ? miTRUE : miFALSE;
  o.no_output = letter(find(e, "output"), 1) == 0 ? 1 : 0;
  o.no_merge = letter(find(e, "merge"), 1) == 0 ? miTRUE : miFALSE;
  o.luminance_weight = miColor{0.299f, 0.587f, 0.114f, 0.0f};
  o.render_space = 'o';
  for (const char* s : {"camera space", "mixed space", "world space"})
    if (find(e, s)) o.render_space = s[0];
}

// A light element: origin and direction in light space, the area shape, photon settings.
void fillLight(const mi::Element& e, miLight& l) {
  auto vector = [](const mi::Statement* s, size_t first) {
    return miVector{number(s, first, 0.0f), number(s, first + 1, 0.0f), number(s, first + 2, 0.0f)};
  };
  const mi::Statement* origin = find(e, "origin");
  const mi::Statement* direction = find(e, "direction");
  l.type = direction ? (origin ? miLIGHT_SPOT : miLIGHT_DIRECTION) : miLIGHT_ORIGIN;
  l.origin = vector(origin, 0);
  l.direction = direction ? vector(direction, 0) : miVector{0, 0, -1};
  float length = std::sqrt(l.direction.x * l.direction.x + l.direction.y * l.direction.y + l.direction.z * l.direction.z);
  if (length > 0) l.direction = miVector{l.direction.x / length, l.direction.y / length, l.direction.z / length};
  l.spread = number(find(e, "spread"), 0, 0.0f);
  const mi::Statement* energy = find(e, "energy");
  l.energy = miColor{number(energy, 0, 0.0f), number(energy, 1, 0.0f), number(energy, 2, 0.0f), 0.0f};
  l.exponent = number(find(e, "exponent"), 0, 2.0f);
  const mi::Statement* caustic = find(e, "caustic photons");
  l.caustic_store_photons = static_cast<unsigned>(integer(caustic, 0, 0));
  const mi::Statement* global = find(e, "globillum photons");
  l.global_store_photons = static_cast<unsigned>(integer(global, 0, 0));
  // Area shapes and their sample counts (u v after the shape's numbers; 1 x 1 if not given).
  const mi::Statement* shape = nullptr;
  size_t firstSample = 0;
  if ((shape = find(e, "rectangle")) && shape->args.size() >= 6) {
    l.area = miLIGHT_RECTANGLE;
    l.primitive.rectangle = miLight_rectangle{vector(shape, 0), vector(shape, 3)};
    firstSample = 6;
  } else if ((shape = find(e, "disc")) && shape->args.size() >= 4) {
    l.area = miLIGHT_DISC;
    l.primitive.disc = miLight_disc{vector(shape, 0), number(shape, 3, 0.0f)};
    firstSample = 4;
  } else if ((shape = find(e, "sphere")) && !shape->args.empty()) {
    l.area = miLIGHT_SPHERE;
    l.primitive.sphere.radius = number(shape, 0, 0.0f);
    firstSample = 1;
  } else if ((shape = find(e, "cylinder")) && shape->args.size() >= 4) {
    l.area = miLIGHT_CYLINDER;
    l.primitive.cylinder = miLight_cylinder{vector(shape, 0), number(shape, 3, 0.0f)};
    firstSample = 4;
  } else {
    shape = nullptr;
    l.area = miLIGHT_NONE;
  }
  l.samples_u = static_cast<short>(std::max(1, integer(shape, firstSample, 1)));
  l.samples_v = static_cast<short>(std::max(1, integer(shape, firstSample + 1, 1)));
  const mi::Statement* visible = find(e, "visible");
  l.visible = visible && (visible->args.empty() || visible->args[0].boolean) ? miTRUE : miFALSE;
  l.use_shadow_maps = find(e, "shadowmap") ? miTRUE : miFALSE;
  l.label = static_cast<miUint>(integer(find(e, "tag"), 0, 0));
}

void fillInstance(const db::Database& db, const mi::Element& e, miInstance& inst) {
  mi_matrix_ident(inst.tf.global_to_local);
  mi_matrix_ident(inst.tf.local_to_global);
  if (const mi::Statement* t = find(e, "transform")) {
    if (t->args.size() == 16) {
      for (int i = 0; i < 16; ++i) inst.tf.global_to_local[i] = static_cast<float>(t->args[static_cast<size_t>(i)].number);
      if (!mi_matrix_invert(inst.tf.local_to_global, inst.tf.global_to_local)) mi_matrix_ident(inst.tf.local_to_global);
    }
  }
  if (const db::StoredElement* item = db.find(e.item)) inst.item = item->tag;
  if (const mi::Statement* m = find(e, "material"))
    if (!m->args.empty() && m->args[0].kind == mi::Value::Kind::String)
      if (const db::StoredElement* mat = db.find(m->args[0].text)) inst.material = mat->tag;
  if (const mi::Statement* tag = find(e, "tag")) inst.label = static_cast<miUint>(integer(tag, 0, 0));
}

std::atomic<uint64_t> nextViewsId{1};

// Each thread's views of late: shaders ask for the same few instances at every sample (the
// space conversions), and taking the lock for each made the render threads queue behind one
// another (measured on bench/scenes/aa.mi: 17% of its render time in pthread_mutex_lock).
struct RecentView {
  uint64_t owner = 0;  // ElementViews::id_
  db::Tag tag = 0;
  uint64_t version = 0;
  void* bytes = nullptr;
  int type = 0;
};
constexpr db::Tag kRecentViews = 8;
thread_local RecentView tRecentViews[kRecentViews];

}  // namespace

ElementViews::ElementViews(const db::Database& db) : db_(db), id_(nextViewsId.fetch_add(1)) {}

// The database does not change while shaders run, so it is read without the lock; only the views are guarded.
void* ElementViews::access(db::Tag tag, int* sceneType) {
  if (const std::string* s = db_.stringOf(tag)) {
    if (sceneType) *sceneType = miSCENE_STRING;
    return const_cast<char*>(s->c_str());
  }
  const db::StoredElement* se = db_.get(tag);
  if (!se) return nullptr;
  // A view is replaced only when its element's version changes, and versions never repeat.
  RecentView& recent = tRecentViews[tag % kRecentViews];
  if (recent.owner == id_ && recent.tag == tag && recent.version == se->version) {
    if (sceneType) *sceneType = recent.type;
    return recent.bytes;
  }
  std::lock_guard<std::recursive_mutex> guard(lock_);
  auto it = views_.find(tag);
  if (it != views_.end() && it->second.version == se->version) {
    recent = {id_, tag, se->version, it->second.bytes.data(), it->second.type};
    if (sceneType) *sceneType = it->second.type;
    return it->second.bytes.data();
  }
  View v;
  v.version = se->version;
  switch (se->element.kind) {
    case mi::ElementKind::Camera:
      v.type = miSCENE_CAMERA;
      v.bytes.assign((sizeof(miCamera) + 7) / 8, 0);
      fillCamera(se->element, *reinterpret_cast<miCamera*>(v.bytes.data()));
      break;
    case mi::ElementKind::Options:
      v.type = miSCENE_OPTIONS;
      v.bytes.assign((sizeof(miOptions) + 7) / 8, 0);
      fillOptions(se->element, tag, *reinterpret_cast<miOptions*>(v.bytes.data()));
      break;
    case mi::ElementKind::Light:
      v.type = miSCENE_LIGHT;
      v.bytes.assign((sizeof(miLight) + 7) / 8, 0);
      fillLight(se->element, *reinterpret_cast<miLight*>(v.bytes.data()));
      break;
    case mi::ElementKind::Instance:
      v.type = miSCENE_INSTANCE;
      v.bytes.assign((sizeof(miInstance) + 7) / 8, 0);
      fillInstance(db_, se->element, *reinterpret_cast<miInstance*>(v.bytes.data()));
      break;
    default: return nullptr;
  }
  if (sceneType) *sceneType = v.type;
  View& stored = views_[tag] = std::move(v);
  recent = {id_, tag, stored.version, stored.bytes.data(), stored.type};
  return stored.bytes.data();
}

// The view of `tag`'s element, or of the item of the instance `tag` names, if it is of `type`.
void* ElementViews::itemView(db::Tag tag, int type) {
  const db::StoredElement* se = db_.get(tag);
  if (se && se->element.kind == mi::ElementKind::Instance) {
    const db::StoredElement* item = db_.find(se->element.item);
    if (!item) return nullptr;
    tag = item->tag;
  }
  int found = 0;
  void* v = access(tag, &found);
  return found == type ? v : nullptr;
}

void* ElementViews::camera(db::Tag tag) { return itemView(tag, miSCENE_CAMERA); }

void* ElementViews::light(db::Tag tag) { return itemView(tag, miSCENE_LIGHT); }

void* ElementViews::options(db::Tag tag) {
  int type = 0;
  void* v = access(tag, &type);
  return type == miSCENE_OPTIONS ? v : nullptr;
}

}  // namespace sandray::plugins
