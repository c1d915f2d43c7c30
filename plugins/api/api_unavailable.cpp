// The parts of the mental ray shader API that need layers sandray has not built yet:
// the renderer (tracing, lights, textures, photons, frame buffers, sampling) and the
// geometry shader scene API. Each returns failure and says so once, at warning level,
// naming the function. The renderer and base-shader issues replace them.
#include "first_time.h"
#include "geoshader.h"
#include "plugins/shader_host.h"

namespace {

enum Missing { kRenderer, kGeometryApi };

void unavailable(const char* function, Missing what) {
  if (!sandray::api::firstTime(function)) return;
  mi_warning("%s is not available yet: it needs %s, which sandray has not built; the call returns failure", function,
             what == kRenderer ? "the renderer" : "the geometry shader scene API");
}

}  // namespace

extern "C" {

miBoolean mi_raster_unit(miState *state, miVector *x, miVector *y) {
  unavailable("mi_raster_unit", kRenderer);
  return miFALSE;
}

void* mi_db_create(miTag *tag, int type, int size) {
  unavailable("mi_db_create", kRenderer);
  return nullptr;
}

void* mi_db_realloc(miTag tag, miUint size) {
  unavailable("mi_db_realloc", kRenderer);
  return nullptr;
}

void mi_db_delete(miTag tag) {
  unavailable("mi_db_delete", kRenderer);
}

miTag mi_db_copy(miTag tag) {
  unavailable("mi_db_copy", kRenderer);
  return miNULLTAG;
}

miBoolean mi_shaderstate_set(miState *state, const char *key, void *value, int valsize, int lifetime) {
  unavailable("mi_shaderstate_set", kRenderer);
  return miFALSE;
}

void* mi_shaderstate_get(miState *state, const char *key, int *valsize) {
  unavailable("mi_shaderstate_get", kRenderer);
  return nullptr;
}

void mi_shaderstate_enumerate(miState *state, miBoolean (*cb)(void *arg, char *key, void *val, int vsz, int life), void *arg) {
  unavailable("mi_shaderstate_enumerate", kRenderer);
}

void mi_phen_unclone(miTag tag) {
  unavailable("mi_phen_unclone", kRenderer);
}

miBoolean mi_call_material(miColor *result, miState *state) {
  unavailable("mi_call_material", kRenderer);
  return miFALSE;
}

miBoolean mi_call_shadow_material(miColor *result, miState *state) {
  unavailable("mi_call_shadow_material", kRenderer);
  return miFALSE;
}

miBoolean mi_call_environment_material(miColor *result, miState *state) {
  unavailable("mi_call_environment_material", kRenderer);
  return miFALSE;
}

miBoolean mi_call_volume_material(miColor *result, miState *state) {
  unavailable("mi_call_volume_material", kRenderer);
  return miFALSE;
}

miBoolean mi_call_photon_material(miColor *energy, miState *state) {
  unavailable("mi_call_photon_material", kRenderer);
  return miFALSE;
}

miBoolean mi_call_photonvol_material(miColor *result, miState *state) {
  unavailable("mi_call_photonvol_material", kRenderer);
  return miFALSE;
}

void mi_flush_cache(miState *state) {
  unavailable("mi_flush_cache", kRenderer);
}

miBoolean mi_continue_shadow_seg(miColor *result, miState *state) {
  unavailable("mi_continue_shadow_seg", kRenderer);
  return miFALSE;
}

void mi_opacity_set(miState *state, const miColor *opacity) {
  unavailable("mi_opacity_set", kRenderer);
}

miBoolean mi_opacity_get(miState *state, miColor *opacity) {
  unavailable("mi_opacity_get", kRenderer);
  return miFALSE;
}

miScalar mi_scattering_pathlength(miState *state, miScalar k) {
  unavailable("mi_scattering_pathlength", kRenderer);
  return 0;
}

miRay_type mi_choose_scatter_type(miState *state, miScalar transp, miColor *diffuse, miColor *glossy, miColor *specular) {
  unavailable("mi_choose_scatter_type", kRenderer);
  return miRAY_NONE;
}

miRay_type mi_choose_simple_scatter_type(miState *state, miColor *rdiffuse, miColor *rspecular, miColor *tdiffuse, miColor *tspecular) {
  unavailable("mi_choose_simple_scatter_type", kRenderer);
  return miRAY_NONE;
}

int mi_choose_lobe(miState *state, miScalar r) {
  unavailable("mi_choose_lobe", kRenderer);
  return 0;
}

miScalar mi_schlick_scatter(const miVector *di, const miVector *dr, miScalar directionality) {
  unavailable("mi_schlick_scatter", kRenderer);
  return 0;
}

void mi_texture_info(miTag tex, int *xres, int *yres, void **paras) {
  unavailable("mi_texture_info", kRenderer);
}

void ** mi_shader_info(miState *state) {
  unavailable("mi_shader_info", kRenderer);
  return nullptr;
}

int mi_instance_info(miTag inst, void **paras, void **spare1, void **spare2, void **spare3) {
  unavailable("mi_instance_info", kRenderer);
  return 0;
}

miBoolean mi_lookup_filter_color_texture(miColor *color, miState *state, miTag tex, const miTexfilter *paras, miMatrix ST) {
  unavailable("mi_lookup_filter_color_texture", kRenderer);
  return miFALSE;
}

miBoolean mi_lookup_filter_color_texture_x(miColor *color, miState *state, miTag tex, const miTexfilter *paras, miMatrix ST, miScalar filter) {
  unavailable("mi_lookup_filter_color_texture_x", kRenderer);
  return miFALSE;
}

miBoolean mi_texture_filter_project(miVector p[3], miVector t[3], miState *state, miScalar disc_r, miUint space) {
  unavailable("mi_texture_filter_project", kRenderer);
  return miFALSE;
}

miBoolean mi_texture_filter_transform(miMatrix ST, miVector p[3], miVector t[3]) {
  unavailable("mi_texture_filter_transform", kRenderer);
  return miFALSE;
}

miBoolean mi_texture_interpolate(miState *state, miUint space, miScalar *result) {
  unavailable("mi_texture_interpolate", kRenderer);
  return miFALSE;
}

miBoolean mi_compute_volume_irradiance(miColor *result, miState *state) {
  unavailable("mi_compute_volume_irradiance", kRenderer);
  return miFALSE;
}

miScalar mi_ambient_occlusion(miState *state, miAmboccl_options *options, miVector *bent_normal) {
  unavailable("mi_ambient_occlusion", kRenderer);
  return 0;
}

miBoolean mi_store_photon(miColor *energy, miState *state) {
  unavailable("mi_store_photon", kRenderer);
  return miFALSE;
}

miBoolean mi_store_volume_photon(miColor *energy, miState *state) {
  unavailable("mi_store_volume_photon", kRenderer);
  return miFALSE;
}

miBoolean mi_photon_reflection_specular(miColor *energy, miState *state, miVector *dir) {
  unavailable("mi_photon_reflection_specular", kRenderer);
  return miFALSE;
}

miBoolean mi_photon_reflection_glossy(miColor *energy, miState *state, miVector *dir) {
  unavailable("mi_photon_reflection_glossy", kRenderer);
  return miFALSE;
}

miBoolean mi_photon_reflection_diffuse(miColor *energy, miState *state, miVector *dir) {
  unavailable("mi_photon_reflection_diffuse", kRenderer);
  return miFALSE;
}

miBoolean mi_photon_transmission_specular(miColor *energy, miState *state, miVector *dir) {
  unavailable("mi_photon_transmission_specular", kRenderer);
  return miFALSE;
}

miBoolean mi_photon_transmission_glossy(miColor *energy, miState *state, miVector *dir) {
  unavailable("mi_photon_transmission_glossy", kRenderer);
  return miFALSE;
}

miBoolean mi_photon_transmission_diffuse(miColor *energy, miState *state, miVector *dir) {
  unavailable("mi_photon_transmission_diffuse", kRenderer);
  return miFALSE;
}

miBoolean mi_photon_transparent(miColor *energy, miState *state) {
  unavailable("mi_photon_transparent", kRenderer);
  return miFALSE;
}

miBoolean mi_photon_light(miColor *energy, miState *state) {
  unavailable("mi_photon_light", kRenderer);
  return miFALSE;
}

miBoolean mi_photon_volume_scattering(miColor *energy, miState *state, miVector *dir) {
  unavailable("mi_photon_volume_scattering", kRenderer);
  return miFALSE;
}

miInteger mi_volume_num_shaders(miState *state) {
  unavailable("mi_volume_num_shaders", kRenderer);
  return 0;
}

miInteger mi_volume_cur_shader(miState *state) {
  unavailable("mi_volume_cur_shader", kRenderer);
  return 0;
}

miColor * mi_volume_user_color(miState *state) {
  unavailable("mi_volume_user_color", kRenderer);
  return nullptr;
}

miTag const * mi_volume_tags(miState *state) {
  unavailable("mi_volume_tags", kRenderer);
  return nullptr;
}

miTag const * mi_volume_instances(miState *state) {
  unavailable("mi_volume_instances", kRenderer);
  return nullptr;
}

miBoolean mi_fb_put(miState *state, int fb, void *data) {
  unavailable("mi_fb_put", kRenderer);
  return miFALSE;
}

miBoolean mi_fb_get(miState *state, int fb, void *data) {
  unavailable("mi_fb_get", kRenderer);
  return miFALSE;
}

void mi_img_put_vector(miImg_image *img, const miVector *v, int x, int y) {
  unavailable("mi_img_put_vector", kRenderer);
}

void mi_img_get_vector(const miImg_image *img, miVector *v, int x, int y) {
  unavailable("mi_img_get_vector", kRenderer);
}

void mi_img_put_normal(miImg_image *img, const miVector *n, int x, int y) {
  unavailable("mi_img_put_normal", kRenderer);
}

void mi_img_get_normal(const miImg_image *img, miVector *n, int x, int y) {
  unavailable("mi_img_get_normal", kRenderer);
}

void mi_img_put_label(miImg_image *img, miUint label, int x, int y) {
  unavailable("mi_img_put_label", kRenderer);
}

void mi_img_get_label(const miImg_image *img, miUint *label, int x, int y) {
  unavailable("mi_img_get_label", kRenderer);
}

void mi_img_put_coverage(miImg_image *img, float c, int x, int y) {
  unavailable("mi_img_put_coverage", kRenderer);
}

void mi_img_get_coverage(const miImg_image *img, float *c, int x, int y) {
  unavailable("mi_img_get_coverage", kRenderer);
}

miDlist * mi_api_dlist_create(int type) {
  unavailable("mi_api_dlist_create", kGeometryApi);
  return nullptr;
}

miBoolean mi_api_dlist_add(miDlist *list, void *elem) {
  unavailable("mi_api_dlist_add", kGeometryApi);
  return miFALSE;
}

miBoolean mi_api_dlist_delete(miDlist *list) {
  unavailable("mi_api_dlist_delete", kGeometryApi);
  return miFALSE;
}

void* mi_scene_edit(miTag tag) {
  unavailable("mi_scene_edit", kGeometryApi);
  return nullptr;
}

void mi_scene_edit_end(miTag tag) {
  unavailable("mi_scene_edit_end", kGeometryApi);
}

miBoolean mi_geoshader_tesselate(miState *state, miTag *leaves, miTag root) {
  unavailable("mi_geoshader_tesselate", kGeometryApi);
  return miFALSE;
}

miBoolean mi_geoshader_tesselate_end(miTag leaves) {
  unavailable("mi_geoshader_tesselate_end", kGeometryApi);
  return miFALSE;
}

miTag mi_api_decl_lookup(char *name) {
  unavailable("mi_api_decl_lookup", kGeometryApi);
  return miNULLTAG;
}

miBoolean mi_api_delete(char *name) {
  unavailable("mi_api_delete", kGeometryApi);
  return miFALSE;
}

miBoolean mi_api_incremental(miBoolean on) {
  unavailable("mi_api_incremental", kGeometryApi);
  return miFALSE;
}

miTag mi_api_taglist(miDlist *tags) {
  unavailable("mi_api_taglist", kGeometryApi);
  return miNULLTAG;
}

miBoolean mi_api_scope_begin(char *name) {
  unavailable("mi_api_scope_begin", kGeometryApi);
  return miFALSE;
}

miBoolean mi_api_scope_end(void) {
  unavailable("mi_api_scope_end", kGeometryApi);
  return miFALSE;
}

char* mi_api_scope_apply(char *name) {
  unavailable("mi_api_scope_apply", kGeometryApi);
  return nullptr;
}

miBoolean mi_api_object_file(char *filename) {
  unavailable("mi_api_object_file", kGeometryApi);
  return miFALSE;
}

miBoolean mi_api_object_callback(miApi_object_callback cb, void *data) {
  unavailable("mi_api_object_callback", kGeometryApi);
  return miFALSE;
}

miBoolean mi_api_object_matrix(miMatrix matrix) {
  unavailable("mi_api_object_matrix", kGeometryApi);
  return miFALSE;
}

miBoolean mi_api_basis_add(char *name, miBoolean rational, enum miBasis_type type, miUshort degree, miUshort stepsize, miDlist *matrix) {
  unavailable("mi_api_basis_add", kGeometryApi);
  return miFALSE;
}

miBoolean mi_api_geovector_xyz_add(miGeoVector *v) {
  unavailable("mi_api_geovector_xyz_add", kGeometryApi);
  return miFALSE;
}

miBoolean mi_api_vertex_deriv2_add(int duu, int dvv, int duv) {
  unavailable("mi_api_vertex_deriv2_add", kGeometryApi);
  return miFALSE;
}

miBoolean mi_api_vertex_motion_add(int m) {
  unavailable("mi_api_vertex_motion_add", kGeometryApi);
  return miFALSE;
}

miBoolean mi_api_vertex_user_add(int u) {
  unavailable("mi_api_vertex_user_add", kGeometryApi);
  return miFALSE;
}

miBoolean mi_api_poly_approx(miApprox *approx) {
  unavailable("mi_api_poly_approx", kGeometryApi);
  return miFALSE;
}

miBoolean mi_api_instance_approx(miApprox *approx, miBoolean) {
  unavailable("mi_api_instance_approx", kGeometryApi);
  return miFALSE;
}

void mi_api_light_list_begin(void) {
  unavailable("mi_api_light_list_begin", kGeometryApi);
}

miBoolean mi_api_light_list_add(char *light) {
  unavailable("mi_api_light_list_add", kGeometryApi);
  return miFALSE;
}

miTag mi_api_light_list_end(void) {
  unavailable("mi_api_light_list_end", kGeometryApi);
  return miNULLTAG;
}

miBoolean mi_api_instgroup_delitem(char *name) {
  unavailable("mi_api_instgroup_delitem", kGeometryApi);
  return miFALSE;
}

miMaterial * mi_api_material_begin(char *name) {
  unavailable("mi_api_material_begin", kGeometryApi);
  return nullptr;
}

miTag mi_api_material_end(void) {
  unavailable("mi_api_material_end", kGeometryApi);
  return miNULLTAG;
}

miTag mi_api_material_lookup(char *name) {
  unavailable("mi_api_material_lookup", kGeometryApi);
  return miNULLTAG;
}

miLight * mi_api_light_begin(char *name) {
  unavailable("mi_api_light_begin", kGeometryApi);
  return nullptr;
}

miTag mi_api_light_end(void) {
  unavailable("mi_api_light_end", kGeometryApi);
  return miNULLTAG;
}

miTag mi_api_light_lookup(char *name) {
  unavailable("mi_api_light_lookup", kGeometryApi);
  return miNULLTAG;
}

miBoolean mi_api_function_call(char *decl_name) {
  unavailable("mi_api_function_call", kGeometryApi);
  return miFALSE;
}

miBoolean mi_api_parameter_name(char *name) {
  unavailable("mi_api_parameter_name", kGeometryApi);
  return miFALSE;
}

miBoolean mi_api_parameter_value(miParam_type type, void *value, int *, int *) {
  unavailable("mi_api_parameter_value", kGeometryApi);
  return miFALSE;
}

miBoolean mi_api_parameter_push(miBoolean) {
  unavailable("mi_api_parameter_push", kGeometryApi);
  return miFALSE;
}

miBoolean mi_api_parameter_pop(void) {
  unavailable("mi_api_parameter_pop", kGeometryApi);
  return miFALSE;
}

miBoolean mi_api_new_array_element(void) {
  unavailable("mi_api_new_array_element", kGeometryApi);
  return miFALSE;
}

miTag mi_api_function_call_end(miTag) {
  unavailable("mi_api_function_call_end", kGeometryApi);
  return miNULLTAG;
}

miTag mi_api_function_append(miTag list, miTag function) {
  unavailable("mi_api_function_append", kGeometryApi);
  return miNULLTAG;
}

miTag mi_api_function_assign(char *name) {
  unavailable("mi_api_function_assign", kGeometryApi);
  return miNULLTAG;
}

miBoolean mi_compute_directional_irradiance(miColor *result, miState *state, const miScalar r, const miScalar g1, const miScalar g2) {
  unavailable("mi_compute_directional_irradiance", kRenderer);
  return miFALSE;
}

// These take their sample from mi_sample, which the renderer provides; the _x forms
// with an explicit sample are implemented (api_math.cpp).
void mi_reflection_dir_glossy(miVector *dir, miState *state, miScalar shiny) {
  unavailable("mi_reflection_dir_glossy", kRenderer);
}

void mi_reflection_dir_anisglossy(miVector *dir, miState *state, const miVector *u, const miVector *v, miScalar shiny_u, miScalar shiny_v) {
  unavailable("mi_reflection_dir_anisglossy", kRenderer);
}

void mi_reflection_dir_diffuse(miVector *dir, miState *state) {
  unavailable("mi_reflection_dir_diffuse", kRenderer);
}

miBoolean mi_transmission_dir_glossy(miVector *dir, miState *state, miScalar ior_in, miScalar ior_out, miScalar shiny) {
  unavailable("mi_transmission_dir_glossy", kRenderer);
  return miFALSE;
}

miBoolean mi_transmission_dir_anisglossy(miVector *dir, miState *state, miScalar ior_in, miScalar ior_out, const miVector *u, const miVector *v, miScalar shiny_u, miScalar shiny_v) {
  unavailable("mi_transmission_dir_anisglossy", kRenderer);
  return miFALSE;
}

void mi_transmission_dir_diffuse(miVector *dir, miState *state) {
  unavailable("mi_transmission_dir_diffuse", kRenderer);
}

void mi_scattering_dir_diffuse(miVector *dir, miState *state) {
  unavailable("mi_scattering_dir_diffuse", kRenderer);
}

void mi_scattering_dir_directional(miVector *dir, miState *state, miScalar directionality) {
  unavailable("mi_scattering_dir_directional", kRenderer);
}

}  // extern "C"
