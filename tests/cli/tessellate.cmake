# subdisp tessellate, end to end, and every bad-input class of the reader.

subdisp_cli_error(missing_file "^subdisp: .*nope\\.obj: (cannot open file|no such file)" ${SUBDISP_CLI} tessellate --mesh ${BAD}/nope.obj)
subdisp_cli_error(unparsable_number "unparsable_number\\.obj:3: unparsable number 'abc'" ${SUBDISP_CLI} tessellate --mesh ${BAD}/unparsable_number.obj)
subdisp_cli_error(index_out_of_range "index_out_of_range\\.obj:4: vertex index 4 out of range" ${SUBDISP_CLI} tessellate --mesh ${BAD}/index_out_of_range.obj)
subdisp_cli_error(nan_coordinate "nan_coordinate\\.obj:2: vertex coordinate is not finite" ${SUBDISP_CLI} tessellate --mesh ${BAD}/nan_coordinate.obj)
subdisp_cli_error(inf_coordinate "inf_coordinate\\.obj:3: vertex coordinate is not finite" ${SUBDISP_CLI} tessellate --mesh ${BAD}/inf_coordinate.obj)
subdisp_cli_error(empty_mesh "empty\\.obj: empty mesh" ${SUBDISP_CLI} tessellate --mesh ${BAD}/empty.obj)
subdisp_cli_error(no_faces "no_faces\\.obj: mesh has no faces" ${SUBDISP_CLI} tessellate --mesh ${BAD}/no_faces.obj)
subdisp_cli_error(two_vertex_face "two_vertex_face\\.obj:5: face has 2 vertices" ${SUBDISP_CLI} tessellate --mesh ${BAD}/two_vertex_face.obj)
subdisp_cli_error(index_zero "index_zero\\.obj:4: vertex index 0 is invalid" ${SUBDISP_CLI} tessellate --mesh ${BAD}/index_zero.obj)
subdisp_cli_error(relative_before_first "relative_before_first\\.obj:4: relative vertex index -4" ${SUBDISP_CLI} tessellate --mesh ${BAD}/relative_before_first.obj)
subdisp_cli_error(uv_out_of_range "uv_out_of_range\\.obj:5: texture coordinate index 2 out of range" ${SUBDISP_CLI} tessellate --mesh ${BAD}/uv_out_of_range.obj)
subdisp_cli_error(mixed_uv "mixed_uv\\.obj:7: face has no texture coordinates but earlier faces have them" ${SUBDISP_CLI} tessellate --mesh ${BAD}/mixed_uv.obj)
subdisp_cli_error(tag_out_of_range "tag_out_of_range\\.obj:5: tag vertex index 7 out of range" ${SUBDISP_CLI} tessellate --mesh ${BAD}/tag_out_of_range.obj)
subdisp_cli_error(bad_tag_counts "bad_tag_counts\\.obj:5: tag 'crease' needs argument counts" ${SUBDISP_CLI} tessellate --mesh ${BAD}/bad_tag_counts.obj)
subdisp_cli_error(truncated_ply "truncated\\.ply: truncated: header declares 4 vertices and 2 faces but the file has 4 and 1$" ${SUBDISP_CLI} tessellate --mesh ${BAD}/truncated.ply)
subdisp_cli_error(off_index_out_of_range "index_out_of_range\\.off:8: vertex index 9 out of range \\(4 vertices\\)$" ${SUBDISP_CLI} tessellate --mesh ${BAD}/index_out_of_range.off)
# PLY and OFF are checked before OpenMesh reads them (it trusts the header's
# counts, stops silently at a face line with extra or missing values, and
# reads "abc" as 0): no face dropped or changed without an error.
subdisp_cli_error(ply_face_extra_values "face_extra_values\\.ply:14: face declares 4 vertices but the line has 3 more values$" ${SUBDISP_CLI} tessellate --mesh ${BAD}/face_extra_values.ply)
subdisp_cli_error(ply_more_faces "more_faces_than_declared\\.ply:15: data after the 4 vertices and 1 faces the header declares$" ${SUBDISP_CLI} tessellate --mesh ${BAD}/more_faces_than_declared.ply)
subdisp_cli_error(ply_face_short "face_short\\.ply:14: face declares 5 vertices but lists 4$" ${SUBDISP_CLI} tessellate --mesh ${BAD}/face_short.ply)
subdisp_cli_error(ply_unparsable_number "unparsable_number\\.ply:12: unparsable number 'abc'$" ${SUBDISP_CLI} tessellate --mesh ${BAD}/unparsable_number.ply)
subdisp_cli_error(off_huge_vertex_count "huge_vertex_count\\.off: truncated: header declares 2000000000 vertices and 1 faces but the file has 5 and 0$" ${SUBDISP_CLI} tessellate --mesh ${BAD}/huge_vertex_count.off)
subdisp_cli_error(ply_binary_face_count_negative "binary_face_count_negative\\.ply: face 0 declares -1 vertices$" ${SUBDISP_CLI} tessellate --mesh ${BAD}/binary_face_count_negative.ply)
subdisp_cli_error(ply_binary_face_count_huge "binary_face_count_huge\\.ply: face 0 declares 2000000000 vertices, more than the file's 235 bytes can hold$" ${SUBDISP_CLI} tessellate --mesh ${BAD}/binary_face_count_huge.ply)
subdisp_cli_error(ply_binary_huge_count "binary_huge_vertex_count\\.ply: header declares 2000000000 vertices and 1 faces, more than the file's 243 bytes can hold$" ${SUBDISP_CLI} tessellate --mesh ${BAD}/binary_huge_vertex_count.ply)
subdisp_cli_error(off_binary "binary\\.off:1: binary OFF is not supported" ${SUBDISP_CLI} tessellate --mesh ${BAD}/binary.off)
subdisp_cli_error(unknown_format "x\\.stl: unknown mesh format .\\.stl. \\(expected \\.obj, \\.ply or \\.off\\)$" ${SUBDISP_CLI} tessellate --mesh ${BAD}/x.stl)
subdisp_cli_error(wrong_flag "^subdisp: .*--frobnicate" ${SUBDISP_CLI} tessellate --mesh ${SUBDISP_MODELS}/opensubdiv/catmark_cube.obj --frobnicate)
# Two outputs, or an output and an input, that name one file: refused before
# any work (the second write replaced the first, and the run said it had
# written both). The input is a copy, in case the check ever fails.
subdisp_cli_error(outputs_same_file "same_out\\.ply: --out and --stats name the same file" ${SUBDISP_CLI} tessellate
                  --mesh ${SUBDISP_MODELS}/opensubdiv/catmark_cube.obj --uniform 1 --out ${CMAKE_BINARY_DIR}/same_out.ply
                  --stats ${CMAKE_BINARY_DIR}/./same_out.ply)
