# Writes OUT, a header defining ERD_GIT_COMMIT as `git describe --always --dirty` of SRC, at
# every build (src/erd/CMakeLists.txt runs it as a target), but touches the file only when the
# commit changed, so that an unchanged tree rebuilds nothing.
execute_process(COMMAND git -C ${SRC} describe --always --dirty --abbrev=12
                OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT commit)
  set(commit "unknown")
endif()
set(text "#define ERD_GIT_COMMIT \"${commit}\"\n")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT "${old}" STREQUAL "${text}")
  file(WRITE ${OUT} "${text}")
endif()
