add_executable(rsc rsc.cpp)
target_link_libraries(rsc PRIVATE rsc_compiler CLI11::CLI11)
rsc_warnings(rsc)
install(TARGETS rsc RUNTIME DESTINATION bin)
