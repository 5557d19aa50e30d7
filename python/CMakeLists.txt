# The Python extension certigeo._core (pybind11) over the api library; the pure-Python package
# is python/certigeo.  Built by `pip install .` (scikit-build-core, see pyproject.toml) or by a
# plain CMake build with -DCERTIGEO_PYTHON=ON, which lays out an importable package in
# <build>/python (PYTHONPATH=<build>/python).
# The interpreter to build for: scikit-build-core's, else -DPython_EXECUTABLE, else the one
# the tests run with (-DCERTIGEO_PYTHON_EXECUTABLE, tests/CMakeLists.txt).
if(NOT SKBUILD AND NOT Python_EXECUTABLE AND CERTIGEO_PYTHON_EXECUTABLE)
  set(Python_EXECUTABLE "${CERTIGEO_PYTHON_EXECUTABLE}")
endif()
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)

# scikit-build-core puts pybind11's CMake package on the search path; a plain CMake build asks
# the interpreter where its pybind11 lives.
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  execute_process(COMMAND "${Python_EXECUTABLE}" -m pybind11 --cmakedir
                  OUTPUT_VARIABLE pybind11_cmakedir OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE pybind11_rc ERROR_QUIET)
  if(pybind11_rc EQUAL 0)
    find_package(pybind11 CONFIG REQUIRED PATHS "${pybind11_cmakedir}" NO_DEFAULT_PATH)
  else()
    message(FATAL_ERROR "CERTIGEO_PYTHON: pybind11 not found for ${Python_EXECUTABLE} "
                        "(pip install pybind11, or run scripts/setup_python.sh)")
  endif()
endif()

pybind11_add_module(certigeo_python_core MODULE src/core.cc)
set_target_properties(certigeo_python_core PROPERTIES OUTPUT_NAME _core)
target_include_directories(certigeo_python_core PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(certigeo_python_core PRIVATE certigeo_api certigeo_sdp
                      nlohmann_json::nlohmann_json)
certigeo_warnings(certigeo_python_core)

if(SKBUILD)
  # Only this component goes into the wheel (not the C++ headers and static libraries).
  install(TARGETS certigeo_python_core LIBRARY DESTINATION certigeo COMPONENT python)
else()
  # An importable tree in the build dir: the .py files copied next to the extension.
  set(pkg_dir ${CMAKE_CURRENT_BINARY_DIR}/certigeo)
  set_target_properties(certigeo_python_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${pkg_dir})
  file(GLOB py_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/certigeo/*.py)
  set(py_copies "")
  foreach(src IN LISTS py_sources)
    get_filename_component(name ${src} NAME)
    add_custom_command(OUTPUT ${pkg_dir}/${name}
                       COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src} ${pkg_dir}/${name}
                       DEPENDS ${src} VERBATIM)
    list(APPEND py_copies ${pkg_dir}/${name})
  endforeach()
  add_custom_target(certigeo_python_package ALL DEPENDS ${py_copies})
  add_dependencies(certigeo_python_core certigeo_python_package)
endif()