configure_file(${SUBDISP_MODELS}/opensubdiv/catmark_cube.obj ${CMAKE_BINARY_DIR}/out_is_input.obj COPYONLY)
subdisp_cli_error(output_is_input "out_is_input\\.obj: --out is the mesh: writing it would replace the input" ${SUBDISP_CLI}
                  tessellate --mesh ${CMAKE_BINARY_DIR}/out_is_input.obj --uniform 1 --out ${CMAKE_BINARY_DIR}/out_is_input.obj)
subdisp_cli_error(bad_output_ext "x\\.stl: unknown output format" ${SUBDISP_CLI} tessellate --mesh ${SUBDISP_MODELS}/opensubdiv/catmark_cube.obj --out ${CMAKE_BINARY_DIR}/x.stl)

add_test(NAME cli.help COMMAND ${EXPECT} 0 "--uniform" -- ${SUBDISP_CLI} tessellate --help)
add_test(NAME cli.top_help COMMAND ${EXPECT} 0 "tessellate" -- ${SUBDISP_CLI} --help)

# Must show (issue 2): uniform 3 on a closed model -> watertight, 0 boundary
# edges, finite; the JSON is checked by a script so the test can fail.
add_test(NAME cli.tessellate_closed_uniform3
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_tessellate.sh ${SUBDISP_CLI}
                 ${SUBDISP_MODELS}/spot/spot_control_mesh.obj ${CMAKE_BINARY_DIR}/cli_out)

