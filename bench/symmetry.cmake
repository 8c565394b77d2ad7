# Canonical form of interchangeable objects (docs/semantics.md "Symmetry"): see bench/symmetry_canonical.cpp.
add_executable(symmetry_canonical ${CMAKE_CURRENT_SOURCE_DIR}/symmetry_canonical.cpp)
target_link_libraries(symmetry_canonical PRIVATE rsc_game)
rsc_warnings(symmetry_canonical)
