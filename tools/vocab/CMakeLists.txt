# canopy-vocab: trains the place-recognition vocabulary on rendered forest views (it uses
# the simulator and the estimator's frontend, so it lives beside them, not in a family).
add_library(canopy_vocab_views STATIC training_views.cpp)
target_include_directories(canopy_vocab_views PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(canopy_vocab_views PUBLIC canopy_estimator_vio_core canopy_sim_core canopy_rig canopy_dataset_core)
add_executable(canopy-vocab canopy_vocab.cpp)
target_link_libraries(canopy-vocab PRIVATE canopy_vocab_views)

# The default vocabulary, trained by the build (the same bytes on every machine).
add_custom_command(OUTPUT ${CANOPY_DEFAULT_VOCABULARY}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/share/canopy
  COMMAND canopy-vocab --out ${CANOPY_DEFAULT_VOCABULARY} --rig ${CMAKE_SOURCE_DIR}/configs/rigs/forest_stereo.yaml
  DEPENDS canopy-vocab ${CMAKE_SOURCE_DIR}/configs/rigs/forest_stereo.yaml
  COMMENT "Training the default place-recognition vocabulary")
add_custom_target(canopy_default_vocabulary ALL DEPENDS ${CANOPY_DEFAULT_VOCABULARY})
