find_package(GTest REQUIRED)
include(GoogleTest)
add_subdirectory(io)
add_subdirectory(lua)
