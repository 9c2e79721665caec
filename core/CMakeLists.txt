add_library(granrheo_core toml_reader.cpp atomic_file.cpp box.cpp cell_list.cpp event_driven_engine.cpp prefetch.cpp neighbor_list.cpp particles.cpp packing.cpp overlap_relaxation.cpp)
add_library(granrheo::core ALIAS granrheo_core)
target_include_directories(granrheo_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(granrheo_core PUBLIC OpenMP::OpenMP_CXX)
target_link_libraries(granrheo_core PUBLIC tomlplusplus::tomlplusplus)

# The HDF5 layer of every file granrheo writes (fixed-length strings, checksums, atomic replace).
add_library(granrheo_h5 h5_layer.cpp)
add_library(granrheo::h5 ALIAS granrheo_h5)
target_include_directories(granrheo_h5 PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(granrheo_h5 PUBLIC granrheo::core hdf5::hdf5_cpp hdf5::hdf5)
