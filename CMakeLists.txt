cmake_minimum_required(VERSION 3.25)
project(millsim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(MILLSIM_WERROR "Treat compiler warnings as errors" OFF)
option(MILLSIM_BUILD_TESTS "Build unit and verification tests" ON)
option(MILLSIM_BUILD_BENCH "Build throughput benchmarks" ON)
# The sanitizer builds (presets asan, tsan, fuzz) turn these off to build only what they run: with
# all three OFF, only the library and the unit tests (and the fuzz replay test) are built.
option(MILLSIM_BUILD_APP "Build the millsim command line and its tests (label cli)" ON)
option(MILLSIM_BUILD_VERIFICATION "Build the verification tests (label verification)" ON)
option(MILLSIM_BUILD_FUZZERS "Build the libFuzzer targets tests/fuzz (clang; preset fuzz)" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(OpenMP REQUIRED)
find_package(MPI REQUIRED COMPONENTS CXX)  # runs over ranks: mpirun -np N millsim run (parallel/)
find_package(CLI11 REQUIRED)
find_package(ZLIB REQUIRED)  # CRC-32 of checkpoint files
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)

set(MILLSIM_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(MILLSIM_WERROR)
  list(APPEND MILLSIM_WARNINGS -Werror)
endif()

# One library; every module is a folder under src/millsim. New files are picked up automatically.
file(GLOB_RECURSE MILLSIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/millsim/*.cpp)
add_library(millsim_lib ${MILLSIM_SOURCES})
set_target_properties(millsim_lib PROPERTIES OUTPUT_NAME millsim)
target_include_directories(millsim_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(millsim_lib PRIVATE ${MILLSIM_WARNINGS})
target_compile_definitions(millsim_lib PUBLIC MILLSIM_VERSION="${PROJECT_VERSION}")
target_link_libraries(millsim_lib PUBLIC Eigen3::Eigen fmt::fmt spdlog::spdlog nlohmann_json::nlohmann_json
                                         OpenMP::OpenMP_CXX MPI::MPI_CXX PkgConfig::TOMLPP ZLIB::ZLIB)

if(MILLSIM_BUILD_APP)
  # The command line: main.cpp and one file per subcommand (app/commands.hpp).
  file(GLOB MILLSIM_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp)
  add_executable(millsim ${MILLSIM_APP_SOURCES})
  target_compile_options(millsim PRIVATE ${MILLSIM_WARNINGS})
  target_link_libraries(millsim PRIVATE millsim_lib CLI11::CLI11)
  target_compile_definitions(millsim PRIVATE MILLSIM_TOOLS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/tools")
endif()

if(MILLSIM_BUILD_TESTS OR MILLSIM_BUILD_FUZZERS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MILLSIM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
