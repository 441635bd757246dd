# The mapping and localization-replay processes. Each directory builds a pure logic library (tested without
# DDS) and, once the transport layer exists, its executable.
add_subdirectory(mapping)
add_subdirectory(localization)
