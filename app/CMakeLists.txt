# The application layer: the use cases the front ends (client/, server/) call, and process policy.
# Above core/ (the algorithms), below the front ends; docs/ARCHITECTURE.md draws the layers.
add_subdirectory(memory)
