# `cmake --install` into a temporary prefix, an installed example run from
# another folder, GRAINLAB_PATH, and `cpack -G DEB`.
add_test(NAME install_and_run
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work)
