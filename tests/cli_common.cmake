# Helpers of the command-line scripts (cli_test.cmake, io_cli_test.cmake), run with cmake -P:
# expect_ok(NAME ARGS...) runs ${TAUVIEW} ARGS and wants exit 0 (and an empty stderr when
# CLI_QUIET_STDERR is set); its stdout is left in last_out. expect_fail(NAME FRAGMENT ARGS...)
# wants a non-zero exit with exactly one line "tauview: ..." on stderr that matches FRAGMENT.

function(expect_ok name)
  execute_process(COMMAND ${TAUVIEW} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
  if(NOT rc EQUAL 0)
    message(SEND_ERROR "${name}: expected success, got ${rc}: ${err}")
  elseif(CLI_QUIET_STDERR AND NOT err STREQUAL "")
    message(SEND_ERROR "${name}: expected a quiet stderr, got: ${err}")
  endif()
  set(last_out "${out}" PARENT_SCOPE)
endfunction()

function(expect_fail name fragment)
  execute_process(COMMAND ${TAUVIEW} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 60)
  string(REGEX MATCHALL "\n" newlines "${err}")
  list(LENGTH newlines lines)
  if(rc EQUAL 0 OR NOT rc MATCHES "^[0-9]+$")
    message(SEND_ERROR "${name}: expected a non-zero exit, got '${rc}' (stderr: ${err})")
  elseif(NOT lines EQUAL 1 OR NOT err MATCHES "^tauview: ")
    message(SEND_ERROR "${name}: expected one line 'tauview: ...' on stderr, got: ${err}")
  elseif(NOT err MATCHES "${fragment}")
    message(SEND_ERROR "${name}: stderr does not mention '${fragment}': ${err}")
  endif()
endfunction()
