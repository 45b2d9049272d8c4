# The on-demand GUI soak (scripts/soak.sh --gui). Not built by default (the README test
# command's build stays lean) and not registered with ctest: it runs for ten minutes.
add_executable(soak_gui EXCLUDE_FROM_ALL soak_gui.cpp)
target_link_libraries(soak_gui PRIVATE s4d_app Qt6::Test)
