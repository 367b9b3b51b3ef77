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
