# The wire contract, compiled at build time for both vendors into separate directories (both generators
# write NAME.h). Nothing generated is committed.
find_package(CycloneDDS REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_program(DTRRT_IDLC idlc REQUIRED)            # from cyclonedds-tools
find_program(DTRRT_FASTDDSGEN fastddsgen REQUIRED)

find_package(Python3 REQUIRED COMPONENTS Interpreter)

set(idl_names builtin_interfaces std_msgs geometry_msgs tf2_msgs nav_msgs map_msgs sensor_msgs unique_identifier_msgs
              action_msgs nav2_msgs rmw_dds_common dtrrt_msgs)
set(idl_files "")
foreach(name IN LISTS idl_names)
  list(APPEND idl_files ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl)
endforeach()
# A test-only type proves that a field added in idl/ alone crosses every vendor pair.
if(DTRRT_BUILD_TESTS)
  list(APPEND idl_names dtrrt_test_msgs)
  list(APPEND idl_files ${CMAKE_CURRENT_SOURCE_DIR}/test/dtrrt_test_msgs.idl)
endif()

# The application's message structs and field lists, from the same IDL (gen_messages.py).
set(app_dir ${CMAKE_CURRENT_BINARY_DIR}/app)
set(app_outputs ${app_dir}/dtrrt/transport/messages.hpp ${app_dir}/dtrrt/transport/message_lists.hpp
    ${app_dir}/dtrrt/transport/idl_headers_cyclonedds.h ${app_dir}/dtrrt/transport/idl_headers_fastdds.h)
add_custom_command(
  OUTPUT ${app_outputs}
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gen_messages.py ${app_dir} ${idl_files}
  DEPENDS ${idl_files} ${CMAKE_CURRENT_SOURCE_DIR}/gen_messages.py
  COMMENT "gen_messages.py: application message types")
add_custom_target(dtrrt_idl_app_gen DEPENDS ${app_outputs})
add_library(dtrrt_idl_app INTERFACE)
target_include_directories(dtrrt_idl_app INTERFACE ${app_dir})
add_dependencies(dtrrt_idl_app dtrrt_idl_app_gen)
add_library(dtrrt::idl_app ALIAS dtrrt_idl_app)

foreach(file IN LISTS idl_files)
  get_filename_component(stem ${file} NAME_WE)
  set(idl_file_${stem} ${file})
endforeach()

# Cyclone DDS: C, all types final (the IDL says @final too). idlc does not apply @default to C (it warns);
# the application's structs carry the defaults.
set(cyc_dir ${CMAKE_CURRENT_BINARY_DIR}/cyclonedds)
set(cyc_sources "")
foreach(name IN LISTS idl_names)
  add_custom_command(
    OUTPUT ${cyc_dir}/${name}.c ${cyc_dir}/${name}.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${cyc_dir}
    COMMAND ${DTRRT_IDLC} -x final -I ${CMAKE_CURRENT_SOURCE_DIR} -o ${cyc_dir} ${idl_file_${name}}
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
