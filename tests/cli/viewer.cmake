# subdisp-view (issue 7): unit tests of its window-free pieces (tests/view/),
# its one-line errors, and scripted runs under a private Xvfb whose
# screenshots are checked against headless renders (check_viewer.sh).
if(TARGET subdisp-view)
file(GLOB VIEW_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/view/test_*.cpp)
foreach(src ${VIEW_TESTS})
  get_filename_component(name ${src} NAME_WE)
  subdisp_gtest(view_${name} ${src})
  target_link_libraries(view_${name} PRIVATE subdisp_view_lib OpenMeshCore)
endforeach()

set(VIEW $<TARGET_FILE:subdisp-view>)
set(VIEW_SCENE ${SUBDISP_MODELS}/default_scene.json)
set(VOUT ${CMAKE_BINARY_DIR}/cli_out/view)

add_test(NAME view.help COMMAND ${EXPECT} 0 "--screenshot" -- ${VIEW} --help)
add_test(NAME view.missing_scene
         COMMAND ${EXPECT} 1 "^subdisp-view: .*nope\\.json: no such file$"
                 -- ${VIEW} --scene ${SUBDISP_TEST_DATA}/render/nope.json)
add_test(NAME view.bad_mesh
         COMMAND ${EXPECT} 1 "^subdisp-view: .*nan_coordinate\\.obj"
                 -- ${VIEW} --mesh ${SUBDISP_TEST_DATA}/bad/nan_coordinate.obj)
add_test(NAME view.bad_flag COMMAND ${EXPECT} 1 "^subdisp-view: .*--bogus.*\\(see --help\\)$" -- ${VIEW} --bogus)
# No display: the one line says so and points to the headless renderer.
add_test(NAME view.no_display
         COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY --unset=WAYLAND_DISPLAY
                 ${EXPECT} 1 "^subdisp-view: cannot open a window: .*DISPLAY.*subdisp render"
                 -- ${VIEW} --scene ${VIEW_SCENE} --size 64x36)

# Scripted flags without --frames: one line (the window stayed open, waiting).
add_test(NAME view.screenshot_needs_frames
         COMMAND ${EXPECT} 1 "^subdisp-view: --screenshot is for scripted mode: give --frames N too$"
                 -- ${VIEW} --scene ${VIEW_SCENE} --screenshot ${VOUT}/never.png)
find_program(XVFB_EXECUTABLE Xvfb)
if(XVFB_EXECUTABLE)
  add_test(NAME view.scripted_under_xvfb
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/with_xvfb.sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_viewer.sh
                   ${VIEW} ${SUBDISP_CLI} ${VIEW_SCENE} ${VOUT} ${SUBDISP_TEST_DATA} ${SUBDISP_MODELS})
  set_tests_properties(view.scripted_under_xvfb PROPERTIES TIMEOUT 600)
  # A --stats file that cannot be written: one line naming it, exit 1 (it
  # was exit 1 with nothing said).
  add_test(NAME view.stats_write_failure
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/with_xvfb.sh ${EXPECT} 1 "^subdisp-view: /dev/full: "
                   -- ${VIEW} --scene ${VIEW_SCENE} --size 64x36 --tolerance 8 --frames 1 --stats /dev/full)
  # The screenshot's format is checked before the mesh is read (it was found
  # after the last frame): the mesh here would be refused.
  add_test(NAME view.screenshot_format_before_work
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/with_xvfb.sh ${EXPECT} 1
                   "^subdisp-view: .*shot\\.xyz: no image writer for this extension$"
                   -- ${VIEW} --mesh ${SUBDISP_TEST_DATA}/bad/nan_coordinate.obj --size 64x36 --frames 1
                   --screenshot ${CMAKE_BINARY_DIR}/shot.xyz)
  # A scene's render.mode may be one of render's debug views: 'rates' is the
  # rate overlay here, the others show displaced with a warning (the viewer
  # refused a scene that render takes); an unknown one is an error naming
  # the scene file once (no doubled "subdisp-view: " without a scene).
  add_test(NAME view.scene_debug_modes
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/with_xvfb.sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_viewer_scene_modes.sh
                   ${VIEW} ${SUBDISP_MODELS} ${VOUT}/scene_modes)
  # Key taps shorter than a frame each count (xdotool, a burst of taps).
  add_test(NAME view.key_taps_within_a_frame
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/with_xvfb.sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_viewer_key_taps.sh
                   ${VIEW} ${SUBDISP_MODELS}/opensubdiv/catmark_torus.obj ${VOUT}/key_taps)
  # An idle window draws nothing (it redrew every 0.5 s: half a core).
  add_test(NAME view.idle_draws_nothing
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/with_xvfb.sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_viewer_idle.sh
                   ${VIEW} ${SUBDISP_MODELS}/opensubdiv/catmark_torus.obj ${VOUT}/idle)
  # The two interactive runs (xdotool, minutes of a private Xvfb) take turns:
  # in one CI run the second of two started together could not open its
  # display (":1"), once.
  set_tests_properties(view.key_taps_within_a_frame view.idle_draws_nothing PROPERTIES RESOURCE_LOCK interactive_xvfb)
  add_test(NAME view.outputs_same_file
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/with_xvfb.sh ${EXPECT} 1
                   "^subdisp-view: .*shot\\.png: --screenshot and --stats name the same file"
                   -- ${VIEW} --scene ${VIEW_SCENE} --size 64x36 --tolerance 8 --frames 1
                   --screenshot ${CMAKE_BINARY_DIR}/shot.png --stats ${CMAKE_BINARY_DIR}/shot.png)
endif()
endif()
