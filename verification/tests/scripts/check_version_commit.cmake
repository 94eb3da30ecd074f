# `sphv --version` names the commit the binary was built from: the source
# tree's HEAD now (the README's test command builds before it tests), or
# "unknown" outside a git checkout. The commit was once read at configure
# time only, and binaries rebuilt after later commits named an old one.
# Usage: cmake -DCLI=... -DSOURCE_DIR=... -P check_version_commit.cmake
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY "${SOURCE_DIR}"
  OUTPUT_VARIABLE head OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE git_rc)
if(NOT git_rc EQUAL 0 OR NOT head)
  set(head "unknown")
endif()
execute_process(COMMAND "${CLI}" --version OUTPUT_VARIABLE version RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "sphv --version exited ${rc}")
endif()
string(FIND "${version}" "(${head})" at)
if(at EQUAL -1)
  message(FATAL_ERROR "sphv --version says '${version}', the source tree's HEAD is ${head}: "
                      "the binary was built from another commit (rebuild) or the stamp is stale")
endif()
message(STATUS "sphv --version names HEAD ${head}")
