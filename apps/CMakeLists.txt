add_executable(granrheo granrheo/main.cpp bench/bench_command.cpp meanfield/meanfield_command.cpp
               meanfield/data_files.cpp
               run/run_command.cpp run/export_lammps.cpp)
target_include_directories(granrheo PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(granrheo PRIVATE granrheo::contact granrheo::meanfield granrheo::rheometer CLI11::CLI11)
