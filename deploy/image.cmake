# `cmake --build build --target image`: the node image dtrrt:latest (deploy/build-image.sh), after the nodes.
set(dtrrt_image_nodes planner_node sim_node mapping localization mission dtrrt_launch)
add_custom_target(image
  COMMAND ${CMAKE_COMMAND} -E env DTRRT_SHARED_DIR=${DTRRT_SHARED_DIR}
          bash ${CMAKE_CURRENT_LIST_DIR}/build-image.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
  USES_TERMINAL
  COMMENT "Building the container image dtrrt:latest")
add_dependencies(image ${dtrrt_image_nodes})
