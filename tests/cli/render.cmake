# subdisp render, end to end and its error cases (exactly one stderr line,
# exit 1). Everything runs headless through EGL.
if(TARGET subdisp_render)
set(EXPECT ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh)
set(SCENE ${SUBDISP_MODELS}/default_scene.json)
set(CUBE ${SUBDISP_MODELS}/opensubdiv/catmark_cube.obj)
set(ROUT ${CMAKE_BINARY_DIR}/cli_out/render)

add_test(NAME cli.render_help COMMAND ${EXPECT} 0 "--parallax-steps" -- ${SUBDISP_CLI} render --help)
add_test(NAME cli.render_modes
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_render.sh ${SUBDISP_CLI} ${SCENE} ${ROUT})
add_test(NAME cli.silhouette_gpu
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_silhouette_gpu.sh ${SUBDISP_CLI} ${SCENE}
                 ${CMAKE_BINARY_DIR}/cli_out/silhouette_gpu)
set_tests_properties(cli.render_modes PROPERTIES TIMEOUT 600)

add_test(NAME cli.render_finite_and_checked_writes
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_render_finite.sh ${SUBDISP_CLI} ${CUBE} ${ROUT}/finite)

function(subdisp_render_error name regex)
  add_test(NAME cli.render_${name} COMMAND ${EXPECT} 1 "${regex}" -- ${ARGN})
endfunction()

subdisp_render_error(missing_texture "^subdisp: .*nope_albedo\\.png: no such file \\(material\\.albedo\\)$"
  ${SUBDISP_CLI} render --scene ${SUBDISP_TEST_DATA}/render/missing_texture.json --out ${ROUT}/x.png)
subdisp_render_error(missing_scene "^subdisp: .*nope\\.json: no such file"
  ${SUBDISP_CLI} render --scene ${SUBDISP_TEST_DATA}/render/nope.json --out ${ROUT}/x.png)
subdisp_render_error(parallax_without_height "parallax mode needs a height map"
  ${SUBDISP_CLI} render --mesh ${CUBE} --mode parallax --size 32x32 --out ${ROUT}/x.png)
subdisp_render_error(bad_mode "^subdisp: .*--mode.*bogus"
  ${SUBDISP_CLI} render --mesh ${CUBE} --mode bogus --out ${ROUT}/x.png)
subdisp_render_error(bad_size "^subdisp: --size 0x5 is empty"
  ${SUBDISP_CLI} render --mesh ${CUBE} --size 0x5 --out ${ROUT}/x.png)
subdisp_render_error(bad_out_ext "x\\.bmp: unknown picture format \\(use \\.png or \\.exr\\)"
  ${SUBDISP_CLI} render --mesh ${CUBE} --out ${ROUT}/x.bmp)
subdisp_render_error(bad_depth_ext "d\\.png: depth needs a float format"
  ${SUBDISP_CLI} render --mesh ${CUBE} --out ${ROUT}/x.png --depth ${ROUT}/d.png)
subdisp_render_error(outputs_same_file "same\\.png: --out and --mask name the same file"
  ${SUBDISP_CLI} render --mesh ${CUBE} --size 32x32 --out ${ROUT}/same.png --mask ${ROUT}/../render/same.png)
# A base rate whose mesh and GPU upload need more than the memory limit is
# refused before the work (the upload was not counted: --base-rate 4096 ran
# to 17 GB, then failed in the GL driver).
subdisp_render_error(base_rate_over_memory_limit
  "catmark_cube\\.obj: --base-rate 512 is too fine: about 1579014 vertices and 3145728 triangles need 0\\.41 GiB, more than the 0\\.3 GiB of memory allowed \\(lower --base-rate or raise --memory-limit\\)$"
  ${SUBDISP_CLI} render --scene ${SUBDISP_MODELS}/cube_plate.json --mode parallax --base-rate 512 --memory-limit 0.3
  --size 32x18 --out ${ROUT}/base_rate.png)
subdisp_render_error(no_out "^subdisp: .*--out.*required"
  ${SUBDISP_CLI} render --mesh ${CUBE})

# No GL: glvnd finds no EGL vendor library, as on a machine without EGL.
add_test(NAME cli.render_no_gl_context
         COMMAND ${CMAKE_COMMAND} -E env __EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent/egl_vendor.json
                 ${EXPECT} 1 "^subdisp: cannot create a headless OpenGL context: EGL: "
                 -- ${SUBDISP_CLI} render --mesh ${CUBE} --size 32x32 --out ${ROUT}/x.png)

