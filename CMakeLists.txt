cmake_minimum_required(VERSION 3.22)
# C is enabled on purpose: PCL's config pulls VTK, whose MPI target needs MPI::MPI_C.
project(cylhon VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2")

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(CYLHON_SANITIZE "Comma-separated -fsanitize= list (e.g. address,undefined)" "")
if(CYLHON_SANITIZE)
  add_compile_options(-fsanitize=${CYLHON_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${CYLHON_SANITIZE})
  # Under ASan, Eigen stops trusting malloc's alignment and frees with its own offset scheme, while
  # Debian's PCL (built without ASan) uses plain malloc/free: blocks then cross the two and ASan reports
  # bad frees inside PCL. ASan's malloc is 16-byte aligned like glibc's, so tell Eigen so.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  # Line tables are all a sanitizer report needs (file:line in each frame); full debug info made the
  # PCL translation units ~20 % slower to build, and CI runs this build after the normal one.
  string(REPLACE "-g" "-g1" CMAKE_CXX_FLAGS_RELWITHDEBINFO "${CMAKE_CXX_FLAGS_RELWITHDEBINFO}")
  string(REPLACE "-g" "-g1" CMAKE_C_FLAGS_RELWITHDEBINFO "${CMAKE_C_FLAGS_RELWITHDEBINFO}")
endif()

# ---- dependencies (Debian 12 packages; see scripts/install_deps.sh) ----
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs objdetect)
find_package(Ceres 2 REQUIRED)
find_package(embree 3 REQUIRED)
find_package(PCL 1.13 REQUIRED COMPONENTS common io search kdtree features filters sample_consensus
             segmentation people)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OPENNI2 REQUIRED IMPORTED_TARGET libopenni2)
# The shipped detectors (models/*.svm.xz) are read with liblzma (io/xz_file.h).
pkg_check_modules(LZMA REQUIRED IMPORTED_TARGET liblzma)
find_path(LIBSVM_INCLUDE_DIR svm.h PATH_SUFFIXES libsvm REQUIRED)
find_library(LIBSVM_LIBRARY svm REQUIRED)
find_path(TINYOBJLOADER_INCLUDE_DIR tiny_obj_loader.h REQUIRED)
find_library(TINYOBJLOADER_LIBRARY tinyobjloader REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# ---- vendored data (data/, each folder with its licence and PROVENANCE.md) ----
# Read in place from the source tree (CYLHON_DATA_DIR), except the archives, unpacked into the build
# tree (CYLHON_BUILD_DATA_DIR). An archive under data/ is unpacked into the build tree at configure time, again whenever it changes
# (its SHA-256 is kept beside the unpacked files).
function(cylhon_unpack archive destination)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${archive})
  file(SHA256 ${archive} sha)
  set(unpacked_sha "")
  if(EXISTS ${destination}/.sha256)
    file(READ ${destination}/.sha256 unpacked_sha)
  endif()
  if(NOT unpacked_sha STREQUAL sha)
    message(STATUS "Unpacking ${archive} into ${destination}")
    file(REMOVE_RECURSE ${destination})
    file(ARCHIVE_EXTRACT INPUT ${archive} DESTINATION ${destination})
    file(WRITE ${destination}/.sha256 ${sha})
  endif()
endfunction()
set(CYLHON_DATA_DIR ${CMAKE_SOURCE_DIR}/data)
set(CYLHON_BUILD_DATA_DIR ${CMAKE_BINARY_DIR}/data)
# The CC0 MakeHuman subset: the body model's default data folder.
set(CYLHON_MAKEHUMAN_DIR ${CYLHON_BUILD_DATA_DIR}/makehuman)
cylhon_unpack(${CYLHON_DATA_DIR}/makehuman/makehuman.tar.xz ${CYLHON_MAKEHUMAN_DIR})
# OpenNI2's recorder sample and its raw frames (the ONI tests).
cylhon_unpack(${CYLHON_DATA_DIR}/oni/oni_reference.tar.xz ${CYLHON_BUILD_DATA_DIR}/oni)

