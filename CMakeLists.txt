cmake_minimum_required(VERSION 3.25)
project(Incise VERSION 0.1 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(INCISE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(INCISE_WITH_GLFW "Build the GLFW window backend" ON)
option(INCISE_WITH_EGL "Build the EGL headless backend" ON)
# The libFuzzer harnesses of fuzz/ (docs/fuzzing.md): clang++-14 only, a build folder of its own.
option(INCISE_FUZZ "Build the libFuzzer harnesses (needs clang++-14; -fsanitize=fuzzer,address,undefined)" OFF)

# Warnings for our own targets only (third-party headers are SYSTEM).
add_library(incise_warnings INTERFACE)
target_compile_options(incise_warnings INTERFACE -Wall -Wextra -Wpedantic $<$<CXX_COMPILER_ID:GNU>:-Wshadow=local>
  -Wno-missing-field-initializers)
# CI builds with warnings as errors (.ci/run sets INCISE_WERROR). GCC 12's -Wmaybe-uninitialized and
# -Wrestrict fire inside libstdc++ (std::regex, std::string) on correct code, so they stay warnings.
option(INCISE_WERROR "Treat compiler warnings as errors" OFF)
if(INCISE_WERROR)
  target_compile_options(incise_warnings INTERFACE -Werror
    $<$<CXX_COMPILER_ID:GNU>:-Wno-error=maybe-uninitialized -Wno-error=restrict>)
endif()
if(INCISE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(INCISE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "INCISE_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(Dependencies)
include(EmbedShaders)

# Where the shared real data lives (read in place, never copied).
set(INCISE_SHARED_DATA "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data" CACHE PATH "Shared real data folder")

enable_testing()
add_subdirectory(io)
add_subdirectory(segmentation)
add_subdirectory(render)
add_subdirectory(app)
add_subdirectory(fuzz)
add_subdirectory(tests)
add_subdirectory(bench)
