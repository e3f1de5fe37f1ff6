# ctest install_relocatable: `cmake --install` into a fresh prefix outside the build tree,
# copy nothing else, and run the installed binary from another folder with LAKECAST_DATA
# unset. It must find its data next to itself (bin/../share/lakecast), never in the source
# tree; the prefix must still work after it is moved; LAKECAST_DATA is the fallback.
#   -DBUILD_DIR=  -DSOURCE_DIR=  -DVERSION=
cmake_minimum_required(VERSION 3.20)
if(DEFINED ENV{TMPDIR} AND IS_DIRECTORY "$ENV{TMPDIR}")
  set(_tmp "$ENV{TMPDIR}")
else()
  set(_tmp "/tmp")
endif()
string(RANDOM LENGTH 8 _id)
set(WORK "${_tmp}/lakecast_install_${_id}")
set(PREFIX "${WORK}/prefix")
set(ELSEWHERE "${WORK}/elsewhere")
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${ELSEWHERE}")
unset(ENV{LAKECAST_DATA})

function(fail msg)
  file(REMOVE_RECURSE "${WORK}")
  message(FATAL_ERROR "${msg}")
endfunction()

# Runs the installed lakecast; sets RC and OUT (stdout + stderr) in the caller.
function(run_lakecast exe)
  execute_process(COMMAND "${exe}" ${ARGN} WORKING_DIRECTORY "${ELSEWHERE}"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(RC "${rc}" PARENT_SCOPE)
  set(OUT "${out}${err}" PARENT_SCOPE)
endfunction()

execute_process(COMMAND "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${PREFIX}"
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  fail("cmake --install failed (${rc}): ${err}")
endif()
foreach(f bin/lakecast share/lakecast/demo/chaohu_chla.nc
          share/lakecast/demo/chaohu_shoreline.geojson share/lakecast/colormaps/LICENSE.cmocean.txt)
  if(NOT EXISTS "${PREFIX}/${f}")
    fail("the install lacks ${f}")
  endif()
endforeach()
set(EXE "${PREFIX}/bin/lakecast")

# The version comes from project(VERSION).
run_lakecast("${EXE}" --version)
if(NOT RC EQUAL 0 OR NOT OUT MATCHES "^lakecast ${VERSION}\n")
  fail("--version: expected 'lakecast ${VERSION}', found (${RC}) '${OUT}'")
endif()

# 1. The installed tree: the demo lake from bin/../share/lakecast.
run_lakecast("${EXE}" render --size 96x64 -o "${ELSEWHERE}/a.png")
if(NOT RC EQUAL 0)
  fail("installed render failed (${RC}): ${OUT}")
endif()
if(NOT OUT MATCHES "${PREFIX}/share/lakecast/demo/chaohu_chla.nc")
  fail("installed render did not read the installed demo data: ${OUT}")
endif()
string(FIND "${OUT}" "${SOURCE_DIR}" _at)
if(NOT _at EQUAL -1)
  fail("installed render names the source tree ${SOURCE_DIR}: ${OUT}")
endif()
if(NOT EXISTS "${ELSEWHERE}/a.png")
  fail("installed render wrote no image")
endif()

# 2. Data folder gone: a clear error (exit 2), not a silent fallback to the source tree.
file(RENAME "${PREFIX}/share/lakecast" "${WORK}/data_moved")
run_lakecast("${EXE}" render --size 96x64 -o "${ELSEWHERE}/b.png")
if(NOT RC EQUAL 2 OR NOT OUT MATCHES "data folder .*not found")
  fail("without its data the installed binary should fail with exit 2 naming the data folder; found (${RC}): ${OUT}")
endif()
if(EXISTS "${ELSEWHERE}/b.png")
  fail("a failed render left an image")
endif()

# 3. $LAKECAST_DATA is the fallback.
set(ENV{LAKECAST_DATA} "${WORK}/data_moved")
run_lakecast("${EXE}" render --size 96x64 -o "${ELSEWHERE}/c.png")
unset(ENV{LAKECAST_DATA})
if(NOT RC EQUAL 0 OR NOT OUT MATCHES "${WORK}/data_moved/demo/chaohu_chla.nc")
  fail("LAKECAST_DATA=${WORK}/data_moved: expected a render from there; found (${RC}): ${OUT}")
endif()

# 4. Relocatable: move the whole prefix, it still finds its data.
file(RENAME "${WORK}/data_moved" "${PREFIX}/share/lakecast")
file(RENAME "${PREFIX}" "${WORK}/moved_prefix")
run_lakecast("${WORK}/moved_prefix/bin/lakecast" render --size 96x64 -o "${ELSEWHERE}/d.png")
if(NOT RC EQUAL 0 OR NOT OUT MATCHES "${WORK}/moved_prefix/share/lakecast/demo/chaohu_chla.nc")
  fail("after moving the prefix: expected a render from the moved data; found (${RC}): ${OUT}")
endif()
# ... and its dlopen'ed image codec module (EXR goes through OpenImageIO), next to itself
run_lakecast("${WORK}/moved_prefix/bin/lakecast" render --size 96x64 -o "${ELSEWHERE}/e.exr")
if(NOT RC EQUAL 0 OR NOT EXISTS "${ELSEWHERE}/e.exr")
  fail("after moving the prefix: an EXR render (codec module) failed (${RC}): ${OUT}")
endif()
string(FIND "${OUT}" "${BUILD_DIR}" _at)
if(NOT _at EQUAL -1)
  fail("the installed binary names the build tree: ${OUT}")
endif()

file(REMOVE_RECURSE "${WORK}")
message(STATUS "installed, ran from ${ELSEWHERE}, moved, ran again: ok")