# Input that is not a regular file, settings past what a mesh can index or
# memory can hold, and floating-point flags that are not finite numbers (CLI11's
# own range checks let NaN through): one line and exit code 1, never a signal.
subdisp_cli_error(scene_is_directory "^subdisp: .*: is a directory, not a file$" ${SUBDISP_CLI} tessellate --scene ${BAD})
subdisp_cli_error(mesh_is_directory "^subdisp: .*bad: is a directory, not a file$" ${SUBDISP_CLI} tessellate --mesh ${BAD})
subdisp_cli_error(mesh_is_device "^subdisp: /dev/null: is not a regular file$" ${SUBDISP_CLI} tessellate --mesh /dev/null)
subdisp_cli_error(height_is_directory "^subdisp: .*bad: is a directory, not a file$"
                  ${SUBDISP_CLI} tessellate --mesh ${SUBDISP_MODELS}/opensubdiv/catmark_cube.obj --height ${BAD} --height-scale 0.1)
subdisp_cli_error(too_large_to_index
                  "^subdisp: .*catmark_car\\.obj: tessellation too large: about 1654734375 vertices and 3303014400 triangles, more than the 2147483647"
                  ${SUBDISP_CLI} tessellate --mesh ${SUBDISP_MODELS}/opensubdiv/catmark_car.obj --uniform 10 --no-measure)
if(NOT SUBDISP_SANITIZE)  # ASan reserves terabytes of address space: no ulimit -v under it
  subdisp_cli_error(out_of_memory "^subdisp: .*catmark_car\\.obj: out of memory"
                    /bin/sh -c "ulimit -v 3000000 && exec \"$0\" tessellate --mesh \"$1\" --uniform 8 --no-measure"
                    ${SUBDISP_CLI} ${SUBDISP_MODELS}/opensubdiv/catmark_car.obj)
endif()
foreach(flag_value "tolerance;nan" "tolerance;-1" "silhouette-factor;nan" "height-scale;inf" "uv-scale;nan,1" "fov;nan")
  list(GET flag_value 0 flag)
  list(GET flag_value 1 value)
  string(REPLACE "," "_" tname "${flag}_${value}")
  subdisp_cli_error(flag_${tname} "^subdisp: --${flag}: .*(is not a finite number|is not > 0)"
                    ${SUBDISP_CLI} tessellate --mesh ${SUBDISP_MODELS}/opensubdiv/catmark_cube.obj --${flag} ${value})
endforeach()

# Scene fields within the ranges of their flags, integers read in 64 bits
# (4294967297 is not 1), shading inputs far inside the float range.
subdisp_cli_error(scene_light_1e39 "scene_light_1e39\\.json: 'light\\.intensity' is 1e\\+39, outside \\[0, 10000\\]"
                  ${SUBDISP_CLI} tessellate --scene ${BAD}/scene_light_1e39.json)
subdisp_cli_error(scene_size_overflow "scene_size_overflow\\.json: 'render\\.size\\.width' is 4294967297, outside \\[1, 16384\\]"
                  ${SUBDISP_CLI} tessellate --scene ${BAD}/scene_size_overflow.json)
subdisp_cli_error(scene_max_rate_0 "scene_max_rate_0\\.json: 'render\\.max_rate' is 0, outside \\[1, 4096\\]"
                  ${SUBDISP_CLI} tessellate --scene ${BAD}/scene_max_rate_0.json)
