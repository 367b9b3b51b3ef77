set(ENGINE_TESTS test_lubrication test_contact test_drag test_lees_edwards test_stress
  test_stability test_neighbour_list test_packing test_run_control
  test_flows test_lubrication_splitting test_pair_blocks test_ambient_strain
  test_rods_geometry test_rods_dynamics test_rods_packing test_spatial_order test_pair_batch
  test_pair_laws test_pair_loop test_pressure_control test_scene_structure test_walls
  test_wall_lubrication)
foreach(t ${ENGINE_TESTS})
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE densus_engine GTest::gtest_main densus_warnings)
  gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS engine ENVIRONMENT OMP_NUM_THREADS=1)
endforeach()