# A shader that does not compile: a copy of shaders/ with surface.frag broken
# at a known line; the message names that file and line.
set(BROKEN ${CMAKE_BINARY_DIR}/cli_broken_shaders)
file(GLOB SHADER_FILES ${SUBDISP_SOURCE_DIR}/shaders/*)
file(MAKE_DIRECTORY ${BROKEN})
foreach(f ${SHADER_FILES})
  get_filename_component(n ${f} NAME)
  file(READ ${f} text)
  if(n STREQUAL "surface.frag")
    string(REGEX MATCHALL "\n" newlines "${text}")
    list(LENGTH newlines nlines)
    math(EXPR badline "${nlines} + 1")
    string(APPEND text "this is not glsl;\n")
  endif()
  file(WRITE ${BROKEN}/${n} "${text}")
endforeach()
add_test(NAME cli.render_shader_error
         COMMAND ${CMAKE_COMMAND} -E env SUBDISP_SHADER_DIR=${BROKEN}
                 ${EXPECT} 1 "^subdisp: .*cli_broken_shaders/surface\\.frag:${badline}: .*error"
                 -- ${SUBDISP_CLI} render --mesh ${CUBE} --size 32x32 --out ${ROUT}/x.png)

# The GLFW backend under a private Xvfb (skipped where Xvfb is missing).
find_program(XVFB_EXECUTABLE Xvfb)
if(XVFB_EXECUTABLE AND TARGET render_test_window)
  add_test(NAME render.window_under_xvfb
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/with_xvfb.sh $<TARGET_FILE:render_test_window>)
endif()
# A render in which the surface covers no pixel (the camera looks away)
# says so on stderr: it exits 0 (an empty view is a valid image).
add_test(NAME cli.render_empty_view_warns
         COMMAND ${EXPECT} 0 "^subdisp: warning: .*empty_view\\.png: the surface covers no pixel of the image; check the camera's position and direction$" --
         ${SUBDISP_CLI} render --mesh ${CUBE} --eye 0,0,5 --target 0,0,10 --size 64x36 --out ${ROUT}/empty_view.png)
add_test(NAME cli.silhouette_msaa_reported_as_rendered
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_silhouette_msaa.sh ${SUBDISP_CLI} ${SUBDISP_MODELS}/cube_plate.json
                 ${CMAKE_BINARY_DIR}/cli_out/silhouette_msaa)
set(ENV_INPUT_VIEWER none)  # (the viewer's --env-* part runs where it is built)
if(TARGET subdisp-view)
  set(ENV_INPUT_VIEWER $<TARGET_FILE:subdisp-view>)
endif()
add_test(NAME cli.output_is_an_environment_map
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/with_xvfb.sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_output_is_env_input.sh
                 ${SUBDISP_CLI} ${ENV_INPUT_VIEWER} ${SUBDISP_MODELS} ${CMAKE_BINARY_DIR}/cli_out/output_is_env)
add_test(NAME cli.silhouette_duplicate_method_once
         COMMAND ${EXPECT} 0 "^subdisp: warning: --methods names 'normal' more than once: it is compared once$"
                 -- ${SUBDISP_CLI} silhouette --scene ${SUBDISP_MODELS}/cube_plate.json --size 64x36 --views 1
                 --no-extra-views --methods normal,normal --reference-factor 2 --out ${CMAKE_BINARY_DIR}/cli_out/sil_dup)
# Flags the mode or backend does not use are said to be ignored.
add_test(NAME cli.render_unused_flags_warn
         COMMAND ${EXPECT} 0 "subdisp: warning: --base-rate applies to the undisplaced modes \\(parallax, normal, flat\\): ignored in displaced mode"
                 -- ${SUBDISP_CLI} render --mesh ${CUBE} --size 32x18 --base-rate 4 --out ${ROUT}/unused_flags.png)
add_test(NAME cli.silhouette_stale_pictures_named
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_silhouette_stale.sh ${SUBDISP_CLI} ${SUBDISP_MODELS}/cube_plate.json
                 ${CMAKE_BINARY_DIR}/cli_out/silhouette_stale)
# A view in which the surface covers no pixel has no silhouette to compare
# (every method scored an IoU of 1 against the empty reference).
subdisp_render_error(silhouette_empty_view "view 'camera': the surface covers no pixel of the image, so there is no silhouette to compare"
  ${SUBDISP_CLI} silhouette --scene ${SUBDISP_MODELS}/cube_plate.json --eye 0,0,5 --target 0,0,10 --size 64x36 --no-extra-views --methods normal
  --out ${ROUT}/empty_silhouette)
# A texture beyond the driver's largest says so (GL said GL_INVALID_VALUE).
add_test(NAME cli.render_texture_too_large
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_texture_too_large.py ${SUBDISP_CLI}
                 ${SUBDISP_MODELS}/opensubdiv/catmark_torus.obj ${ROUT}/too_large)
endif()
