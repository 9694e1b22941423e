# The Python module `cylhon` (python/cylhon_module.cpp; docs/python.md): the stores as NumPy arrays,
# describe and the detector, from Debian's /usr/bin/python3 with Debian's pybind11 and NumPy.
#
# The stage libraries are built as position-dependent code (the executables are PIE), which a shared
# module cannot link. Rather than make every target PIC (a full rebuild), the module compiles its
# own position-independent copy of the stages it needs, with each stage's include folders,
# definitions and per-file options (e.g. classify/rbf_dots.cpp's -ffp-contract=off), so its
# descriptors and scores are the CLI's bit for bit.
if(NOT Python3_EXECUTABLE)
  # Debian's interpreter (whose NumPy and headers are the packages), not a pyenv one first on PATH.
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 REQUIRED CONFIG)

set(CYLHON_PYTHON_STAGES core io descriptor classify cpc baselines detect)
set(python_stage_sources)
foreach(stage ${CYLHON_PYTHON_STAGES})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${stage}/*.cpp)
  list(APPEND python_stage_sources ${sources})
endforeach()
# The CLI's check that a model's layout file matches [descriptor] (cylhon detect makes it too).
list(APPEND python_stage_sources ${CMAKE_SOURCE_DIR}/src/cli/model_layout.cpp)
# Source file properties are per directory: copy the top directory's options of each file.
foreach(source ${python_stage_sources})
  get_source_file_property(options ${source} DIRECTORY ${CMAKE_SOURCE_DIR} COMPILE_OPTIONS)
  if(options)
    set_source_files_properties(${source} PROPERTIES COMPILE_OPTIONS "${options}")
  endif()
endforeach()

add_library(cylhon_python_stages OBJECT ${python_stage_sources}
            ${CMAKE_BINARY_DIR}/generated/version.cpp)
set_source_files_properties(${CMAKE_BINARY_DIR}/generated/version.cpp PROPERTIES GENERATED TRUE)
add_dependencies(cylhon_python_stages cylhon_git_commit)
set_target_properties(cylhon_python_stages PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(cylhon_python_stages PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_include_directories(cylhon_python_stages SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_options(cylhon_python_stages PRIVATE ${CYLHON_WARNINGS} -fno-semantic-interposition)
target_compile_definitions(cylhon_python_stages PRIVATE CYLHON_DATA_DIR="${CYLHON_DATA_DIR}"
                           CYLHON_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(cylhon_python_stages PUBLIC Eigen3::Eigen spdlog::spdlog Threads::Threads
                      cylhon_deps_hdf5 cylhon_deps_pcl cylhon_deps_libsvm PkgConfig::OPENNI2
                      PkgConfig::LZMA ${OpenCV_LIBS})

# NO_EXTRAS: no link-time optimisation (the same code generation as the CLI's objects).
pybind11_add_module(cylhon_python MODULE NO_EXTRAS ${CMAKE_CURRENT_SOURCE_DIR}/cylhon_module.cpp)
set_target_properties(cylhon_python PROPERTIES OUTPUT_NAME cylhon
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_compile_options(cylhon_python PRIVATE ${CYLHON_WARNINGS})
target_compile_definitions(cylhon_python PRIVATE CYLHON_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(cylhon_python PRIVATE cylhon_python_stages)
# Only PyInit_cylhon is exported: the stages' symbols stay inside the module.
target_link_options(cylhon_python PRIVATE
                    "LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/cylhon_module.map")
set_property(TARGET cylhon_python APPEND PROPERTY LINK_DEPENDS
             ${CMAKE_CURRENT_SOURCE_DIR}/cylhon_module.map)

# The tests: the bindings against the CLI on tiny data (python/tests/test_cylhon.py).
add_test(NAME Python.Bindings
         COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_BINARY_DIR}/python
                 CYLHON_BINARY=$<TARGET_FILE:cylhon> CYLHON_SOURCE_DIR=${CMAKE_SOURCE_DIR}
                 ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_cylhon.py -v)
set_tests_properties(Python.Bindings PROPERTIES LABELS "python;integration"
                     WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/test_work)
add_test(NAME Python.Example
         COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_BINARY_DIR}/python
                 ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/examples/tiny_end_to_end.py
                 $<TARGET_FILE:cylhon>)
set_tests_properties(Python.Example PROPERTIES LABELS "python;integration"
                     WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/test_work)
