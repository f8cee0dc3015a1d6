cmake_minimum_required(VERSION 3.25)
# idlc (Cyclone DDS) emits C, so the project is C and C++ from the start.
project(AutoDrone VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_SOURCE_DIR}/build/bin)

option(AUTODRONE_WERROR "Treat warnings as errors" OFF)
option(AUTODRONE_SANITIZE "Build with ASan and UBSan" OFF)
option(AUTODRONE_BUILD_TESTS "Build the tests" ON)
option(AUTODRONE_BUILD_BENCH "Build the benchmarks" ON)
option(AUTODRONE_FUZZ "Build the libFuzzer targets (clang; the fuzz preset)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

add_library(autodrone_warnings INTERFACE)
target_compile_options(autodrone_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(AUTODRONE_WERROR)
  target_compile_options(autodrone_warnings INTERFACE -Werror)
endif()
if(AUTODRONE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "AUTODRONE_FUZZ needs clang (cmake --preset fuzz sets it)")
  endif()
  # Everything fuzzed is instrumented for coverage and checked by ASan + UBSan.
  add_compile_options(-fsanitize=address,undefined,fuzzer-no-link -fno-omit-frame-pointer -fno-sanitize-recover=undefined
                      -fsanitize-coverage-ignorelist=${PROJECT_SOURCE_DIR}/tests/fuzz/coverage-ignore.txt)
  add_link_options(-fsanitize=address,undefined)
endif()
if(AUTODRONE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(CycloneDDS 0.10 REQUIRED)  # the C API; idlc_generate comes with it

# Dependency direction (DEVELOPERS.md): planner <- sim <- server; idl <- server, clients.
add_subdirectory(planner)
add_subdirectory(sim)
add_subdirectory(idl)
add_subdirectory(server)
add_subdirectory(clients)
add_subdirectory(apps)
add_subdirectory(tools)

if(AUTODRONE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(AUTODRONE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(AUTODRONE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
