# libFuzzer targets, one per parser: fuzz_<parser>.cpp -> fuzz_<parser>, seeded from
# corpus/<parser>/. Built only with S4D_BUILD_FUZZ (clang); scripts/fuzz.sh builds and runs
# them for a bounded time.
set(_fuzz_libs
  fuzz_pcd s4d_pointcloud
  fuzz_ply s4d_pointcloud
  fuzz_pickle s4d_labels
  fuzz_npz s4d_npz
  fuzz_bvh s4d_formats
  fuzz_coco_json s4d_formats
  fuzz_mot_text s4d_formats
  fuzz_trajectory s4d_formats
  fuzz_dataset_params s4d_labels
  fuzz_project s4d_project)
set(S4D_FUZZ_TARGETS "")
while(_fuzz_libs)
  list(POP_FRONT _fuzz_libs _name _lib)
  add_executable(${_name} ${_name}.cpp)
  target_link_libraries(${_name} PRIVATE ${_lib})
  target_link_options(${_name} PRIVATE -fsanitize=fuzzer)
  list(APPEND S4D_FUZZ_TARGETS ${_name})
endwhile()
add_custom_target(fuzz_all DEPENDS ${S4D_FUZZ_TARGETS})