# A 370-byte PNG that declares 30000 x 30000 texels (10.8 GB decoded): refused from its header.
subdisp_cli_error(height_huge_dimensions "huge_dimensions\\.png: image is too large \\(30000x30000, 1 channels"
                  ${SUBDISP_CLI} tessellate --mesh ${SUBDISP_MODELS}/opensubdiv/catmark_cube.obj
                  --height ${BAD}/huge_dimensions.png --height-scale 0.1)
# A JPEG cut short: libjpeg fills the rest with grey and OIIO's read
# succeeds, keeping the message; it was used as a height map silently.
subdisp_cli_error(height_truncated_jpeg "truncated\\.jpg: cannot decode image: JPEG error: Premature end of JPEG file$"
                  ${SUBDISP_CLI} tessellate --mesh ${SUBDISP_MODELS}/opensubdiv/catmark_torus.obj
                  --height ${BAD}/truncated.jpg --height-scale 0.1)
# Settings of the adaptive rule given with --uniform are said to be ignored.
add_test(NAME cli.uniform_ignores_rule_flags
         COMMAND ${EXPECT} 0 "subdisp: warning: --cull applies to the adaptive rule: ignored with --uniform"
                 -- ${SUBDISP_CLI} tessellate --mesh ${SUBDISP_MODELS}/opensubdiv/catmark_cube.obj --uniform 1 --cull drop --no-measure)
# Finite but huge coordinates would overflow the surface's derivatives to Inf.
subdisp_cli_error(huge_coordinate "huge_coordinate\\.obj:3: vertex coordinate 1e308 is beyond \\+-1e30$"
                  ${SUBDISP_CLI} tessellate --mesh ${BAD}/huge_coordinate.obj --uniform 1)
subdisp_cli_error(all_holes "all_holes\\.obj: no face has a limit surface" ${SUBDISP_CLI} tessellate --mesh ${BAD}/all_holes.obj --uniform 1)
subdisp_cli_error(scene_empty_mesh "scene_empty_mesh\\.json: no mesh: the scene's 'mesh' is empty" ${SUBDISP_CLI} tessellate --scene ${BAD}/scene_empty_mesh.json)
# --size sides beyond int: out of range, not wrapped around (sscanf's %d
# made 4294967456 into 160).
subdisp_cli_error(size_wraps "--size 4294967456x90 exceeds 16384$"
                  ${SUBDISP_CLI} tessellate --mesh ${SUBDISP_MODELS}/opensubdiv/catmark_cube.obj --size 4294967456x90)
subdisp_cli_error(size_beyond_long_long "--size 99999999999999999999x9 exceeds 16384$"
                  ${SUBDISP_CLI} tessellate --mesh ${SUBDISP_MODELS}/opensubdiv/catmark_cube.obj --size 99999999999999999999x9)
# A field of view out of range names the scene file (or the flag), in %g
# (std::to_string printed 1e300 as 301 digits).
subdisp_cli_error(scene_fov_huge "scene_fov_huge\\.json: 'camera\\.fov' is 1e\\+300, outside \\(0, 180\\) degrees$"
                  ${SUBDISP_CLI} tessellate --scene ${BAD}/scene_fov_huge.json)
subdisp_cli_error(fov_huge "^subdisp: --fov 1e\\+30 is outside \\(0, 180\\) degrees$"
                  ${SUBDISP_CLI} tessellate --mesh ${SUBDISP_MODELS}/opensubdiv/catmark_cube.obj --fov 1e30)
subdisp_cli_error(scene_light_direction_zero "scene_light_direction_zero\\.json: 'light\\.direction' is zero \\(it points toward the light\\)$"
                  ${SUBDISP_CLI} tessellate --scene ${BAD}/scene_light_direction_zero.json)
# More --threads than the machine runs at once: as many as it does, quietly
# (TBB printed a two-line warning to stderr for each arena).
add_test(NAME cli.threads_beyond_cores_quiet
         COMMAND sh -c "err=$(\"$0\" tessellate --mesh \"$1\" --threads 64 --stats \"$2\" 2>&1 >/dev/null) && [ -z \"$err\" ] || { echo \"stderr: $err\"; exit 1; }"
                 ${SUBDISP_CLI} ${SUBDISP_MODELS}/opensubdiv/catmark_cube.obj ${CMAKE_BINARY_DIR}/threads64.json)
