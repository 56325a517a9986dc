find_package(GTest REQUIRED)
include(GoogleTest)

# Shared test helpers (in-process simulation, the ngspice runner).
file(GLOB support_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(gravelsim_test_support STATIC ${support_sources})
target_link_libraries(gravelsim_test_support PUBLIC gravelsim_core gravelsim_optimize GTest::gtest)
target_include_directories(gravelsim_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# Every test file under unit/, analytic/ and golden/ joins one test binary per folder.
foreach(suite unit analytic golden)
  file(GLOB_RECURSE suite_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/*.cpp)
  if(suite_sources)
    add_executable(gravelsim_${suite}_tests ${suite_sources})
    target_link_libraries(gravelsim_${suite}_tests PRIVATE gravelsim_test_support GTest::gtest GTest::gtest_main)
    target_include_directories(gravelsim_${suite}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(gravelsim_${suite}_tests PRIVATE
      GRAVELSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      GRAVELSIM_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/netlists"
      GRAVELSIM_EXECUTABLE="$<TARGET_FILE:gravelsim>")
    add_dependencies(gravelsim_${suite}_tests gravelsim)
    gtest_discover_tests(gravelsim_${suite}_tests DISCOVERY_TIMEOUT 60)
  endif()
endforeach()

# Every netlist under netlists/difftest/ (minimised failures of tools/difftest
# and the reproducers of "Core robustness and truth") against default, tight
# and, where they disagree, tighter ngspice, with the tester's own criterion
# (1e-3 of each signal's peak, floors 1e-5 V and 1e-9 A): each must pass.
# Skipped (exit 77) where ngspice is not installed.
# The tester runs under Debian's /usr/bin/python3 (its shebang), which has numpy.
file(GLOB difftest_regressions CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/netlists/difftest/*.cir)
if(difftest_regressions)
  add_test(NAME DifftestRegressions.EveryMinimisedFailure_AgreesWithTightNgspice
           COMMAND ${PROJECT_SOURCE_DIR}/tools/difftest --gravelsim $<TARGET_FILE:gravelsim>
                   --strict --jobs 2 --replay ${difftest_regressions})
  set_tests_properties(DifftestRegressions.EveryMinimisedFailure_AgreesWithTightNgspice PROPERTIES
                       SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()

# The model checks on correct netlists: `gravelsim check` over netlists/ and
# tests/netlists/ (not malformed/) gives no warning but those that are the
# point of a test (tools/check_quiet). And single-token typos in the node
# names of two of netlists/ (the full set: tools/mutation_typos, a few minutes)
# are caught in at least 95 % of the cases where they change the result.
add_test(NAME ModelChecks.CorrectNetlists_CheckWithoutAWarning
         COMMAND ${PROJECT_SOURCE_DIR}/tools/check_quiet --binary $<TARGET_FILE:gravelsim>
                 --allow "fmu/mass_damper.net:parameter 'tau' is never used"
                 --allow "golden/am_source.cir:AM's PHASEC (10) is ignored"
                 --allow "golden/peer_suite_forms.cir:is not modelled by gravelsim"
                 --allow "golden/peer_suite_forms.cir:of ngspice's .disto analysis"
                 --allow "golden/peer_suite_forms.cir:a zero resistance is taken as 1 mOhm"
                 --allow "golden/dialect_options_text.cir:after the number is not read"
                 --allow "golden/dialect_control_only.cir:in a .control block is not run by gravelsim")
add_test(NAME ModelChecks.NodeNameTypos_CaughtInAtLeast95PercentOfThoseThatChangeTheResult
         COMMAND ${PROJECT_SOURCE_DIR}/tools/mutation_typos --binary $<TARGET_FILE:gravelsim> --min-rate 95
                 ${PROJECT_SOURCE_DIR}/netlists/quarter_car.net ${PROJECT_SOURCE_DIR}/netlists/halfcar_wheels_linear.net)
set_tests_properties(ModelChecks.NodeNameTypos_CaughtInAtLeast95PercentOfThoseThatChangeTheResult PROPERTIES TIMEOUT 900)

# The network, its elements and the MNA equations never include the analyses,
# the elaboration or the driver (tools/check_layers names each offending include).
add_test(NAME Layers.EachLayerIncludesOnlyTheLayersItMayUse COMMAND ${PROJECT_SOURCE_DIR}/tools/check_layers)
