# `tauview bench` (issue 5): tiny runs of the bench library and of the executable.
tauview_test(bench_test SOURCES bench_test.cpp LABELS render LIBS tauview_cli)
target_compile_definitions(bench_test PRIVATE TAUVIEW_EXE="$<TARGET_FILE:tauview>")
add_dependencies(bench_test tauview)
# `tauview bench --scene interactive`: the JSON's shape on a small built-in volume (not speed).
tauview_test(bench_interactive_test SOURCES bench_interactive_test.cpp LABELS render LIBS tauview_cli)
target_compile_definitions(bench_interactive_test PRIVATE TAUVIEW_EXE="$<TARGET_FILE:tauview>")
add_dependencies(bench_interactive_test tauview)
