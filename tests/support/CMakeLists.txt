# Fixtures over private code, shared by the tests and the benchmarks and kept out of the
# library: test forests grown with random splits (inference_random_forest) and the rendered
# hand-and-box frame of the optimiser's tests (rendered_scene.h, header only). Include them as
# "support/<file>.h".
add_library(hotrack_fixtures STATIC inference_random_forest.cc)
target_include_directories(hotrack_fixtures PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(hotrack_fixtures PUBLIC hotrack_internal)
