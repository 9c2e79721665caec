add_library(granrheo_core box.cpp cell_list.cpp event_driven_engine.cpp neighbor_list.cpp particles.cpp packing.cpp overlap_relaxation.cpp)
add_library(granrheo::core ALIAS granrheo_core)
target_include_directories(granrheo_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(granrheo_core PUBLIC OpenMP::OpenMP_CXX)
