add_executable(granrheo granrheo/main.cpp bench/bench_command.cpp)
target_include_directories(granrheo PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(granrheo PRIVATE granrheo::contact CLI11::CLI11)
