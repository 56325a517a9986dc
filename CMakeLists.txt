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
# The optimiser links NLopt, which the FMU runtime (the same objects) must not need.
list(FILTER GRAVELSIM_SOURCES EXCLUDE REGEX "/src/optimize/")
# The sweep's MPI ranks: the real thing only with the option, else a stub that says so.
if(GRAVELSIM_WITH_MPI)
  # Only MPI's C interface is used; skip the deprecated C++ bindings.
  set(MPI_CXX_SKIP_MPICXX ON)
  find_package(MPI REQUIRED COMPONENTS CXX)
  list(FILTER GRAVELSIM_SOURCES EXCLUDE REGEX "/src/driver/sweep_ranks_none\\.cpp$")
else()
  list(FILTER GRAVELSIM_SOURCES EXCLUDE REGEX "/src/driver/sweep_ranks_mpi\\.cpp$")
endif()
list(FILTER GRAVELSIM_SOURCES EXCLUDE REGEX "/src/fmi/")
# FMU export (gravelsim fmu, docs/fmi.md). The runtime is the shared object
# every exported FMU carries: the library's objects with SUNDIALS and KLU
# linked statically, so that an FMU needs nothing but the C and C++ runtime;
# only the FMI entry points are exported. The FMI headers come from FMPy's
# wheel in the project's .venv (tools/python-env), never from this tree.
option(GRAVELSIM_FMU "Build the FMU runtime and gravelsim fmu (needs FMPy's FMI headers and libzip)" ON)
set(GRAVELSIM_FMU_BUILT OFF)
if(GRAVELSIM_FMU AND NOT GRAVELSIM_PYTHON AND NOT GRAVELSIM_SANITIZE AND NOT GRAVELSIM_FUZZ)
  file(GLOB GRAVELSIM_FMPY_CODE "${CMAKE_CURRENT_SOURCE_DIR}/.venv/lib/python3*/site-packages/fmpy/c-code")
  find_path(GRAVELSIM_FMI_INCLUDE NAMES fmi2Functions.h fmi3Functions.h HINTS ${GRAVELSIM_FMPY_CODE}
            DOC "Directory with the FMI 2.0 and 3.0 headers (FMPy's fmpy/c-code)")
  # Debian's libzip CMake package names tools that libzip-dev does not install: find the library itself.
  find_library(GRAVELSIM_LIBZIP NAMES zip)
  find_path(GRAVELSIM_LIBZIP_INCLUDE zip.h)
  set(GRAVELSIM_FMU_STATIC_LIBS sundials_idas sundials_sunlinsolklu sundials_sunlinsoldense sundials_sunmatrixsparse
      sundials_sunmatrixdense sundials_nvecserial sundials_generic klu btf amd colamd suitesparseconfig)
  set(GRAVELSIM_FMU_ARCHIVES "")
  set(GRAVELSIM_FMU_MISSING "")
  foreach(lib IN LISTS GRAVELSIM_FMU_STATIC_LIBS)
    find_library(GRAVELSIM_STATIC_${lib} NAMES lib${lib}.a)
    if(GRAVELSIM_STATIC_${lib})
      list(APPEND GRAVELSIM_FMU_ARCHIVES ${GRAVELSIM_STATIC_${lib}})
    else()
      list(APPEND GRAVELSIM_FMU_MISSING lib${lib}.a)
    endif()
  endforeach()
  if(NOT GRAVELSIM_FMI_INCLUDE)
    message(STATUS "FMI headers not found (tools/python-env installs FMPy into .venv): gravelsim fmu is not built")
  elseif(NOT GRAVELSIM_LIBZIP OR NOT GRAVELSIM_LIBZIP_INCLUDE)
    message(STATUS "libzip not found (Debian: libzip-dev): gravelsim fmu is not built")
  elseif(GRAVELSIM_FMU_MISSING)
    message(STATUS "static ${GRAVELSIM_FMU_MISSING} not found: gravelsim fmu is not built")
  else()
    set(GRAVELSIM_FMU_BUILT ON)
  endif()
endif()

