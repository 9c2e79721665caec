# What accuracy costs (docs/accuracy.md): knobs, fronts, binary collisions, error targets; a
# library so that the tests reach it.
add_library(granrheo_accuracy STATIC accuracy/knobs.cpp accuracy/accuracy_analysis.cpp accuracy/collision_errors.cpp
            accuracy/targets.cpp)
add_library(granrheo::accuracy ALIAS granrheo_accuracy)
target_include_directories(granrheo_accuracy PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(granrheo_accuracy PUBLIC granrheo::rheometer granrheo::contact)
target_compile_definitions(granrheo_accuracy PRIVATE GRANRHEO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Every command as a library: the executable is its main(), the Python module (python/) calls
# the same code.
add_library(granrheo_cli STATIC accuracy/accuracy_command.cpp bench/bench_command.cpp bench/rigid_bench.cpp bench/calibrate.cpp
            meanfield/meanfield_command.cpp meanfield/data_files.cpp meanfield/model_setup.cpp
            run/run_command.cpp run/run_and_write.cpp run/export_lammps.cpp
            network/network_command.cpp network/run_snapshots.cpp network/friction_comparison.cpp
            network/network_file.cpp network/run_analysis.cpp
            sweep/sweep_spec.cpp sweep/sweep_runner.cpp sweep/sweep_index.cpp
            sweep/sweep_command.cpp sweep/work_queue.cpp common/python.cpp
            figures/figure_data.cpp figures/figure_support.cpp figures/figure_command.cpp
            figures/fig1.cpp figures/fig2.cpp figures/fig3.cpp figures/fig4.cpp figures/fig5.cpp
            figures/s_curve.cpp figures/phi_calibration.cpp figures/dst_onset.cpp)
add_library(granrheo::cli ALIAS granrheo_cli)
target_include_directories(granrheo_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(granrheo_cli PUBLIC granrheo::accuracy tomlplusplus::tomlplusplus granrheo::contact granrheo::meanfield
                      granrheo::rheometer granrheo::network CLI11::CLI11 hdf5::hdf5_cpp hdf5::hdf5)
target_compile_definitions(granrheo_cli PRIVATE GRANRHEO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Figures describe panels and series with designated initializers that leave the other
# members at their defaults; -Wextra would flag every omitted member.
target_compile_options(granrheo_cli PRIVATE -Wno-missing-field-initializers)

# Sweeps across MPI ranks (mpirun -np N granrheo sweep ...): OpenMPI from Debian.
find_package(MPI COMPONENTS CXX)
if(MPI_CXX_FOUND)
  target_link_libraries(granrheo_cli PUBLIC MPI::MPI_CXX)
  target_compile_definitions(granrheo_cli PRIVATE GRANRHEO_HAVE_MPI)
endif()

# Siconos Numerics (Debian libsiconos-numerics-dev, installed by setup.sh): the reference
# frictional-contact solver of the tests and of the solver benchmark. Its CMake package needs
# the whole of Siconos: found by path instead.
find_path(SICONOS_NUMERICS_INCLUDE_DIR NAMES siconos/numerics/FrictionContactProblem.h)
find_library(SICONOS_NUMERICS_LIBRARY NAMES siconos_numerics)
if(NOT SICONOS_NUMERICS_INCLUDE_DIR OR NOT SICONOS_NUMERICS_LIBRARY)
  message(FATAL_ERROR "Siconos Numerics not found: apt-get install libsiconos-numerics-dev (setup.sh does)")
endif()
add_library(granrheo_siconos_bridge STATIC bench/siconos_nsgs.cpp)
add_library(granrheo::siconos_bridge ALIAS granrheo_siconos_bridge)
target_include_directories(granrheo_siconos_bridge PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(granrheo_siconos_bridge PRIVATE ${SICONOS_NUMERICS_INCLUDE_DIR}/siconos)
target_link_libraries(granrheo_siconos_bridge PUBLIC granrheo::core ${SICONOS_NUMERICS_LIBRARY})
# Contact dynamics' solver against Siconos' NSGS on the same problems (docs/contact_dynamics.md).
add_executable(bench_cd_siconos bench/cd_siconos_bench.cpp)
target_link_libraries(bench_cd_siconos PRIVATE granrheo::siconos_bridge granrheo::contact)

add_executable(granrheo granrheo/main.cpp)
target_link_libraries(granrheo PRIVATE granrheo::cli)
