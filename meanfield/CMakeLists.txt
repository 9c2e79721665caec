add_library(granrheo_meanfield coulombian_rheology.cpp least_squares.cpp coulombian_fit.cpp
            force_distribution.cpp effective_friction.cpp mean_field_model.cpp flow_curve.cpp
            rigid_volume_imposed.cpp soft_particles.cpp dst_onset.cpp synthetic_runs.cpp
            rheology_set.cpp fit_uncertainty.cpp force_statistics_set.cpp measured_onset.cpp)
add_library(granrheo::meanfield ALIAS granrheo_meanfield)
target_link_libraries(granrheo_meanfield PUBLIC granrheo::contact Eigen3::Eigen Boost::headers)