add_library(cylhon_deps_hdf5 INTERFACE)
target_include_directories(cylhon_deps_hdf5 SYSTEM INTERFACE ${HDF5_INCLUDE_DIRS})
target_link_libraries(cylhon_deps_hdf5 INTERFACE ${HDF5_CXX_LIBRARIES} ${HDF5_LIBRARIES})
target_compile_definitions(cylhon_deps_hdf5 INTERFACE ${HDF5_DEFINITIONS})
add_library(cylhon_deps_pcl INTERFACE)
target_include_directories(cylhon_deps_pcl SYSTEM INTERFACE ${PCL_INCLUDE_DIRS})
target_link_libraries(cylhon_deps_pcl INTERFACE ${PCL_LIBRARIES})
target_compile_definitions(cylhon_deps_pcl INTERFACE ${PCL_DEFINITIONS})
add_library(cylhon_deps_libsvm INTERFACE)
target_include_directories(cylhon_deps_libsvm SYSTEM INTERFACE ${LIBSVM_INCLUDE_DIR})
target_link_libraries(cylhon_deps_libsvm INTERFACE ${LIBSVM_LIBRARY})
add_library(cylhon_deps_tinyobj INTERFACE)
target_include_directories(cylhon_deps_tinyobj SYSTEM INTERFACE ${TINYOBJLOADER_INCLUDE_DIR})
target_link_libraries(cylhon_deps_tinyobj INTERFACE ${TINYOBJLOADER_LIBRARY})

# ---- the git commit, refreshed on every build ----
set(CYLHON_VERSION_CPP ${CMAKE_BINARY_DIR}/generated/version.cpp)
add_custom_target(cylhon_git_commit
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${CYLHON_VERSION_CPP}
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/git_commit.cmake
  BYPRODUCTS ${CYLHON_VERSION_CPP}
  COMMENT "git commit -> version.cpp")

