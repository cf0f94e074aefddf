cmake_minimum_required(VERSION 3.25)
project(zsm_pipeline VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ZSM_BUILD_TESTS "Build the GoogleTest suites" ON)
option(ZSM_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
set(ZSM_FIXTURES_DIR "${CMAKE_SOURCE_DIR}/../shared/fixtures" CACHE PATH
    "Reference fixtures made outside this project (librosa, Kaldi, OpenPose)")
if(ZSM_BUILD_TESTS AND NOT IS_DIRECTORY "${ZSM_FIXTURES_DIR}")
  message(WARNING "ZSM_FIXTURES_DIR=${ZSM_FIXTURES_DIR} is not a folder: the tests that compare with the "
                  "reference fixtures will fail saying so. Pass -DZSM_FIXTURES_DIR=<path to shared/fixtures>.")
endif()

# Sanitizers for our targets, e.g. -DZSM_SANITIZE=address,undefined (scripts/sanitize.sh builds the
# suites that do not link libtorch this way, in build-sanitize/). Set before any target is made, so
# every library, test and program of ours gets it; prebuilt dependencies are not instrumented.
set(ZSM_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list for our targets (empty: none)")
if(ZSM_SANITIZE)
  add_compile_options(-fsanitize=${ZSM_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${ZSM_SANITIZE})
endif()
option(ZSM_FUZZ "Build the libFuzzer targets under fuzz/ (clang only)" OFF)
if(ZSM_FUZZ)
  # Coverage instrumentation for libFuzzer in every library of ours; fuzz/ links the driver.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Warnings on for our code; dependencies' headers are included as SYSTEM so they stay quiet.
set(ZSM_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(TBB REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET
  libavformat libavcodec libavutil libswresample libswscale)
pkg_check_modules(FFTW3F REQUIRED IMPORTED_TARGET fftw3f)
pkg_check_modules(ESPEAK REQUIRED IMPORTED_TARGET espeak-ng)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
find_package(Torch REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)  # eval: symmetric eigen-decompositions (Frechet distance)

# HDF5's CMake module gives variables, not a target: wrap them once.
add_library(zsm_hdf5 INTERFACE)
target_include_directories(zsm_hdf5 SYSTEM INTERFACE ${HDF5_INCLUDE_DIRS})
target_link_libraries(zsm_hdf5 INTERFACE ${HDF5_LIBRARIES} ${HDF5_CXX_LIBRARIES})
target_compile_definitions(zsm_hdf5 INTERFACE ${HDF5_DEFINITIONS})

# Torch's targets carry their include dirs as non-system: re-export them as SYSTEM.
add_library(zsm_torch INTERFACE)
target_include_directories(zsm_torch SYSTEM INTERFACE ${TORCH_INCLUDE_DIRS})
target_link_libraries(zsm_torch INTERFACE ${TORCH_LIBRARIES})

add_library(zsm_opencv INTERFACE)
target_include_directories(zsm_opencv SYSTEM INTERFACE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(zsm_opencv INTERFACE ${OpenCV_LIBS})

# zsm_add_library(NAME DIR LIBS...): one static library per folder, all its .cpp files.
function(zsm_add_library name dir)
  file(GLOB _srcs CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/${dir}/*.cpp")
  if(NOT _srcs)  # a folder whose code has not landed yet
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${CMAKE_SOURCE_DIR})
    target_link_libraries(${name} INTERFACE ${ARGN})
    return()
  endif()
  add_library(${name} STATIC ${_srcs})
  target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${ZSM_WARNINGS})
  target_link_libraries(${name} PUBLIC ${ARGN})
endfunction()

add_subdirectory(core)
add_subdirectory(media)
add_subdirectory(storage)
add_subdirectory(pose)
add_subdirectory(eval)
add_subdirectory(study)
add_subdirectory(text)
add_subdirectory(render)
add_subdirectory(synth)
add_subdirectory(model)
add_subdirectory(nodes)
add_subdirectory(ingest_worker)
add_subdirectory(pipeline)
add_subdirectory(cli)

if(ZSM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ZSM_FUZZ)
  add_subdirectory(fuzz)
endif()
if(ZSM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
