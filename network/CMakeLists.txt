# Contact network of a snapshot (Boost.Graph, header-only) and its observables (SPEC §5).
add_library(granrheo_network contact_graph.cpp contact_sample.cpp force_histogram.cpp
            exponential_tail.cpp force_statistics.cpp friction_statistics.cpp coordination.cpp
            strong_network.cpp fabric.cpp network_options.cpp network_summary.cpp)
add_library(granrheo::network ALIAS granrheo_network)
target_include_directories(granrheo_network PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(granrheo_network PUBLIC granrheo::rheometer_io Boost::headers
                      PRIVATE Eigen3::Eigen)