set(CYLHON_WARNINGS -Wall -Wextra)
# One static library per stage folder under src/ (every .cpp in it).
function(cylhon_stage name)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${name}/*.cpp)
  add_library(cylhon_${name} STATIC ${sources})
  target_include_directories(cylhon_${name} PUBLIC ${CMAKE_SOURCE_DIR}/src)
  target_compile_options(cylhon_${name} PRIVATE ${CYLHON_WARNINGS})
  target_compile_definitions(cylhon_${name} PRIVATE CYLHON_DATA_DIR="${CYLHON_DATA_DIR}"
                             CYLHON_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endfunction()

cylhon_stage(core)
target_sources(cylhon_core PRIVATE ${CYLHON_VERSION_CPP})
add_dependencies(cylhon_core cylhon_git_commit)
target_link_libraries(cylhon_core PUBLIC Eigen3::Eigen spdlog::spdlog Threads::Threads)

cylhon_stage(io)
target_link_libraries(cylhon_io PUBLIC cylhon_core PRIVATE cylhon_deps_hdf5 cylhon_deps_pcl
                      PkgConfig::OPENNI2 PkgConfig::LZMA ${OpenCV_LIBS})
target_include_directories(cylhon_io SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
# io/oni_player_hold.cpp defines usleep for OpenNI2's file driver (dlopen()ed, so it binds to an
# executable's symbol only when the executable exports it): every executable that links io does.
target_link_options(cylhon_io INTERFACE "LINKER:--export-dynamic-symbol=usleep")

# The body model needs only core (and JSON + PNG readers for the MakeHuman files).
cylhon_stage(body)
target_link_libraries(cylhon_body PUBLIC cylhon_core PRIVATE nlohmann_json::nlohmann_json
                      ${OpenCV_LIBS})
target_include_directories(cylhon_body SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(cylhon_body PRIVATE CYLHON_MAKEHUMAN_DIR="${CYLHON_MAKEHUMAN_DIR}")

set(CYLHON_STAGES core io body)
foreach(stage sim calib cpc descriptor classify baselines eval detect mining sweep)
  file(GLOB stage_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${stage}/*.cpp)
  if(stage_sources)
    cylhon_stage(${stage})
    target_link_libraries(cylhon_${stage} PUBLIC cylhon_io cylhon_core)
    target_include_directories(cylhon_${stage} SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
    list(APPEND CYLHON_STAGES ${stage})
  endif()
endforeach()
# Per-stage third-party libraries (kept out of the stages' public headers).
if(TARGET cylhon_sim)
  target_link_libraries(cylhon_sim PUBLIC cylhon_body PRIVATE embree cylhon_deps_tinyobj ${OpenCV_LIBS})
  # sqrt inline in the renderer's per-pixel code (nothing there reads errno; the same values).
  set_source_files_properties(${CMAKE_SOURCE_DIR}/src/sim/kinect_renderer.cpp PROPERTIES
                              COMPILE_OPTIONS -fno-math-errno)
  # The noise draws: the same bits in every clone (sim/kinect_noise.h); sqrt inline.
  set_source_files_properties(${CMAKE_SOURCE_DIR}/src/sim/kinect_noise.cpp PROPERTIES
                              COMPILE_OPTIONS "-ffp-contract=off;-fno-math-errno")
endif()
if(TARGET cylhon_calib)
  target_link_libraries(cylhon_calib PRIVATE Ceres::ceres cylhon_deps_pcl)
endif()
if(TARGET cylhon_cpc)
  target_link_libraries(cylhon_cpc PRIVATE cylhon_deps_pcl cylhon_deps_hdf5)
endif()
if(TARGET cylhon_descriptor)
  target_link_libraries(cylhon_descriptor PRIVATE cylhon_deps_hdf5)
endif()
if(TARGET cylhon_classify)
  target_link_libraries(cylhon_classify PRIVATE cylhon_deps_libsvm cylhon_deps_hdf5)
  # The RBF dot products: two roundings per multiply-add in every clone (classify/rbf_dots.h).
  set_source_files_properties(${CMAKE_SOURCE_DIR}/src/classify/rbf_dots.cpp PROPERTIES
                              COMPILE_OPTIONS -ffp-contract=off)
endif()
if(TARGET cylhon_baselines)
  target_link_libraries(cylhon_baselines PRIVATE cylhon_deps_pcl ${OpenCV_LIBS})
endif()
if(TARGET cylhon_detect)
  target_link_libraries(cylhon_detect PUBLIC cylhon_cpc cylhon_descriptor cylhon_baselines)
endif()
# Hard-negative mining searches rooms as detect does and scores the finds as detection_metrics.
if(TARGET cylhon_mining)
  target_link_libraries(cylhon_mining PUBLIC cylhon_detect cylhon_eval)
endif()
# The sweep engine runs the stages as `cylhon <stage>`; it reads their scores and metrics only.
if(TARGET cylhon_sweep)
  target_link_libraries(cylhon_sweep PUBLIC cylhon_classify cylhon_eval)
endif()

# experiments/ is one more library: one file per paper table/figure.
file(GLOB experiment_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/experiments/*.cpp)
if(experiment_sources)
  add_library(cylhon_experiments STATIC ${experiment_sources})
  target_include_directories(cylhon_experiments PUBLIC ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR})
  target_compile_options(cylhon_experiments PRIVATE ${CYLHON_WARNINGS})
  target_compile_definitions(cylhon_experiments PRIVATE CYLHON_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  foreach(stage ${CYLHON_STAGES})
    target_link_libraries(cylhon_experiments PUBLIC cylhon_${stage})
  endforeach()
  list(APPEND CYLHON_STAGES experiments)
endif()
set(CYLHON_LIBS)
foreach(stage ${CYLHON_STAGES})
  list(APPEND CYLHON_LIBS cylhon_${stage})
endforeach()
list(REVERSE CYLHON_LIBS)

# ---- the executable ----
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/cli/*.cpp)
add_executable(cylhon ${cli_sources})
target_include_directories(cylhon PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR})
target_compile_options(cylhon PRIVATE ${CYLHON_WARNINGS})
foreach(stage ${CYLHON_STAGES})
  string(TOUPPER ${stage} stage_upper)
  target_compile_definitions(cylhon PRIVATE CYLHON_HAVE_${stage_upper}=1)
endforeach()
target_link_libraries(cylhon PRIVATE ${CYLHON_LIBS} Boost::program_options)

# ---- tests: one executable per tests/<folder>/<name>_test.cpp ----
enable_testing()
include(GoogleTest)
file(GLOB_RECURSE test_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*_test.cpp)
foreach(test_source ${test_sources})
  get_filename_component(test_name ${test_source} NAME_WE)
  get_filename_component(test_dir ${test_source} DIRECTORY)
  get_filename_component(test_folder ${test_dir} NAME)
  set(target test_${test_folder}_${test_name})
  add_executable(${target} ${test_source})
  target_include_directories(${target} PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}
                             ${CMAKE_SOURCE_DIR}/tests)
  target_include_directories(${target} SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
  target_compile_options(${target} PRIVATE ${CYLHON_WARNINGS})
  target_compile_definitions(${target} PRIVATE CYLHON_DATA_DIR="${CYLHON_DATA_DIR}"
      CYLHON_BUILD_DATA_DIR="${CYLHON_BUILD_DATA_DIR}" CYLHON_BINARY="$<TARGET_FILE:cylhon>"
      CYLHON_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  # A stage's tests link that stage (and what it links), so one stage's work in progress does not
  # break another's tests; tests/cli and tests/integration link everything and need the binary.
  if(TARGET cylhon_${test_folder} AND NOT test_folder STREQUAL "integration")
    set(test_libs cylhon_${test_folder})
  else()
    set(test_libs ${CYLHON_LIBS})
  endif()
  target_link_libraries(${target} PRIVATE ${test_libs} GTest::gtest GTest::gtest_main
                        cylhon_deps_hdf5 cylhon_deps_pcl cylhon_deps_libsvm PkgConfig::OPENNI2
                        ${OpenCV_LIBS})
  if(test_folder STREQUAL "cli" OR test_folder STREQUAL "integration" OR test_folder STREQUAL "faults")
    add_dependencies(${target} cylhon)
  endif()
  # The folder is a label: tests/faults/ (full disks, killed and racing jobs, damaged and stale
  # caches) is `faults`, whole-binary tests like integration's.
  set(labels ${test_folder})
  if(test_folder STREQUAL "integration" OR test_folder STREQUAL "faults")
    list(APPEND labels integration)
  else()
    list(APPEND labels unit)
  endif()
  if(test_name MATCHES "bad_input")
    list(APPEND labels badinput)
  endif()
  if(test_name MATCHES "slurm")
    list(APPEND labels slurm)
  endif()
  if(test_name STREQUAL "sweep_test")  # whole sweeps (a minute): out of CI's sanitizer pass
    list(APPEND labels sweep)
  endif()
  gtest_discover_tests(${target} WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/test_work DISCOVERY_TIMEOUT 60
                       TEST_LIST ${target}_TESTS)
  # gtest_discover_tests flattens a list-valued LABELS property (CMake 3.25 wrote "LABELS io unit
  # badinput": one label, then a property named "unit"), so the labels are set by a second include
  # file that CTest reads after the discovered tests, over the names they listed.
  set(labels_file ${CMAKE_BINARY_DIR}/test_labels/${target}.cmake)
  file(WRITE ${labels_file}
       "if(${target}_TESTS)\n  set_tests_properties(\${${target}_TESTS} PROPERTIES LABELS \"${labels}\")\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${labels_file})
endforeach()
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/test_work)

# ---- fuzz corpus replay: each libFuzzer target (tests/fuzz/*_fuzz.cpp) linked with a plain main that
# runs its seed corpus once; the fuzzing itself is scripts/fuzz.sh (clang + libFuzzer) ----
file(GLOB fuzz_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/fuzz/*_fuzz.cpp)
foreach(fuzz_source ${fuzz_sources})
  get_filename_component(fuzz_name ${fuzz_source} NAME_WE)
  string(REGEX REPLACE "_fuzz$" "" fuzz_target ${fuzz_name})
  set(replay test_fuzz_${fuzz_target}_replay)
  add_executable(${replay} ${fuzz_source} ${CMAKE_SOURCE_DIR}/tests/fuzz/replay_main.cpp)
  target_include_directories(${replay} PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/tests/fuzz)
  target_compile_options(${replay} PRIVATE ${CYLHON_WARNINGS})
  target_link_libraries(${replay} PRIVATE ${CYLHON_LIBS} cylhon_deps_pcl ${OpenCV_LIBS})
  add_test(NAME FuzzCorpus.${fuzz_target}
           COMMAND ${replay} ${CMAKE_SOURCE_DIR}/tests/fuzz/corpus/${fuzz_target})
  set_tests_properties(FuzzCorpus.${fuzz_target} PROPERTIES LABELS "fuzz;unit;badinput"
                       WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/test_work)
endforeach()

# ---- the README's tour: its commands run as written, on tiny data in a temporary folder (the slow
# ones in a dry-run form or listed as skipped, with the reason; scripts/readme_commands.sh) ----
add_test(NAME ReadmeCommands.Tour
         COMMAND ${CMAKE_SOURCE_DIR}/scripts/readme_commands.sh ${CMAKE_BINARY_DIR})
set_tests_properties(ReadmeCommands.Tour PROPERTIES LABELS "readme;integration"
                     WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/test_work)

# ---- benchmarks (not in a sanitizer build: timings under ASan mean nothing) ----
if(CYLHON_SANITIZE)
  set(bench_sources "")
else()
  file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/*_bench.cpp)
endif()
foreach(bench_source ${bench_sources})
  get_filename_component(bench_name ${bench_source} NAME_WE)
  add_executable(${bench_name} ${bench_source})
  target_include_directories(${bench_name} PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR})
  target_compile_options(${bench_name} PRIVATE ${CYLHON_WARNINGS})
  target_compile_definitions(${bench_name} PRIVATE CYLHON_DATA_DIR="${CYLHON_DATA_DIR}"
                             CYLHON_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  string(REGEX REPLACE "_bench$" "" bench_stage ${bench_name})
  if(TARGET cylhon_${bench_stage})
    set(bench_libs cylhon_${bench_stage})
  else()
    set(bench_libs ${CYLHON_LIBS})
  endif()
  target_link_libraries(${bench_name} PRIVATE ${bench_libs} benchmark::benchmark
                        cylhon_deps_pcl cylhon_deps_hdf5 embree ${OpenCV_LIBS})
endforeach()

# ---- the Python module (python/: pybind11, Debian's /usr/bin/python3; docs/python.md) ----
# Not in a sanitizer build: an instrumented module cannot load into an uninstrumented interpreter
# (the sanitizer runtime must be the first library a process loads).
if(NOT CYLHON_SANITIZE)
  add_subdirectory(python)
endif()
