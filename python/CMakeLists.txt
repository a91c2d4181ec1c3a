# The Python module `vcm` (pybind11): one extension module built into ${PROJECT_BINARY_DIR}/python,
# importable with PYTHONPATH=build/python; `cmake --install` puts it in VCM_PYTHON_INSTALL_DIR
# (the top-level CMakeLists.txt derives it from the interpreter: Debian's dist-packages).
pybind11_add_module(vcm_python MODULE vcm_module.cpp)
set_target_properties(vcm_python PROPERTIES OUTPUT_NAME vcm
                                            LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(vcm_python PRIVATE vcm)
target_compile_options(vcm_python PRIVATE -Wall -Wextra)
target_compile_definitions(vcm_python PRIVATE VCM_VERSION="${PROJECT_VERSION}")
if(VCM_INSTALL)
  install(TARGETS vcm_python LIBRARY DESTINATION ${VCM_PYTHON_INSTALL_DIR} COMPONENT python)
endif()
