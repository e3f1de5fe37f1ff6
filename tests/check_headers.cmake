# Fails if a header of geometry/, render/ or src/io/ (outside detail/) includes a
# third-party API (CGAL, Embree, OIIO, Highway, netCDF, GDAL, TBB).
file(GLOB _headers ${SOURCE_DIR}/geometry/*.h ${SOURCE_DIR}/render/*.h ${SOURCE_DIR}/src/io/*.h)
set(_bad "")
foreach(_h ${_headers})
  file(STRINGS ${_h} _lines REGEX "#include *[<\"](CGAL/|embree3/|OpenImageIO/|hwy/|netcdf|gdal|ogr_|tbb/)")
  if(_lines)
    list(APPEND _bad "${_h}: ${_lines}")
  endif()
endforeach()
if(_bad)
  message(FATAL_ERROR "public headers include third-party APIs:\n${_bad}")
endif()
message(STATUS "public headers are clean (${CMAKE_MATCH_COUNT} checked)")