# An output path given as "" is an error (it wrote nothing, silently).
# (add_test directly: a function's ARGN drops empty arguments.)
add_test(NAME cli.out_empty COMMAND ${EXPECT} 1 "^subdisp: --out: the path is empty \\(see --help\\)$" --
         ${SUBDISP_CLI} tessellate --mesh ${SUBDISP_MODELS}/opensubdiv/catmark_cube.obj --out "")
add_test(NAME cli.stats_empty COMMAND ${EXPECT} 1 "^subdisp: --stats: the path is empty \\(see --help\\)$" --
         ${SUBDISP_CLI} tessellate --mesh ${SUBDISP_MODELS}/opensubdiv/catmark_cube.obj --stats "")
# Past --memory-limit the adaptive rule stops refining, with a warning and
# "memory_limited" in the stats, instead of being killed by the kernel.
add_test(NAME cli.memory_limit_stops_refinement
         COMMAND ${EXPECT} 0 "^subdisp: warning: refinement stopped at [0-9]+ vertices, short of the 1 px tolerance \\(max error [0-9.e+]+ px\\): its next pass's about [0-9]+ vertices and [0-9]+ triangles need [0-9.]+ GiB, more than the 0\\.25 GiB of memory allowed" --
         ${SUBDISP_CLI} tessellate --scene ${SUBDISP_MODELS}/default_scene.json --height-scale 1 --memory-limit 0.25)
subdisp_cli_error(memory_limit_range "--memory-limit"
                  ${SUBDISP_CLI} tessellate --mesh ${SUBDISP_MODELS}/opensubdiv/catmark_cube.obj --memory-limit 0)
# An empty --height (or --mesh, --scene) is an error, not no displacement;
# a height scale without a height map is said to displace nothing.
add_test(NAME cli.height_empty COMMAND ${EXPECT} 1 "^subdisp: --height: the path is empty \\(see --help\\)$" --
         ${SUBDISP_CLI} tessellate --mesh ${SUBDISP_MODELS}/opensubdiv/catmark_cube.obj --height "")
add_test(NAME cli.height_scale_without_map_warns
         COMMAND ${EXPECT} 0 "^subdisp: warning: height scale 0\\.1 without a height map \\(--height, or the scene's height\\.map\\) displaces nothing$" --
         ${SUBDISP_CLI} tessellate --mesh ${SUBDISP_MODELS}/opensubdiv/catmark_cube.obj --height-scale 0.1 --uniform 1)

# OpenImageIO is a module opened at the first image read (image_codec.h): not
# loaded by a run without images, loaded by one with a height map; where it
# cannot load, an image read is one error line naming the image.
add_test(NAME cli.image_module_loaded_only_for_images
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_image_module.sh ${SUBDISP_CLI} ${SUBDISP_MODELS}
                 ${CMAKE_BINARY_DIR}/cli_out $<TARGET_FILE:subdisp_image>)
# A module of another version, or of this version built from other sources
# (a stale copy beside a newer executable), is refused, never called.
subdisp_cli_error(image_module_other_version
                  "^subdisp: .*Rocks011_1K-JPG_Displacement\\.jpg: cannot read image: the image module \\(OpenImageIO\\) did not load: .*libfake_image_module_version\\.so: a module of version [0-9]+, this program needs [0-9]+ \\(rebuild it\\) \\(SUBDISP_IMAGE_MODULE\\)$"
                  /usr/bin/env SUBDISP_IMAGE_MODULE=$<TARGET_FILE:fake_image_module_version> ${SUBDISP_CLI} tessellate --scene ${SUBDISP_MODELS}/default_scene.json --no-measure)
