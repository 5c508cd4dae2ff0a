# The Python module erd (docs/python.md): the extension erd._erd, binding the library, and the
# package's pure-Python files, laid out as a package under ${ERD_PYTHON_DIR}/erd.
#
# erd_zoo maps a model file or baseline name to a predictor for erd eval, and erd.load_model
# does the same through it, so the module reads every model file exactly as the CLI does.
pybind11_add_module(_erd MODULE NO_EXTRAS module.cpp motion.cpp)
target_link_libraries(_erd PRIVATE erd_zoo erd_eval erd_baselines erd_train erd_render erd_video)
target_include_directories(_erd PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(_erd PRIVATE ERD_VERSION="${PROJECT_VERSION}")
set_target_properties(_erd PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${ERD_PYTHON_DIR}/erd)
# The static libraries' symbols stay out of the module's dynamic symbol table, so they cannot
# clash with those of another extension loaded into the same interpreter.
target_link_options(_erd PRIVATE -Wl,--exclude-libs,ALL)

set(ERD_PYTHON_FILES erd/__init__.py erd/safetensors.py)
foreach(file ${ERD_PYTHON_FILES})
  configure_file(${file} ${ERD_PYTHON_DIR}/${file} COPYONLY)
endforeach()

# `cmake --install build --component python` puts the package where Debian's python3 looks
# (/usr/local/lib/python3.X/dist-packages with the default prefix).
set(ERD_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where `cmake --install` puts the Python package erd (relative to the prefix)")
install(TARGETS _erd LIBRARY DESTINATION ${ERD_PYTHON_INSTALL_DIR}/erd COMPONENT python)
install(FILES ${ERD_PYTHON_FILES} DESTINATION ${ERD_PYTHON_INSTALL_DIR}/erd COMPONENT python)
