# subdisp accuracy, the small configuration: runs every method end to end,
# then checks the CSV independently (columns, methods, finite values, the
# adaptive run meeting its tolerance).
add_test(NAME cli.accuracy_quick
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_accuracy.sh ${SUBDISP_CLI}
                 ${SUBDISP_SOURCE_DIR}/benchmarks/quick_suite.json ${CMAKE_BINARY_DIR}/cli_accuracy)
set_tests_properties(cli.accuracy_quick PROPERTIES TIMEOUT 600)
subdisp_cli_error(accuracy_no_input "accuracy: give --suite FILE or --scene FILE" ${SUBDISP_CLI} accuracy)
subdisp_cli_error(accuracy_suite_with_camera_flag "--eye cannot be combined with --suite: the suite names its scenes"
                  ${SUBDISP_CLI} accuracy --suite ${SUBDISP_SOURCE_DIR}/benchmarks/quick_suite.json --eye 0 0 5 --target 0 0 0)
subdisp_cli_error(accuracy_suite_with_scene "--scene cannot be combined with --suite"
                  ${SUBDISP_CLI} accuracy --suite ${SUBDISP_SOURCE_DIR}/benchmarks/quick_suite.json --scene ${SUBDISP_MODELS}/cube_plate.json)
subdisp_cli_error(accuracy_missing_suite "nope\\.json: no such file" ${SUBDISP_CLI} accuracy --suite ${SUBDISP_TEST_DATA}/nope.json)

# A bad suite file (tests/data/bad/suite_NAME.json) is one line naming it,
# exit code 1 (the test is cli.accuracy_suite_NAME).
function(subdisp_suite_error name regex)
  subdisp_cli_error(accuracy_suite_${name} "suite_${name}\\.json: ${regex}"
                    ${SUBDISP_CLI} accuracy --suite ${BAD}/suite_${name}.json)
endfunction()
# By its types: a wrong type or an unknown key (a misspelt "eyes" would
# silently give the default camera).
subdisp_suite_error(fov_string "'scenes\\[0\\]\\.views\\[0\\]\\.fov' must be a number")
subdisp_suite_error(unknown_key "unknown key 'scenes\\[0\\]\\.views\\[0\\]\\.eyes'")
subdisp_suite_error(view_number "'scenes\\[0\\]\\.views\\[0\\]' must be an object")
# Every view's camera is checked before any work (a degenerate one was
# found minutes in, when the suite reached it, and blamed on the scene file).
subdisp_suite_error(second_view_degenerate
  "scenes\\[1\\]\\.views\\[1\\] \\('wide'\\): camera: field of view 179\\.5 is degenerate \\(use 0\\.001\\.\\.179 degrees\\)$")
subdisp_suite_error(eye_is_target "scenes\\[0\\]\\.views\\[1\\] \\('inside'\\): camera: eye \\(1,2,3\\) and target \\(1,2,3\\) coincide$")
# Names that would make rows that cannot be told apart.
subdisp_suite_error(duplicate_view "scenes\\[0\\]\\.views\\[1\\]: scene 'cube_plate' has two views named 'a'")
subdisp_suite_error(duplicate_scene "scenes\\[1\\]: two scenes are named 'cube_plate'")
subdisp_cli_error(accuracy_suite_directory "^subdisp: .*bad: is a directory, not a file$" ${SUBDISP_CLI} accuracy --suite ${BAD})
subdisp_cli_error(accuracy_tolerance_nan "^subdisp: --tolerances: 'nan' is not a finite number"
                  ${SUBDISP_CLI} accuracy --suite ${SUBDISP_SOURCE_DIR}/benchmarks/quick_suite.json --tolerances 1,nan)
subdisp_cli_error(accuracy_dicing_zero "^subdisp: --dicing: 0 is outside \\[0.01, 1e\\+06\\]"
                  ${SUBDISP_CLI} accuracy --suite ${SUBDISP_SOURCE_DIR}/benchmarks/quick_suite.json --dicing 0)
add_test(NAME cli.accuracy_csv_quotes_names
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_accuracy_csv.py ${SUBDISP_CLI}
                 ${SUBDISP_TEST_DATA}/suite/quoted_names.json ${CMAKE_BINARY_DIR}/cli_accuracy_quoted)
