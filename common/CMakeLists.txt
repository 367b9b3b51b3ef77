# densus_h5: RAII HDF5 helpers shared by the engine writer and the analysis reader.
add_library(densus_h5 STATIC h5/h5.cpp)
target_include_directories(densus_h5 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(densus_h5 SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(densus_h5 PUBLIC ${HDF5_C_LIBRARIES} PRIVATE densus_warnings)
target_compile_definitions(densus_h5 PUBLIC ${HDF5_DEFINITIONS})
# densus_params: header-only constants and the run-parameter table (params/), shared by the
# engine, its Python bindings and the analysis.
add_library(densus_params INTERFACE)
target_include_directories(densus_params INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
# densus_profile: the per-frame sums of the y-profiles (profile/), shared by the engine's
# in-run sampler and the analysis, so that both bin a frame with the same code.
add_library(densus_profile STATIC profile/slab_bins.cpp profile/frame_sums.cpp)
target_include_directories(densus_profile PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(densus_profile PRIVATE densus_warnings)
