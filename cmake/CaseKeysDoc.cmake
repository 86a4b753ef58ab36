# docs/case-keys.md is the output of `slagdem keys` (the key table, dem/slagdem/io/case_keys.cpp).
#   cmake -DSLAGDEM=<slagdem> -DDOC=<docs/case-keys.md> -P CaseKeysDoc.cmake             fails when they differ (a test)
#   cmake -DSLAGDEM=<slagdem> -DDOC=<docs/case-keys.md> -DUPDATE=ON -P CaseKeysDoc.cmake  writes the file
execute_process(COMMAND ${SLAGDEM} keys OUTPUT_VARIABLE text RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "`${SLAGDEM} keys` failed (${status})")
endif()
if(UPDATE)
  file(WRITE ${DOC} "${text}")
  message(STATUS "wrote ${DOC}")
  return()
endif()
if(EXISTS ${DOC})
  file(READ ${DOC} have)
endif()
if(NOT have STREQUAL text)
  message(FATAL_ERROR "${DOC} differs from `slagdem keys`: the key table changed; regenerate the file with "
                      "`cmake --build build --target case-keys-doc` and commit it")
endif()
