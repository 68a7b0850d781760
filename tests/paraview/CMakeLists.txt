# scripts/paraview/render.py on a scene whose picture is known; skipped
# (with the reason) when tools/pvpython finds no pvpython.
add_test(NAME paraview_render
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/render_test.sh $<TARGET_FILE:grainlab> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/render)
set_tests_properties(paraview_render PROPERTIES SKIP_RETURN_CODE 77)