# A negative sample count is an error (it used to skip the Hausdorff step
# and write -1 into its columns).
subdisp_cli_error(accuracy_hausdorff_samples_negative "--hausdorff-samples: Value -1 not in range 0 to 1000000000"
                  ${SUBDISP_CLI} accuracy --scene ${SUBDISP_MODELS}/cube_plate.json --hausdorff-samples -1)
# --plots runs the plot script without a shell: a quote in --out is a name.
add_test(NAME cli.accuracy_plots_path_not_a_command
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_accuracy_plots_path.sh ${SUBDISP_CLI}
                 ${SUBDISP_MODELS}/cube_plate.json ${CMAKE_BINARY_DIR}/cli_accuracy_plots_path)
add_test(NAME cli.accuracy_summary_counts_at_1px
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_plot_accuracy_counts.py
                 ${SUBDISP_SOURCE_DIR}/scripts/plot_accuracy.py)
add_test(NAME cli.accuracy_failure_keeps_finished_views
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_accuracy_partial.sh ${SUBDISP_CLI} ${SUBDISP_TEST_DATA}
                 ${CMAKE_BINARY_DIR}/cli_accuracy_partial)
add_test(NAME cli.accuracy_quick_keeps_given_flags
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_accuracy_quick_flags.py ${SUBDISP_CLI}
                 ${SUBDISP_MODELS}/cube_plate.json ${CMAKE_BINARY_DIR}/cli_accuracy_quick_flags)
# A suite view's "fov" applies to framed views too; "up" needs an eye.
add_test(NAME cli.accuracy_suite_fov_applies
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_accuracy_fov.py ${SUBDISP_CLI}
                 ${SUBDISP_TEST_DATA}/suite/fov_views.json ${CMAKE_BINARY_DIR}/cli_accuracy_fov)
subdisp_suite_error(up_without_eye "view 'tilted' needs both 'eye' and 'target' with its 'up'$")
# A method that --max-vertices leaves no row of is said to be left out (the
# edge-length rows went with a transient progress line, Far's with nothing).
add_test(NAME cli.accuracy_left_out_methods_warn
         COMMAND ${EXPECT} 0 "warning: catmark_cube/view: far_uniform left out: its first level has about 24 vertices"
                 -- ${SUBDISP_CLI} accuracy --mesh ${SUBDISP_MODELS}/opensubdiv/catmark_cube.obj --quick --size 160x90
                 --max-vertices 20 --hausdorff-samples 0 --out ${CMAKE_BINARY_DIR}/cli_accuracy_left_out)
# Every method against the exact limit (--reference-approx-level 10, the
# default) and against Bfr's level-4 surface: Far converges on the first and
# levels off on the second, uniform Bfr the other way round; the adaptive
# rule's refined cage gives the same errors on both.
add_test(NAME cli.accuracy_exact_reference
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_accuracy_reference.py ${SUBDISP_CLI}
                 ${SUBDISP_MODELS}/cube_plate.json ${CMAKE_BINARY_DIR}/cli_accuracy_reference)
subdisp_cli_error(accuracy_reference_level_range "^subdisp: --reference-approx-level: Value 11 not in range 0 to 10 \\(see --help\\)$"
                  ${SUBDISP_CLI} accuracy --scene ${SUBDISP_MODELS}/cube_plate.json --reference-approx-level 11)
# A reference coarser than the tessellator's own surface is warned about.
add_test(NAME cli.accuracy_reference_level_low_warns
         COMMAND ${EXPECT} 0 "^subdisp: warning: --reference-approx-level 2 is below the tessellator's own level \\(4\\): the reference is further from the limit"
                 -- ${SUBDISP_CLI} accuracy --scene ${SUBDISP_MODELS}/cube_plate.json --quick --tolerances 4 --dicing 8
                 --max-vertices 500 --far-max-vertices 500 --hausdorff-samples 0 --reference-approx-level 2
                 --out ${CMAKE_BINARY_DIR}/cli_accuracy_reference_low)
