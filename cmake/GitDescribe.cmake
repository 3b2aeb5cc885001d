# Run at build time (cmake -P): writes OUT with the source tree's `git describe`, and only when
# it changed, so that a result's version.json names the commit the binary was built from (a
# description captured at configure time goes stale with every commit after it).
#   -DSOURCE_DIR=<repository> -DOUT=<header to write>
set(describe "unknown")
find_program(GIT_EXECUTABLE git)
if(GIT_EXECUTABLE)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --tags
                  WORKING_DIRECTORY ${SOURCE_DIR}
                  OUTPUT_VARIABLE out OUTPUT_STRIP_TRAILING_WHITESPACE
                  ERROR_QUIET RESULT_VARIABLE result)
  if(result EQUAL 0 AND NOT out STREQUAL "")
    set(describe "${out}")
  endif()
endif()
set(text "// Generated at build time by cmake/GitDescribe.cmake.\n#pragma once\n#define BTIT_GIT_DESCRIBE \"${describe}\"\n")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
else()
  set(old "")
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUT} "${text}")
endif()
