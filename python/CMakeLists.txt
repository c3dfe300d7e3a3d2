# The Python package (python/sprung): a CFFI extension module compiled against the public
# headers and linked to libsprung and libsprung_models, plus the pure-Python layer. Built into
# build/python/ (import it with PYTHONPATH=build/python) and installed beside the libraries.
# Needs a Python 3 with cffi and numpy (Debian: python3-cffi, python3-numpy).
set(_py_candidates /usr/bin/python3)
find_program(_py_path python3)
if(_py_path)
  list(APPEND _py_candidates ${_py_path})
endif()
set(SPRUNG_PYTHON "" CACHE FILEPATH "Python 3 with cffi and numpy for the Python package (empty: search)")
if(NOT SPRUNG_PYTHON)
  foreach(py ${_py_candidates})
    if(EXISTS ${py})
      execute_process(COMMAND ${py} -c "import cffi, numpy" RESULT_VARIABLE _rc OUTPUT_QUIET ERROR_QUIET)
      if(_rc EQUAL 0)
        set(SPRUNG_PYTHON ${py} CACHE FILEPATH "" FORCE)
        break()
      endif()
    endif()
  endforeach()
endif()
if(NOT SPRUNG_PYTHON)
  message(STATUS "No Python 3 with cffi and numpy (Debian python3-cffi python3-numpy): the Python package is skipped")
  set(SPRUNG_HAVE_PYTHON OFF PARENT_SCOPE)
  return()
endif()
execute_process(COMMAND ${SPRUNG_PYTHON} -c "import sys; print('%d.%d' % sys.version_info[:2])"
                OUTPUT_VARIABLE _pyver OUTPUT_STRIP_TRAILING_WHITESPACE)
message(STATUS "Python package: built with ${SPRUNG_PYTHON} (${_pyver})")
set(SPRUNG_HAVE_PYTHON ON PARENT_SCOPE)
set(SPRUNG_PYTHON ${SPRUNG_PYTHON} PARENT_SCOPE)

set(PY_OUT ${PROJECT_BINARY_DIR}/python)
file(GLOB PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sprung/*.py)
file(GLOB_RECURSE PY_HEADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/sprung/*.h)
set(PY_STAMP ${PY_OUT}/sprung/.built)
# one module for the build tree and the install: it finds the libraries beside it through two
# relative run paths, build/python/sprung -> build/lib and <prefix>/lib/python3/dist-packages/sprung -> <prefix>/lib
add_custom_command(OUTPUT ${PY_STAMP}
  COMMAND ${SPRUNG_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/build_ffi.py
          --include ${PROJECT_SOURCE_DIR}/include --include ${PROJECT_BINARY_DIR}/include
          --libdir $<TARGET_FILE_DIR:sprung> --out ${PY_OUT}
          "--rpath=$ORIGIN/../../lib" "--rpath=$ORIGIN/../../.."
  COMMAND ${CMAKE_COMMAND} -E copy ${PY_SOURCES} ${PY_OUT}/sprung/
  COMMAND ${CMAKE_COMMAND} -E touch ${PY_STAMP}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/build_ffi.py ${PY_SOURCES} ${PY_HEADERS} sprung sprung_models
  COMMENT "Python package (CFFI) into build/python/sprung" VERBATIM)
add_custom_target(sprung_python ALL DEPENDS ${PY_STAMP})

install(DIRECTORY ${PY_OUT}/sprung DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages
        PATTERN ".built" EXCLUDE PATTERN "__pycache__" EXCLUDE)
