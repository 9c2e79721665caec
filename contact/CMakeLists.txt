add_library(granrheo_contact friction_registry.cpp material.cpp restitution.cpp model_choice.cpp rough_collision.cpp nonsmooth_contact.cpp)
add_library(granrheo::contact ALIAS granrheo_contact)
target_link_libraries(granrheo_contact PUBLIC granrheo::core)
