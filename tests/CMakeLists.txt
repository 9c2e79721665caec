# One Catch2 binary per module. The default ctest run excludes tests tagged [slow];
# `ctest -L slow` runs those; `ctest -L unit` runs the unit tests alone (the sanitizer run).
function(granrheo_test_binary name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE Catch2::Catch2 granrheo::contact)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  add_test(NAME ${name} COMMAND ${name} "~[slow]")
  set_tests_properties(${name} PROPERTIES LABELS unit)
  if(GRANRHEO_SANITIZE)
    set_tests_properties(${name} PROPERTIES
                         ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
  endif()
  add_test(NAME ${name}_slow COMMAND ${name} "[slow]")
  set_tests_properties(${name}_slow PROPERTIES LABELS slow)
endfunction()

granrheo_test_binary(test_core main.cpp core/test_box_and_lists.cpp core/test_engine.cpp
                     core/test_event_driven.cpp core/test_event_queue.cpp core/test_packing.cpp
                     core/test_contact_dynamics.cpp core/test_simd.cpp)
granrheo_test_binary(test_contact main.cpp contact/test_laws.cpp contact/test_collisions.cpp
                     contact/test_table_friction.cpp contact/test_rough_collision.cpp
                     contact/test_speed_friction.cpp contact/test_friction_registry.cpp)
granrheo_test_binary(test_meanfield main.cpp meanfield/test_coulombian_laws.cpp
                     meanfield/test_effective_friction.cpp meanfield/test_volume_imposed.cpp
                     meanfield/test_soft_particles.cpp meanfield/test_fit.cpp meanfield/test_rheology_set.cpp
                     meanfield/test_force_statistics_set.cpp meanfield/test_measured_onset.cpp)
target_link_libraries(test_meanfield PRIVATE granrheo::meanfield)

add_test(NAME cli_bad_input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_bad_input.sh $<TARGET_FILE:granrheo>)
add_test(NAME cli_meanfield_bad_input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_meanfield_bad_input.sh $<TARGET_FILE:granrheo>)

granrheo_test_binary(test_rheometer_io main.cpp rheometer/test_scene.cpp rheometer/test_run_file.cpp
                     rheometer/test_engine_capabilities.cpp
                     rheometer/test_fuzz_inputs.cpp)
target_link_libraries(test_rheometer_io PRIVATE granrheo::rheometer_io)

granrheo_test_binary(test_rheometer main.cpp rheometer/test_building_blocks.cpp
                     rheometer/test_shear_cell.cpp rheometer/test_rigid_shear.cpp
                     rheometer/test_fuzz_checkpoints.cpp rheometer/test_table_law.cpp
                     rheometer/test_contact_dynamics_shear.cpp)
target_link_libraries(test_rheometer PRIVATE granrheo::rheometer granrheo::meanfield)
add_test(NAME cli_scene_bad_input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_scene_bad_input.sh $<TARGET_FILE:granrheo>)
add_test(NAME cli_sweep COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_sweep.sh $<TARGET_FILE:granrheo>)
add_test(NAME cli_python COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_python.sh $<TARGET_FILE:granrheo>)
add_test(NAME cli_figures COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_figures.sh $<TARGET_FILE:granrheo>)
add_test(NAME cli_run COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_run.sh $<TARGET_FILE:granrheo>)
add_test(NAME cli_checkpoint COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_checkpoint.sh $<TARGET_FILE:granrheo>)

granrheo_test_binary(test_network main.cpp network/test_contact_graph.cpp network/test_structure.cpp
                     network/test_force_statistics.cpp network/test_no_graph_work.cpp)
target_link_libraries(test_network PRIVATE granrheo::network granrheo::rheometer granrheo::meanfield)
# Numerical hard cases of SPEC §8, one file per case (tests/hard_cases/README.md).
granrheo_test_binary(test_hard_cases main.cpp hard_cases/sharp_friction_transition.cpp
                     hard_cases/stiff_grains.cpp hard_cases/above_jamming.cpp
                     hard_cases/elastic_regime.cpp hard_cases/large_initial_overlap.cpp
                     hard_cases/grazing_collisions.cpp hard_cases/fast_periodic_crossing.cpp
                     hard_cases/light_plate.cpp hard_cases/inelastic_collapse.cpp
                     hard_cases/non_finite_input.cpp hard_cases/contact_dynamics_cases.cpp)
target_link_libraries(test_hard_cases PRIVATE granrheo::rheometer granrheo::meanfield)
# Beyond the paper's drives: imposed shear stress (tests/drives/).
granrheo_test_binary(test_drives main.cpp drives/test_stress_imposed.cpp drives/test_speed_dependent_friction.cpp
                     drives/test_lees_edwards.cpp)
target_link_libraries(test_drives PRIVATE granrheo::rheometer)
add_test(NAME cli_network COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_network.sh $<TARGET_FILE:granrheo>)
add_test(NAME cli_hdf5_types COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_hdf5_types.sh $<TARGET_FILE:granrheo>)
# What accuracy costs (docs/accuracy.md): error model, cost model, knobs and targets, skin.
granrheo_test_binary(test_accuracy main.cpp accuracy/test_error_model.cpp accuracy/test_cost_model.cpp
                     accuracy/test_knobs_and_targets.cpp accuracy/test_skin_invariance.cpp)
target_link_libraries(test_accuracy PRIVATE granrheo::accuracy granrheo::rheometer)
add_test(NAME cli_accuracy COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_accuracy.sh $<TARGET_FILE:granrheo>)
# Siconos Numerics' fc3d NSGS is the oracle of the contact-dynamics solver (apps/bench/siconos_nsgs.hpp).
granrheo_test_binary(test_siconos_oracle main.cpp core/test_contact_dynamics_siconos.cpp)
target_link_libraries(test_siconos_oracle PRIVATE granrheo::siconos_bridge)
add_test(NAME cli_bench_cd_siconos COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_bench_cd_siconos.sh $<TARGET_FILE:bench_cd_siconos>)

# The Python API (python/, docs/python.md) with pytest from Debian, against the build's module
# and executable.
if(TARGET granrheo_python)
  add_test(NAME python_api COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_api PROPERTIES
                       ENVIRONMENT "PYTHONPATH=${GRANRHEO_PYTHON_DIR};GRANRHEO_EXECUTABLE=$<TARGET_FILE:granrheo>"
                       LABELS python)
endif()
