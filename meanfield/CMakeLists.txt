add_library(granrheo_meanfield coulombian_rheology.cpp least_squares.cpp coulombian_fit.cpp
            force_distribution.cpp effective_friction.cpp mean_field_model.cpp flow_curve.cpp
            rigid_volume_imposed.cpp soft_particles.cpp dst_onset.cpp)
add_library(granrheo::meanfield ALIAS granrheo_meanfield)
target_link_libraries(granrheo_meanfield PUBLIC granrheo::contact Eigen3::Eigen Boost::headers)
# GCC 12 reports its own AVX-512 intrinsics (_mm512_undefined_pd) as "maybe uninitialized"
# once Eigen's packet code is inlined with -march=native; the warning is a false positive.
target_compile_options(granrheo_meanfield PUBLIC $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
