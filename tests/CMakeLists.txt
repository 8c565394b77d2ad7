# Each area keeps its own tests/<area>/CMakeLists.txt. Tests may include any header of the
# tree (tests/... helpers, stage internals); stage libraries see only what they link.
include_directories(${PROJECT_SOURCE_DIR})
foreach(area lang ltlf world motion game runtime planning sim driver e2e docs)
  add_subdirectory(${area})
endforeach()
