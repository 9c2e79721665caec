# Scene files and result files (TOML in, HDF5/XDMF out), and what each engine can run: no
# simulation code.
add_library(granrheo_rheometer_io scene.cpp scene_sections.cpp run_file.cpp checkpoint_archive.cpp engine_capabilities.cpp)
add_library(granrheo::rheometer_io ALIAS granrheo_rheometer_io)
target_include_directories(granrheo_rheometer_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(granrheo_rheometer_io PUBLIC granrheo::contact granrheo::h5
                      PRIVATE tomlplusplus::tomlplusplus hdf5::hdf5_cpp hdf5::hdf5)

# The shear cell: the one shear loop, its engines and drives, observables and analysis.
add_library(granrheo_rheometer
            shear_loop.cpp soft_shear_engine.cpp rigid_shear_engine.cpp contact_dynamics_shear_engine.cpp engine_choice.cpp
            drives/make_drives.cpp drives/pressure_plate.cpp drives/stress_plate.cpp drives/pressure_lees_edwards.cpp
            shear_cell.cpp plates.cpp wall_servo.cpp observables.cpp scene_physics.cpp run_outcome.cpp
            sample_series.cpp statistics.cpp steady_state.cpp restart.cpp interrupt.cpp checkpoint_file.cpp
            run_cost.cpp error_model.cpp target_error.cpp)
add_library(granrheo::rheometer ALIAS granrheo_rheometer)
target_link_libraries(granrheo_rheometer PUBLIC granrheo::rheometer_io granrheo::contact
                      PRIVATE tomlplusplus::tomlplusplus SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
                              SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared
                              SUNDIALS::sunnonlinsolfixedpoint_shared)
add_dependencies(granrheo_rheometer granrheo_version)
target_include_directories(granrheo_rheometer PRIVATE ${CMAKE_BINARY_DIR}/generated)
