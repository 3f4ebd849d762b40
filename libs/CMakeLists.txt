# Libraries, lowest first; each depends only on those above it in this list.
add_subdirectory(core)
add_subdirectory(geo)
add_subdirectory(gnss)
add_subdirectory(city)
add_subdirectory(raytrace)
add_subdirectory(receiver)
add_subdirectory(store)
add_subdirectory(plan)
