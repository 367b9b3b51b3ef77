# The pybind11 module `densus` (NO_EXTRAS: no LTO, whose serial-link notes are noise; the hot
# code is in densus_engine), built for Debian's /usr/bin/python3 (not pyenv's python3).
set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python the module is built for")
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(_densus MODULE NO_EXTRAS export_module.cpp export_core.cpp export_engines.cpp
  export_io.cpp export_bodies.cpp export_kernels.cpp export_yade.cpp export_parameters.cpp
  export_walls.cpp export_wall_lubrication.cpp)
target_link_libraries(_densus PRIVATE densus_engine)
# Put the compiled module next to the pure-Python package so that PYTHONPATH=<build>/python
# gives `import densus`.
set_target_properties(_densus PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/densus)
configure_file(densus/__init__.py ${CMAKE_BINARY_DIR}/python/densus/__init__.py COPYONLY)
configure_file(densus/progress.py ${CMAKE_BINARY_DIR}/python/densus/progress.py COPYONLY)
configure_file(densus/scenes.py ${CMAKE_BINARY_DIR}/python/densus/scenes.py COPYONLY)
configure_file(densus/wall_scenes.py ${CMAKE_BINARY_DIR}/python/densus/wall_scenes.py COPYONLY)
configure_file(densus/cli.py ${CMAKE_BINARY_DIR}/python/densus/cli.py COPYONLY)
configure_file(densus/resume_check.py ${CMAKE_BINARY_DIR}/python/densus/resume_check.py COPYONLY)
configure_file(densus/output.py ${CMAKE_BINARY_DIR}/python/densus/output.py COPYONLY)
configure_file(densus/parameters.py ${CMAKE_BINARY_DIR}/python/densus/parameters.py COPYONLY)
configure_file(densus/xdmf.py ${CMAKE_BINARY_DIR}/python/densus/xdmf.py COPYONLY)
configure_file(densus/restart.py ${CMAKE_BINARY_DIR}/python/densus/restart.py COPYONLY)