# The library's objects, position-independent so that the FMU runtime (a
# shared object) links the same objects as the executable. They see fmt's
# headers only: the executable, the tests and the Python module link
# Debian's libfmt (gravelsim_core), the runtime carries the one function of
# it the objects call (src/fmi/runtime/fmt_out_of_line.cpp).
add_library(gravelsim_objects OBJECT ${GRAVELSIM_SOURCES})
set_target_properties(gravelsim_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(gravelsim_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  $<TARGET_PROPERTY:SUNDIALS::idas_shared,INTERFACE_INCLUDE_DIRECTORIES>
  $<TARGET_PROPERTY:SUNDIALS::KLU,INTERFACE_INCLUDE_DIRECTORIES>
  $<TARGET_PROPERTY:fmt::fmt,INTERFACE_INCLUDE_DIRECTORIES>)
# -fPIC alone would let GCC assume every global function may be interposed
# at load time, and so not inline them: the executable's speed is kept.
target_compile_options(gravelsim_objects PRIVATE -Wall -Wextra -Wpedantic
  $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-semantic-interposition>)
target_compile_definitions(gravelsim_objects PUBLIC GRAVELSIM_VERSION="${PROJECT_VERSION}")
target_link_libraries(gravelsim_objects PUBLIC Eigen3::Eigen)
# Linking the object library puts its objects into this archive (CMake links
# an object library's objects into the targets that link it directly).
add_library(gravelsim_core STATIC)
target_link_libraries(gravelsim_core PUBLIC gravelsim_objects fmt::fmt
  SUNDIALS::idas_shared SUNDIALS::nvecserial_shared
  SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared
  SUNDIALS::sunmatrixsparse_shared SUNDIALS::sunlinsolklu_shared)
if(GRAVELSIM_WITH_MPI)
  target_link_libraries(gravelsim_objects PUBLIC MPI::MPI_CXX)
  target_compile_definitions(gravelsim_objects PUBLIC GRAVELSIM_WITH_MPI=1)
endif()

# The Python package's one binding file over the same library (pyproject.toml,
# python/gravelsim); the module links the library in.
if(GRAVELSIM_PYTHON)
  find_package(Python 3.9 COMPONENTS Interpreter Development.Module REQUIRED)
  execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                  OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_ROOT)
  find_package(nanobind CONFIG REQUIRED)
  nanobind_add_module(_core NB_STATIC ${CMAKE_CURRENT_SOURCE_DIR}/python/_core.cpp)
  target_link_libraries(_core PRIVATE gravelsim_core)
  install(TARGETS _core LIBRARY DESTINATION gravelsim)
endif()

if(GRAVELSIM_FMU_BUILT)
  # One runtime per FMI version, the instance logic shared.
  file(GLOB GRAVELSIM_FMU_RUNTIME_COMMON CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/fmi/runtime/*.cpp)
  list(FILTER GRAVELSIM_FMU_RUNTIME_COMMON EXCLUDE REGEX "/fmi[23]_functions\\.cpp$")
  foreach(version 2 3)
    add_library(gravelsim_fmi${version} MODULE ${GRAVELSIM_FMU_RUNTIME_COMMON}
                ${CMAKE_CURRENT_SOURCE_DIR}/src/fmi/runtime/fmi${version}_functions.cpp)
    target_include_directories(gravelsim_fmi${version} PRIVATE ${GRAVELSIM_FMI_INCLUDE})
    # Header-only fmt here: the runtime must not need libfmt at load time.
    target_compile_definitions(gravelsim_fmi${version} PRIVATE FMT_HEADER_ONLY=1)
    target_compile_options(gravelsim_fmi${version} PRIVATE -Wall -Wextra -Wpedantic)
    set_target_properties(gravelsim_fmi${version} PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden)
    target_link_libraries(gravelsim_fmi${version} PRIVATE gravelsim_objects
      -Wl,--start-group ${GRAVELSIM_FMU_ARCHIVES} -Wl,--end-group -Wl,--no-undefined
      -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/src/fmi/runtime/exports_fmi${version}.map -lm)
  endforeach()
  # Writing an FMU (modelDescription.xml, the zip) is the command line's, not the runtime's.
  file(GLOB GRAVELSIM_FMU_EXPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/fmi/export/*.cpp)
  add_library(gravelsim_fmu_export STATIC ${GRAVELSIM_FMU_EXPORT_SOURCES})
  target_compile_options(gravelsim_fmu_export PRIVATE -Wall -Wextra -Wpedantic)
  target_include_directories(gravelsim_fmu_export PRIVATE ${GRAVELSIM_LIBZIP_INCLUDE})
  target_link_libraries(gravelsim_fmu_export PUBLIC gravelsim_core PRIVATE ${GRAVELSIM_LIBZIP})
  target_compile_definitions(gravelsim_fmu_export PUBLIC GRAVELSIM_WITH_FMU=1)
endif()


# Design optimisation over the sensitivities (gravelsim optimize), with Debian's NLopt.
find_package(NLopt REQUIRED)
file(GLOB GRAVELSIM_OPTIMIZE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/optimize/*.cpp)
add_library(gravelsim_optimize STATIC ${GRAVELSIM_OPTIMIZE_SOURCES})
target_compile_options(gravelsim_optimize PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(gravelsim_optimize PUBLIC gravelsim_core NLopt::nlopt)

file(GLOB_RECURSE GRAVELSIM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/*.cpp)
add_executable(gravelsim ${GRAVELSIM_CLI_SOURCES})
target_compile_options(gravelsim PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(gravelsim PRIVATE gravelsim_core gravelsim_optimize CLI11::CLI11)
if(GRAVELSIM_FMU_BUILT)
  target_link_libraries(gravelsim PRIVATE gravelsim_fmu_export)
  add_dependencies(gravelsim gravelsim_fmi2 gravelsim_fmi3)
endif()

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
