#!/usr/bin/env bash
# The base texture and colour shaders on sandray-shade's grid (texture coordinate (u, v) at
# each cell's centre, the normal facing the eye), each against its formula written here.
#   tests/base_shade_test.sh path/to/sandray-shade path/to/base.so/folder path/to/base.mi/folder
set -euo pipefail
shade=$1
library=$2
declarations=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat > "$work/scene.mi" <<'MI'
link "base.so"
$include "base.mi"
shader "uv" "mib_texture_vector" ("select" 0)
shader "uv3" "mib_texture_remap" ("input" = "uv", "repeat" 3 3 1)
shader "checker" "mib_texture_checkerboard" ("coord" = "uv3", "xsize" 0.4, "ysize" 0.6, "zsize" 0.5,
    "color000" 0 0 0 1, "color010" 0 1 0 1, "color100" 1 0 0 1, "color110" 1 1 0 1)
shader "dots" "mib_texture_polkadot" ("coord" = "uv3", "radius" 0.3, "fgcolor" 1 1 1 1, "bgcolor" 0 0 0 0)
shader "intensity" "mib_color_intensity" ("input" = "checker", "factor" 0.5)
shader "average" "mib_color_average" ("input" = "checker", "factor" 3)
shader "front" "mib_twosided" ("front" = "checker", "back" 0 0 1 1)
MI
run() { "$shade" -L "$library" -I "$declarations" -res 30 30 "$work/scene.mi" "$1" | tail -n +2; }
# Compares a shader's grid with an awk formula of u and v that prints r g b a.
check() {
  local name=$1 formula=$2
  run "$name" | awk -F, -v name="$name" "
    function frac(x) { return x - int(x) + (x < 0 && x != int(x) ? 1 : 0) }
    { u = \$3; v = \$4; $formula
      got[0] = \$5; got[1] = \$6; got[2] = \$7; got[3] = \$8
      for (k = 0; k < 4; ++k) if (got[k] - want[k] > 1e-5 || want[k] - got[k] > 1e-5) {
        printf \"%s at u=%s v=%s channel %d: %s, expected %s\\n\", name, u, v, k, got[k], want[k]; bad = 1 } }
    END { exit bad }"
}
# Three repetitions of the unit square, then the checkerboard's own cut at 0.4 (x) and 0.6 (y).
checker='x = frac(3 * u) >= 0.4; y = frac(3 * v) >= 0.6; want[0] = x; want[1] = y; want[2] = 0; want[3] = 1;'
check checker "$checker"
check dots 'du = frac(3 * u) - 0.5; dv = frac(3 * v) - 0.5; inside = du * du + dv * dv < 0.09; want[0] = inside; want[1] = inside; want[2] = inside; want[3] = inside;'
check intensity "$checker"' i = 0.5 * (0.299 * x + 0.587 * y); want[0] = i; want[1] = i; want[2] = i; want[3] = i;'
check average "$checker"' a = x + y; want[0] = a; want[1] = a; want[2] = a; want[3] = a;'
check front "$checker"
echo "base shade test passed"
