# The Python module `granrheo` (docs/python.md): pybind11 from Debian, built against Debian's
# /usr/bin/python3 (not a python3 that comes first on PATH), into build/python/granrheo/.
# setup.sh puts build/python on that interpreter's path with a .pth file.
if(EXISTS /usr/bin/python3 AND NOT DEFINED Python3_EXECUTABLE)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the module is built for")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "granrheo: no Python module (needs python3-dev and pybind11-dev, see setup.sh)")
  return()
endif()

set(GRANRHEO_PYTHON_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "")
pybind11_add_module(granrheo_python MODULE module.cpp scene_bindings.cpp run_bindings.cpp result_bindings.cpp
                    sweep_bindings.cpp meanfield_bindings.cpp network_bindings.cpp toml_text.cpp)
set_target_properties(granrheo_python PROPERTIES OUTPUT_NAME _granrheo
                      LIBRARY_OUTPUT_DIRECTORY ${GRANRHEO_PYTHON_DIR}/granrheo)
target_link_libraries(granrheo_python PRIVATE granrheo::cli)
# Sweeps run their points with the build's executable (a point is a `granrheo run` process).
target_compile_definitions(granrheo_python PRIVATE GRANRHEO_EXECUTABLE="$<TARGET_FILE:granrheo>")
add_dependencies(granrheo_python granrheo)

foreach(f __init__.py __init__.pyi meanfield.py meanfield.pyi network.py network.pyi py.typed)
  configure_file(granrheo/${f} ${GRANRHEO_PYTHON_DIR}/granrheo/${f} COPYONLY)
endforeach()
