# subdisp accuracy, the small configuration: runs every method end to end,
# then checks the CSV independently (columns, methods, finite values, the
# adaptive run meeting its tolerance).
add_test(NAME cli.accuracy_quick
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_accuracy.sh ${SUBDISP_CLI}
                 ${SUBDISP_SOURCE_DIR}/benchmarks/quick_suite.json ${CMAKE_BINARY_DIR}/cli_accuracy)
set_tests_properties(cli.accuracy_quick PROPERTIES TIMEOUT 600)
subdisp_cli_error(accuracy_no_input "accuracy: give --suite FILE or --scene FILE" ${SUBDISP_CLI} accuracy)
subdisp_cli_error(accuracy_missing_suite "nope\\.json: no such file" ${SUBDISP_CLI} accuracy --suite ${SUBDISP_TEST_DATA}/nope.json)
