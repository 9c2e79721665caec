add_executable(granrheo granrheo/main.cpp bench/bench_command.cpp meanfield/meanfield_command.cpp
               meanfield/data_files.cpp)
target_include_directories(granrheo PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(granrheo PRIVATE granrheo::contact granrheo::meanfield CLI11::CLI11)
