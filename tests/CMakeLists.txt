# Each area keeps its own tests/<area>/CMakeLists.txt.
foreach(area lang ltlf world motion game emit runtime sim e2e)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
