#!/usr/bin/env bash
# Regenerates the viewer pictures of docs/viewer.md with the scripted mode of
# subdisp-view under a private Xvfb (tests/cli/with_xvfb.sh):
#  viewer.png        the panel and HUD, displaced with the edge-rate curves;
#  viewer_split.png  split view, displaced | POM, same camera;
#  viewer_frozen.png LOD frozen at a close-up camera, then the view pulled
#                    back: the dicing frustum, culled patches tinted, the
#                    patches' edges coloured by rate.
#   docs/images/make_viewer_images.sh [build-dir]
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
view=${1:-$root/build}/src/apps/subdisp-view/subdisp-view
scene=$root/models/default_scene.json
xvfb=$root/tests/cli/with_xvfb.sh
"$xvfb" "$view" --scene "$scene" --size 1280x720 --msaa 4 --overlay edges --eye -0.2,0.75,3.0 --target -0.75,0,0 \
  --frames 2 --screenshot "$root/docs/images/viewer.png"
"$xvfb" "$view" --scene "$scene" --size 1280x720 --msaa 4 --compare split --eye 0.3,1.3,4.4 --target 0,-0.1,0 \
  --frames 2 --no-panel --screenshot "$root/docs/images/viewer_split.png"
"$xvfb" "$view" --scene "$scene" --size 1280x720 --msaa 4 --tolerance 2 --eye 0.3,0.5,1.3 --target 0.6,0,0.2 \
  --freeze --overlay culled,edges --frames 8 --orbit 6 --zoom 1.15 --sync --no-panel \
  --screenshot "$root/docs/images/viewer_frozen.png"
echo "wrote docs/images/viewer.png viewer_split.png viewer_frozen.png"
