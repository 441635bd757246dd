# Each test area joins as soon as it has a CMakeLists.txt.
foreach(dir core eval transport launch nodes closed_loop integration bridge rogue security deploy fleet)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
