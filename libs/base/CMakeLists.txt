# dtrrt::base: what every layer shares and nothing else, header only (Expected, Error).
add_library(dtrrt_base INTERFACE)
target_include_directories(dtrrt_base INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
add_library(dtrrt::base ALIAS dtrrt_base)
