// Geometry shaders: mental ray calls the shader of an instance that has `geometry` instead of
// an item while it prepares the scene for a render; what the shader makes through the
// mi_api_* calls (plugins/geometry_edit.h) becomes what the instance instances.
#pragma once

#include <string>

#include "base/messages.h"
#include "db/database.h"
#include "plugins/shader_host.h"
#include "shader.h"

namespace sandray {

class SandboxedCallHandler;

// Runs the geometry shaders of the instances reachable from `root` and records each one's
// result in the database (db::GeometryResult), named under "<instance>::geometry::". A
// shader runs again only when its instance changed since it last ran; what it made then is
// deleted first. `camera` and `options` fill the state the shaders see (may be null). A
// shader of a sandboxed library runs in a sandbox worker through `sandboxed` (refused when
// null), which sends back what it made. False after reporting a shader that cannot run.
bool runGeometryShaders(db::Database& db, plugins::ShaderHost& shaders, const db::StoredElement& root,
                        miCamera* camera, miOptions* options, SandboxedCallHandler* sandboxed, Messages& messages);

// Runs the geometry shader of `instance` in this process, now: the elements it makes are
// defined under its scope; `made` gets their names and the result group (null when none).
// What a sandbox worker does for runGeometryShaders. False when the shader cannot be bound.
bool runGeometryShaderHere(db::Database& db, plugins::ShaderHost& shaders, db::Tag instance, miCamera* camera,
                           miOptions* options, Messages& messages, db::GeometryResult& made);

// The scope of the names an instance's geometry shader defines.
inline std::string geometryScope(const std::string& instance) { return instance + "::geometry::"; }

}  // namespace sandray
