# libFuzzer targets, one per reader (ISOCAST_BUILD_FUZZERS=ON, clang only; the top level adds
# -fsanitize=fuzzer-no-link,address,undefined to everything), linked with isocast_readers (core
# and io: src/CMakeLists.txt). scripts/fuzz.sh builds and runs
# them with the seed corpora in corpus/<reader>/.
set(ISOCAST_FUZZERS nrrd metaimage nifti dicom raw)
add_custom_target(fuzzers)
foreach(reader IN LISTS ISOCAST_FUZZERS)
  add_executable(fuzz_${reader} fuzz_${reader}.cpp)
  target_compile_options(fuzz_${reader} PRIVATE ${ISOCAST_WARNINGS})
  target_link_libraries(fuzz_${reader} PRIVATE isocast_readers)
  target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzzers fuzz_${reader})
endforeach()
