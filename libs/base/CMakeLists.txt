# dtrrt::base: what every layer shares and nothing else, header only (Expected, Error).
add_library(dtrrt_base INTERFACE)
target_include_directories(dtrrt_base INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
add_library(dtrrt::base ALIAS dtrrt_base)

# dtrrt::atomic_file: whole-file writes a reader never sees half done (every SVG, summary and CSV we write).
# Apart from dtrrt::base so that the header-only layer stays header-only; PIC as dtrrt::eval, which links it.
add_library(dtrrt_atomic_file STATIC src/atomic_file.cpp)
add_library(dtrrt::atomic_file ALIAS dtrrt_atomic_file)
target_link_libraries(dtrrt_atomic_file PUBLIC dtrrt::base PRIVATE dtrrt::warnings)
set_target_properties(dtrrt_atomic_file PROPERTIES POSITION_INDEPENDENT_CODE ON)