subdisp_cli_error(image_module_other_sources
                  "^subdisp: .*Rocks011_1K-JPG_Displacement\\.jpg: cannot read image: the image module \\(OpenImageIO\\) did not load: .*libfake_image_module_abi\\.so: a module built from other sources \\(rebuild it\\) \\(SUBDISP_IMAGE_MODULE\\)$"
                  /usr/bin/env SUBDISP_IMAGE_MODULE=$<TARGET_FILE:fake_image_module_abi> ${SUBDISP_CLI} tessellate --scene ${SUBDISP_MODELS}/default_scene.json --no-measure)
subdisp_cli_error(image_module_missing
                  "^subdisp: .*Rocks011_1K-JPG_Displacement\\.jpg: cannot read image: the image module \\(OpenImageIO\\) did not load: .*nonexistent/libsubdisp_image\\.so.* \\(SUBDISP_IMAGE_MODULE\\)$"
                  /usr/bin/env SUBDISP_IMAGE_MODULE=/nonexistent/libsubdisp_image.so ${SUBDISP_CLI} tessellate --scene ${SUBDISP_MODELS}/default_scene.json --no-measure)
# A camera that sees none of the surface: its 0 px errors are said to be
# vacuous (they read as a perfect result, with nothing said).
add_test(NAME cli.nothing_in_view_warns
         COMMAND ${EXPECT} 0 "^subdisp: warning: the camera sees none of the surface \\([0-9]+ faces off screen, 0 facing away\\): there is nothing to measure"
                 -- ${SUBDISP_CLI} tessellate --mesh ${SUBDISP_MODELS}/opensubdiv/catmark_cube.obj --eye 0 0 3
                 --target 0 0 6 --size 160x90)
# A model too small for double's squared thresholds and float positions.
subdisp_cli_error(tiny_extent "tiny_extent\\.obj: the mesh is 1\\.41421e-22 across \\(its bounding box's diagonal\\), below the 1e-20 subdisp evaluates and draws \\(scale it up\\)$"
                  ${SUBDISP_CLI} tessellate --mesh ${BAD}/tiny_extent.obj)
# Over the memory limit at the rule's first rates: the hint names the limit
# (it said "lower the rates", which the user does not set).
subdisp_cli_error(memory_limit_first_rates "catmark_torus\\.obj: tessellation too large: about [0-9]+ vertices and [0-9]+ triangles need [0-9.]+ GiB, more than the 0\\.001 GiB of memory allowed \\(raise --memory-limit, or use a coarser --tolerance, --uniform level or --max-rate\\)$"
                  ${SUBDISP_CLI} tessellate --scene ${SUBDISP_MODELS}/default_scene.json --memory-limit 0.001)
# The output format is checked before the work: the tessellation here would
# be refused by the memory limit (it ran first, 10 s on the default scene).
subdisp_cli_error(out_format_before_work "x\\.stl: unknown output format '\\.stl' \\(expected \\.ply or \\.obj\\)$"
                  ${SUBDISP_CLI} tessellate --mesh ${SUBDISP_MODELS}/opensubdiv/catmark_cube.obj --uniform 10
                  --memory-limit 0.001 --out ${CMAKE_BINARY_DIR}/cli_out/x.stl)
# Texture coordinates far from 0: moved back by whole periods where every
# map repeats, refused where the texel lookups would saturate, a warning
# where float UVs band on the GPU.
add_test(NAME cli.uv_far_offset_same_tessellation
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_uv_far_offset.sh ${SUBDISP_CLI} ${SUBDISP_TEST_DATA}
                 ${CMAKE_BINARY_DIR}/cli_out/uv_far_offset)
subdisp_cli_error(uv_scale_too_large "scale_too_large\\.json: texture coordinates reach 200000 \\(after the uv_transform\\), beyond the 100000 that texel lookups resolve \\(lower the uv_transform's scale\\)$"
                  ${SUBDISP_CLI} tessellate --scene ${SUBDISP_TEST_DATA}/uv/scale_too_large.json --size 64x36 --no-measure)
