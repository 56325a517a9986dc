cmake_minimum_required(VERSION 3.25)
project(gravelsim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GRAVELSIM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GRAVELSIM_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer (tools/sanitize)" OFF)
option(GRAVELSIM_FUZZ "Build the libFuzzer target fuzz_netlist, sanitized (clang only; tools/fuzz)" OFF)
option(GRAVELSIM_WITH_MPI "Spread gravelsim sweep over the ranks of an MPI job (Debian: libopenmpi-dev)" OFF)
option(GRAVELSIM_PYTHON "Build the Python extension gravelsim._core (pip install . turns it on)" OFF)

# Sanitized builds stop at the first report: a finding must fail the run, not scroll past.
if(GRAVELSIM_SANITIZE OR GRAVELSIM_FUZZ)
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all)
endif()
if(GRAVELSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GRAVELSIM_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage instrumentation for the library; only the fuzz target links libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SUNDIALS 6 REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)

# One library holds the whole pipeline; the executable is a thin command line over it.
file(GLOB_RECURSE GRAVELSIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER GRAVELSIM_SOURCES EXCLUDE REGEX "/src/cli/")
# The sweep's MPI ranks: the real thing only with the option, else a stub that says so.
if(GRAVELSIM_WITH_MPI)
  # Only MPI's C interface is used; skip the deprecated C++ bindings.
  set(MPI_CXX_SKIP_MPICXX ON)
  find_package(MPI REQUIRED COMPONENTS CXX)
  list(FILTER GRAVELSIM_SOURCES EXCLUDE REGEX "/src/driver/sweep_ranks_none\\.cpp$")
else()
  list(FILTER GRAVELSIM_SOURCES EXCLUDE REGEX "/src/driver/sweep_ranks_mpi\\.cpp$")
endif()
add_library(gravelsim_core STATIC ${GRAVELSIM_SOURCES})
target_include_directories(gravelsim_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(gravelsim_core PRIVATE -Wall -Wextra -Wpedantic)
target_compile_definitions(gravelsim_core PUBLIC GRAVELSIM_VERSION="${PROJECT_VERSION}")
target_link_libraries(gravelsim_core PUBLIC
  Eigen3::Eigen fmt::fmt
  SUNDIALS::idas_shared SUNDIALS::nvecserial_shared
  SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared
  SUNDIALS::sunmatrixsparse_shared SUNDIALS::sunlinsolklu_shared)
if(GRAVELSIM_WITH_MPI)
  target_link_libraries(gravelsim_core PUBLIC MPI::MPI_CXX)
  target_compile_definitions(gravelsim_core PUBLIC GRAVELSIM_WITH_MPI=1)
endif()

# The Python package's one binding file over the same library (pyproject.toml,
# python/gravelsim); the module links the library in.
if(GRAVELSIM_PYTHON)
  set_target_properties(gravelsim_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
  find_package(Python 3.9 COMPONENTS Interpreter Development.Module REQUIRED)
  execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                  OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_ROOT)
  find_package(nanobind CONFIG REQUIRED)
  nanobind_add_module(_core NB_STATIC ${CMAKE_CURRENT_SOURCE_DIR}/python/_core.cpp)
  target_link_libraries(_core PRIVATE gravelsim_core)
  install(TARGETS _core LIBRARY DESTINATION gravelsim)
endif()

file(GLOB_RECURSE GRAVELSIM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/*.cpp)
add_executable(gravelsim ${GRAVELSIM_CLI_SOURCES})
target_compile_options(gravelsim PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(gravelsim PRIVATE gravelsim_core CLI11::CLI11)

if(GRAVELSIM_FUZZ)
  # Netlist text -> lexer, parser, expressions, elaborator, topology check (tests/fuzz).
  add_executable(fuzz_netlist ${CMAKE_CURRENT_SOURCE_DIR}/tests/fuzz/fuzz_netlist.cpp)
  target_link_libraries(fuzz_netlist PRIVATE gravelsim_core)
  target_compile_options(fuzz_netlist PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_netlist PRIVATE -fsanitize=fuzzer)
endif()

if(GRAVELSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Micro-benchmarks (tools/microbench): optional, only where Google Benchmark is installed.
option(GRAVELSIM_BUILD_MICROBENCH "Build the Google Benchmark micro-benchmarks if the library is found" ON)
if(GRAVELSIM_BUILD_MICROBENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(tools/microbench)
  else()
    message(STATUS "Google Benchmark not found: tools/microbench is not built (Debian: libbenchmark-dev)")
  endif()
endif()
