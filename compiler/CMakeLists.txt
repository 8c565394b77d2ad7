# One static library per stage (each owned by its directory), composed into rsc_compiler.
add_subdirectory(world)
add_subdirectory(motion)
add_subdirectory(dfa)
add_subdirectory(game)
add_subdirectory(emit)
add_subdirectory(sim)
add_subdirectory(driver)
