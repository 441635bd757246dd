# The wire contract, compiled at build time for both vendors into separate directories (both generators
# write NAME.h). Nothing generated is committed.
find_package(CycloneDDS REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_program(DTRRT_IDLC idlc REQUIRED)            # from cyclonedds-tools
find_program(DTRRT_FASTDDSGEN fastddsgen REQUIRED)

set(idl_names builtin_interfaces std_msgs geometry_msgs nav_msgs map_msgs sensor_msgs dtrrt_msgs)
set(idl_files "")
foreach(name IN LISTS idl_names)
  list(APPEND idl_files ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl)
endforeach()

# Cyclone DDS: C, all types final (the IDL says @final too).
set(cyc_dir ${CMAKE_CURRENT_BINARY_DIR}/cyclonedds)
set(cyc_sources "")
foreach(name IN LISTS idl_names)
  add_custom_command(
    OUTPUT ${cyc_dir}/${name}.c ${cyc_dir}/${name}.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${cyc_dir}
    COMMAND ${DTRRT_IDLC} -x final -I ${CMAKE_CURRENT_SOURCE_DIR} -o ${cyc_dir} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl
    DEPENDS ${idl_files}
    COMMENT "idlc ${name}.idl")
  list(APPEND cyc_sources ${cyc_dir}/${name}.c)
endforeach()
add_library(dtrrt_idl_cyclonedds STATIC ${cyc_sources})
target_include_directories(dtrrt_idl_cyclonedds SYSTEM PUBLIC ${cyc_dir})
target_link_libraries(dtrrt_idl_cyclonedds PUBLIC CycloneDDS::ddsc)
set_target_properties(dtrrt_idl_cyclonedds PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_library(dtrrt::idl_cyclonedds ALIAS dtrrt_idl_cyclonedds)

# Fast DDS: one fastddsgen run for all files (it is Java, ~3 s a run). -replace so no stale file survives;
# no -typeobject, because Cyclone drops endpoints whose type information it cannot read.
set(fast_dir ${CMAKE_CURRENT_BINARY_DIR}/fastdds)
set(fast_outputs "")
set(fast_sources "")
foreach(name IN LISTS idl_names)
  list(APPEND fast_outputs ${fast_dir}/${name}.cxx ${fast_dir}/${name}.h
       ${fast_dir}/${name}PubSubTypes.cxx ${fast_dir}/${name}PubSubTypes.h)
  list(APPEND fast_sources ${fast_dir}/${name}.cxx ${fast_dir}/${name}PubSubTypes.cxx)
endforeach()
add_custom_command(
  OUTPUT ${fast_outputs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${fast_dir}
  COMMAND ${DTRRT_FASTDDSGEN} -replace -d ${fast_dir} -I ${CMAKE_CURRENT_SOURCE_DIR} ${idl_files}
  DEPENDS ${idl_files}
  COMMENT "fastddsgen ${idl_names}")
add_library(dtrrt_idl_fastdds STATIC ${fast_sources})
target_include_directories(dtrrt_idl_fastdds SYSTEM PUBLIC ${fast_dir})
target_link_libraries(dtrrt_idl_fastdds PUBLIC fastrtps fastcdr)
set_target_properties(dtrrt_idl_fastdds PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_library(dtrrt::idl_fastdds ALIAS dtrrt_idl_fastdds)