subdisp_cli_error(uv_clamped_far_offset "clamped_far_offset\\.json: texture coordinates reach 1e\\+06 \\(after the uv_transform\\), beyond the 100000 that texel lookups resolve \\(a clamped height map: lower the offset or the scale\\)$"
                  ${SUBDISP_CLI} tessellate --scene ${SUBDISP_TEST_DATA}/uv/clamped_far_offset.json --size 64x36 --no-measure)
add_test(NAME cli.uv_banding_warns
         COMMAND ${EXPECT} 0 "^subdisp: warning: .*banding_scale\\.json: texture coordinates reach 8000 \\(after the uv_transform\\): beyond 4096 the GPU's float texture coordinates band the textures$"
                 -- ${SUBDISP_CLI} tessellate --scene ${SUBDISP_TEST_DATA}/uv/banding_scale.json --size 64x36 --no-measure)
# Everything dropped: the summary says the mesh is empty, not "watertight".
add_test(NAME cli.all_dropped_is_empty
         COMMAND ${EXPECT} 0 ": adaptive, 0 vertices, 0 triangles, 0 boundary edges \\(empty\\),"
                 -- ${SUBDISP_CLI} tessellate --mesh ${SUBDISP_MODELS}/opensubdiv/catmark_cube.obj --cull drop
                 --eye 0,0,-3 --target 0,0,-10 --size 160x90)
# ... and so does the JSON: an empty mesh is not "watertight" (it said true).
add_test(NAME cli.all_dropped_json_not_watertight
         COMMAND ${EXPECT} 0 "\"watertight\": false"
                 -- ${SUBDISP_CLI} tessellate --mesh ${SUBDISP_MODELS}/opensubdiv/catmark_cube.obj --cull drop
                 --eye 0,0,-3 --target 0,0,-10 --size 160x90 --no-measure --stats /dev/stdout)
# A misspelt render.mode is refused by every command (only render did).
subdisp_cli_error(scene_render_mode_bogus "scene_render_mode_bogus\\.json: 'render\\.mode' is 'bogus'; it must be displaced, parallax, normal, flat or a debug view \\(normals, tangents, uv, rates\\)$"
                  ${SUBDISP_CLI} tessellate --scene ${BAD}/scene_render_mode_bogus.json)
# The same with --uniform (no rule culls: no measured point in the image).
add_test(NAME cli.nothing_in_view_warns_uniform
         COMMAND ${EXPECT} 0 "^subdisp: warning: the camera sees none of the surface \\(no measured point lands in the image\\): its errors of 0 px say nothing; check the camera$"
                 -- ${SUBDISP_CLI} tessellate --mesh ${SUBDISP_MODELS}/opensubdiv/catmark_cube.obj --uniform 3 --eye 0 0 -3
                 --target 0 0 -10 --size 160x90)
# A degenerate --fov is the flag's fault, not the scene file's.
subdisp_cli_error(fov_degenerate_flag "^subdisp: --fov 179\\.99 is degenerate \\(use 0\\.001\\.\\.179 degrees\\)$"
                  ${SUBDISP_CLI} tessellate --scene ${SUBDISP_MODELS}/default_scene.json --fov 179.99)
# An output that cannot be written is refused before the work (it was found
# after the tessellation and its measurement).
subdisp_cli_error(stats_in_missing_directory "s\\.json: --stats: no such directory .*no_such_dir$"
                  ${SUBDISP_CLI} tessellate --mesh ${SUBDISP_MODELS}/opensubdiv/catmark_cube.obj --uniform 1
                  --stats ${CMAKE_BINARY_DIR}/no_such_dir/s.json)
subdisp_cli_error(out_is_a_directory "--out is a directory$"
                  ${SUBDISP_CLI} tessellate --mesh ${SUBDISP_MODELS}/opensubdiv/catmark_cube.obj --uniform 1 --out ${CMAKE_BINARY_DIR})
